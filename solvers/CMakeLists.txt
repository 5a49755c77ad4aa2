find_package(tomlplusplus 3 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

add_executable(hyperarm_cli main.cpp commands.cpp keys_command.cpp output.cpp report.cpp report_robustness.cpp report_export.cpp report_rod.cpp rod_validity_command.cpp equilibrium_command.cpp set_points_command.cpp schedule_command.cpp kernel_command.cpp observer_command.cpp simulate_command.cpp export_command.cpp export_schedule.cpp export_check.cpp tune_command.cpp
  robustness_command.cpp run_command.cpp verify_command.cpp sweep_command.cpp campaign.cpp cluster.cpp limits.cpp)
set_target_properties(hyperarm_cli PROPERTIES OUTPUT_NAME hyperarm)
target_include_directories(hyperarm_cli PRIVATE "${CMAKE_CURRENT_BINARY_DIR}")
target_link_libraries(hyperarm_cli PRIVATE hyperarm::hyperarm hyperarm::config hyperarm::verification tomlplusplus::tomlplusplus
                      nlohmann_json::nlohmann_json CLI11::CLI11 ${CMAKE_DL_LIBS})
target_compile_options(hyperarm_cli PRIVATE -Wall -Wextra)
# MPI (optional): `mpirun -np K hyperarm sweep ...` shares the points out over K ranks.
if(HYPERARM_WITH_MPI)
  target_link_libraries(hyperarm_cli PRIVATE MPI::MPI_CXX)
  target_compile_definitions(hyperarm_cli PRIVATE HYPERARM_WITH_MPI)
endif()
install(TARGETS hyperarm_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
