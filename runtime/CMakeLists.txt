# The time-domain runtime: the floodwater's shallow-water solver (shallow_water.h), one-DOF roll
# and its decay identification (roll.h); the 6-DOF equations of motion, flooding and TTC join
# here (issue 21): incident waves, nonlinear Froude-Krylov loads, flooding, the 6-DOF simulation.
# Depends on core, and on meshtool for the compartments' exact volumes.
find_package(OpenMP REQUIRED)
find_package(Boost REQUIRED)  # header-only: Boost.Odeint (integrators)
add_library(breach_runtime src/shallow_water.cpp src/roll.cpp src/linear_motion.cpp src/radiation.cpp src/waves.cpp src/hull_loads.cpp
  src/flooding.cpp src/simulation.cpp src/multimodal.cpp)
target_include_directories(breach_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(breach_runtime PUBLIC breach_core PRIVATE breach_meshtool breach_dynamics breach_build_flags OpenMP::OpenMP_CXX Boost::headers)
# The shallow-water kernel's loops vectorise only when a square root need not set errno and a
# select need not preserve floating-point traps (nothing here reads errno or the exception flags;
# every root is of a clamped, non-negative product). The values computed are the same.
set_source_files_properties(src/shallow_water.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
