# Rigid-body dynamics shared by the frequency domain (RAOs) and, later, the time-domain runtime.
# Depends on core only.
add_library(breach_dynamics src/rigid_body.cpp)
target_include_directories(breach_dynamics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(breach_dynamics PUBLIC breach_core PRIVATE breach_build_flags)
