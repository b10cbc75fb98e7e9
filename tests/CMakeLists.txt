find_package(Catch2 2 REQUIRED)
find_package(OpenMP REQUIRED)
include(Catch)

add_executable(breach_tests
  test_main.cpp
  test_frames.cpp
  test_io.cpp
  test_generate.cpp
  test_check.cpp
  test_render.cpp
  test_case_file.cpp
  test_bad_input.cpp
  test_hydrostatics.cpp
  test_hrm.cpp
  test_bem.cpp
  test_bem_solver.cpp
  test_bem_finite.cpp
  test_bem_nemoh.cpp
  test_bem_cylinder.cpp
  test_bem_sweep.cpp
  test_bem_sanity.cpp
  test_bem_thin.cpp
  test_bem_damaged.cpp
  test_bem_moonpool.cpp
  test_bem_hmatrix.cpp
  test_resonance.cpp
  test_database_heel.cpp test_database_export.cpp test_refine.cpp
  test_interpolation.cpp
  test_sws.cpp
  test_multimodal.cpp
  test_roll.cpp
  test_nonlinear_loads.cpp test_flooding.cpp test_simulation.cpp
  test_linear_motion.cpp
  test_cummins.cpp
  analytic_cylinder.cpp
  source_method.cpp
  test_database.cpp)
target_link_libraries(breach_tests PRIVATE breach_runtime breach_bem breach_database breach_dynamics breach_loading breach_hrm breach_report breach_meshtool breach_core Catch2::Catch2 nlohmann_json::nlohmann_json breach_build_flags
  OpenMP::OpenMP_CXX PkgConfig::LAPACKE)
target_compile_definitions(breach_tests PRIVATE
  BREACH_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  BREACH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Each Catch test carries exactly one of these tags; it becomes the CTest label (ctest -L verification):
# unit (invariants), verification (exact solutions, closed forms, convergence orders), regression
# (peer codes' published output), slow (long runs; the default run and CI include them).
set(test_env "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
foreach(label unit verification regression slow)
  catch_discover_tests(breach_tests TEST_SPEC "[${label}]" PROPERTIES LABELS ${label} TIMEOUT 600 ENVIRONMENT "${test_env}")
endforeach()

# The command line as a user runs it, one script per topic (tests/cli_<topic>.cmake), label cli.
foreach(topic mesh stability bem run runtime db e2e resonance)
  add_test(NAME cli.${topic}
    COMMAND ${CMAKE_COMMAND} -DBREACH=$<TARGET_FILE:breach> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli-${topic}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_${topic}.cmake)
  set_tests_properties(cli.${topic} PROPERTIES LABELS cli TIMEOUT 600 ENVIRONMENT "${test_env}")
endforeach()
