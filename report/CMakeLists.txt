# Pictures for users: plots (PNG). Depends on meshtool only for its Image and PNG writer.
add_library(breach_report src/plot.cpp)
target_include_directories(breach_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(breach_report PUBLIC breach_meshtool PRIVATE Freetype::Freetype breach_build_flags)
