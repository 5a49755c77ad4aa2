find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(hyperarm_tests
  test_quadrature.cpp
  test_plant.cpp
  test_convergence.cpp
  test_goursat.cpp
  test_kernels.cpp
  test_fredholm.cpp
  test_observer.cpp
  test_closed_loop.cpp
  test_tuning.cpp)
target_link_libraries(hyperarm_tests PRIVATE hyperarm::hyperarm GTest::gtest_main)
gtest_discover_tests(hyperarm_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

if(HYPERARM_BUILD_SOLVERS)
  find_package(nlohmann_json 3 REQUIRED)
  add_executable(hyperarm_cli_tests test_cli.cpp)
  target_link_libraries(hyperarm_cli_tests PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
  target_compile_definitions(hyperarm_cli_tests PRIVATE
    HYPERARM_CLI="$<TARGET_FILE:hyperarm_cli>"
    HYPERARM_EXAMPLES="${PROJECT_SOURCE_DIR}/examples"
    HYPERARM_SOURCE="${PROJECT_SOURCE_DIR}")
  add_dependencies(hyperarm_cli_tests hyperarm_cli)
  gtest_discover_tests(hyperarm_cli_tests PROPERTIES LABELS cli DISCOVERY_TIMEOUT 60)
endif()

# README quick start, compiled from examples/ in the build tree.
add_executable(hyperarm_quickstart ${PROJECT_SOURCE_DIR}/examples/quickstart.cpp)
target_link_libraries(hyperarm_quickstart PRIVATE hyperarm::hyperarm)
add_test(NAME quickstart COMMAND hyperarm_quickstart)
set_tests_properties(quickstart PROPERTIES LABELS "unit;smoke")

# The exported package, consumed from outside the build.
add_test(NAME install_and_consume
         COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DBIN=${PROJECT_BINARY_DIR}
                 -DWORK=${PROJECT_BINARY_DIR}/install-test -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
set_tests_properties(install_and_consume PROPERTIES LABELS package TIMEOUT 600)
