add_executable(breach main.cpp mesh_commands.cpp run_command.cpp stability_commands.cpp stability.cpp damage.cpp hrm_command.cpp bem_command.cpp bem_support.cpp report.cpp)
target_link_libraries(breach PRIVATE breach_bem breach_database breach_dynamics breach_hrm breach_report breach_meshtool breach_core CLI11::CLI11 nlohmann_json::nlohmann_json breach_build_flags)
target_compile_definitions(breach PRIVATE BREACH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" BREACH_VERSION="${PROJECT_VERSION}")
