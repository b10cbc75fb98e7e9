cmake_minimum_required(VERSION 3.25)
# C is enabled because FindHDF5 (database, later) fails to configure without it.
project(breach VERSION 0.1.0 LANGUAGES C CXX)

option(BREACH_BUILD_TESTS "Build the test suite" ON)
option(BREACH_BUILD_BENCH "Build the benchmarks" ON)
option(BREACH_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(BREACH_SANITIZERS "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# Every target of ours links this interface for warnings and sanitizers.
add_library(breach_build_flags INTERFACE)
target_compile_options(breach_build_flags INTERFACE -Wall -Wextra -Wpedantic)
# GCC 12 reports false -Wrestrict positives inside std::string concatenation at -O2 and above
# (GCC bug 105329); keep every other warning.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(breach_build_flags INTERFACE -Wno-restrict)
endif()
if(BREACH_WARNINGS_AS_ERRORS)
  target_compile_options(breach_build_flags INTERFACE -Werror)
endif()
if(BREACH_SANITIZERS)
  # GCC 12 under -fsanitize reports false -Wmaybe-uninitialized inside libstdc++ (std::regex, used by
  # Catch2); the same code is clean in the normal build, which keeps the warning.
  target_compile_options(breach_build_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                         -Wno-maybe-uninitialized)
  target_link_options(breach_build_flags INTERFACE -fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(embree 3 REQUIRED)
find_package(assimp 5.2 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PNG REQUIRED)
find_package(Freetype REQUIRED)

add_subdirectory(core)
add_subdirectory(meshtool)
add_subdirectory(report)
add_subdirectory(hrm)
add_subdirectory(dynamics)
add_subdirectory(loading)
add_subdirectory(bem)
add_subdirectory(database)
add_subdirectory(runtime)
add_subdirectory(app)

if(BREACH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BREACH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
