# The panel method. No file I/O here: meshes in, coefficients out.
add_library(breach_bem src/rankine.cpp src/limits.cpp src/green_deep.cpp)
target_include_directories(breach_bem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(breach_bem PUBLIC breach_core PRIVATE breach_build_flags)
