# The panel method. No file I/O here: meshes in, coefficients out.
find_package(OpenMP REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET GLOBAL lapacke)
set(BLA_VENDOR OpenBLAS)
find_package(LAPACK REQUIRED)
find_package(HMAT REQUIRED)  # hmat-oss: the H-matrix solver (compressed.cpp only)
add_library(breach_bem src/rankine.cpp src/limits.cpp src/green_deep.cpp src/green_fast.cpp src/green_finite.cpp src/solver.cpp
  src/mirror.cpp src/sweep.cpp src/incident.cpp src/closure.cpp src/solver_symmetry.cpp src/field.cpp src/sanity.cpp src/solver_thin.cpp src/resonance.cpp
  src/compressed.cpp src/solver_compressed.cpp)
target_include_directories(breach_bem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(breach_bem PUBLIC breach_core PRIVATE breach_dynamics breach_build_flags OpenMP::OpenMP_CXX PkgConfig::LAPACKE LAPACK::LAPACK HMAT::hmat)
