# Pictures for users: plots (PNG). Depends on meshtool for its Image and PNG writer, on bem for the
# results it draws.
add_library(breach_report src/plot.cpp src/bem_plots.cpp)
target_include_directories(breach_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(breach_report PUBLIC breach_meshtool breach_bem PRIVATE Freetype::Freetype breach_build_flags)
