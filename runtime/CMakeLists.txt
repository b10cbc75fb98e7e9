# The time-domain runtime. Floodwater solvers first (shallow_water.h), standalone; the 6-DOF
# equations of motion, flooding and TTC join here (issue 21). Depends on core only.
find_package(OpenMP REQUIRED)
add_library(breach_runtime src/shallow_water.cpp)
target_include_directories(breach_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(breach_runtime PUBLIC breach_core PRIVATE breach_build_flags OpenMP::OpenMP_CXX)
