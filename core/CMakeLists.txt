add_library(breach_core
  src/error.cpp
  src/frames.cpp
  src/mesh.cpp
  src/case_file.cpp
  src/progress.cpp
  src/atomic_file.cpp
  src/large_matrix.cpp
  src/quadrature.cpp)
target_include_directories(breach_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(breach_core PUBLIC Eigen3::Eigen PRIVATE tomlplusplus::tomlplusplus breach_build_flags)
