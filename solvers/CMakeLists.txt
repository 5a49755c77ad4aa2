find_package(tomlplusplus 3 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

# The embedded default scenario is examples/default.toml, compiled in.
set(_default_toml "${PROJECT_SOURCE_DIR}/examples/default.toml")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${_default_toml}")
file(READ "${_default_toml}" HYPERARM_DEFAULT_TOML)
configure_file(default_config.hpp.in "${CMAKE_CURRENT_BINARY_DIR}/default_config.hpp" @ONLY)

add_executable(hyperarm_cli main.cpp config.cpp kernel_command.cpp observer_command.cpp simulate_command.cpp tune_command.cpp run_command.cpp verify_command.cpp)
set_target_properties(hyperarm_cli PROPERTIES OUTPUT_NAME hyperarm)
target_include_directories(hyperarm_cli PRIVATE "${CMAKE_CURRENT_BINARY_DIR}")
target_link_libraries(hyperarm_cli PRIVATE hyperarm::hyperarm tomlplusplus::tomlplusplus
                      nlohmann_json::nlohmann_json CLI11::CLI11)
target_compile_options(hyperarm_cli PRIVATE -Wall -Wextra)
install(TARGETS hyperarm_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
