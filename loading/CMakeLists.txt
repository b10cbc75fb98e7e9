# The case -> loading condition and damage mapping: reads case and mesh files, hands values to
# meshtool's hydrostatics, hrm and (through app/) the panel method.
add_library(breach_loading src/condition.cpp src/damage.cpp)
target_include_directories(breach_loading PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(breach_loading PUBLIC breach_hrm breach_meshtool breach_core PRIVATE breach_dynamics breach_build_flags)
