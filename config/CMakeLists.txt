# The configuration loader (TOML scenarios, --set overrides, the key registry): a library of its
# own, installed with the package, used by the command line, the Python package and C++ research
# code (find_package(hyperarm) then hyperarm::config).
find_package(tomlplusplus 3 REQUIRED)
add_library(hyperarm_config src/scenario.cpp src/registry.cpp src/closest.cpp src/process.cpp)
add_library(hyperarm::config ALIAS hyperarm_config)
set_target_properties(hyperarm_config PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME config)
target_include_directories(hyperarm_config PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hyperarm_config PUBLIC hyperarm::hyperarm PRIVATE tomlplusplus::tomlplusplus)
target_compile_options(hyperarm_config PRIVATE -Wall -Wextra)
