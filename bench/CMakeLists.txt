# Benchmarks print figures; they are not timed tests. Run them by hand (docs/performance.md).
add_executable(bench_mesh_import bench_mesh_import.cpp)
target_link_libraries(bench_mesh_import PRIVATE breach_meshtool breach_core breach_build_flags)
add_executable(bench_hydrostatics bench_hydrostatics.cpp)
target_link_libraries(bench_hydrostatics PRIVATE breach_meshtool breach_core breach_build_flags)
add_executable(bench_hrm bench_hrm.cpp)
target_link_libraries(bench_hrm PRIVATE breach_hrm breach_meshtool breach_core breach_build_flags)
