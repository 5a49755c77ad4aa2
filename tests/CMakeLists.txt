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
  test_modal.cpp
  test_tuning.cpp
  test_robustness.cpp
  test_arm.cpp
  test_environment.cpp
  test_export.cpp
  test_loop_roots.cpp
  test_rod.cpp
  test_rod_loop.cpp
  test_rod_validity.cpp
  test_rod_manufactured.cpp
  test_rod_sections.cpp
  test_equilibrium.cpp
  test_set_point.cpp
  test_schedule_export.cpp
  test_coupled.cpp
  test_coupled_design.cpp
  test_taper.cpp
  test_studies.cpp)
target_link_libraries(hyperarm_tests PRIVATE hyperarm::hyperarm hyperarm::verification GTest::gtest_main)
# test_loop_roots.cpp reads the export's internal structure (lib/src/export/internal.hpp).
target_include_directories(hyperarm_tests PRIVATE ${PROJECT_SOURCE_DIR}/lib/src ${PROJECT_SOURCE_DIR}/lib/include)
gtest_discover_tests(hyperarm_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

if(HYPERARM_BUILD_SOLVERS)
  find_package(nlohmann_json 3 REQUIRED)
  add_executable(hyperarm_cli_tests test_cli.cpp test_cli_rod.cpp test_json.cpp)
  target_link_libraries(hyperarm_cli_tests PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json hyperarm::hyperarm)
  target_include_directories(hyperarm_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/solvers)
  target_compile_definitions(hyperarm_cli_tests PRIVATE
    HYPERARM_CLI="$<TARGET_FILE:hyperarm_cli>"
    HYPERARM_PROJECT_VERSION="${PROJECT_VERSION}"
    HYPERARM_EXAMPLES="${PROJECT_SOURCE_DIR}/examples"
    HYPERARM_SOURCE="${PROJECT_SOURCE_DIR}")
  add_dependencies(hyperarm_cli_tests hyperarm_cli)
  gtest_discover_tests(hyperarm_cli_tests PROPERTIES LABELS cli DISCOVERY_TIMEOUT 60)
  add_executable(hyperarm_sweep_tests test_sweep.cpp)
  target_link_libraries(hyperarm_sweep_tests PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
  target_compile_definitions(hyperarm_sweep_tests PRIVATE HYPERARM_CLI="$<TARGET_FILE:hyperarm_cli>")
  if(HYPERARM_WITH_MPI)
    target_compile_definitions(hyperarm_sweep_tests PRIVATE HYPERARM_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  endif()
  add_dependencies(hyperarm_sweep_tests hyperarm_cli)
  gtest_discover_tests(hyperarm_sweep_tests PROPERTIES LABELS cli COST 100 DISCOVERY_TIMEOUT 60)  # the long ones first
  # The loader fuzzed in-process (seeded, bounded in time): the hyperarm_config library alone.
  find_package(tomlplusplus 3 REQUIRED)
  add_executable(hyperarm_fuzz_config test_fuzz_config.cpp)
  target_link_libraries(hyperarm_fuzz_config PRIVATE hyperarm::hyperarm hyperarm::config GTest::gtest_main
                        tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
  target_compile_definitions(hyperarm_fuzz_config PRIVATE HYPERARM_EXAMPLES="${PROJECT_SOURCE_DIR}/examples")
  gtest_discover_tests(hyperarm_fuzz_config PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
  # The field tables against the structs, the registry and the messages.
  add_executable(hyperarm_fields_tests test_fields.cpp)
  target_link_libraries(hyperarm_fields_tests PRIVATE hyperarm::config GTest::gtest_main)
  target_compile_definitions(hyperarm_fields_tests PRIVATE HYPERARM_SOURCE="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(hyperarm_fields_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endif()

# The opening examples of the public headers, mirrored in examples/headers/ (checked to be the
# same by test_header_examples.cpp), compiled and run with checks of what they claim.
add_executable(hyperarm_header_examples_test test_header_examples.cpp)
target_link_libraries(hyperarm_header_examples_test PRIVATE GTest::gtest_main)
target_compile_definitions(hyperarm_header_examples_test PRIVATE HYPERARM_SOURCE="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(hyperarm_header_examples_test PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
file(GLOB header_examples CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/headers/*.cpp)
foreach(example ${header_examples})
  get_filename_component(name ${example} NAME_WE)
  add_executable(hyperarm_example_${name} ${example})
  target_link_libraries(hyperarm_example_${name} PRIVATE hyperarm::hyperarm hyperarm::verification)
  add_test(NAME header_example_${name} COMMAND hyperarm_example_${name})
  set_tests_properties(header_example_${name} PROPERTIES LABELS unit TIMEOUT 300)
endforeach()

# README quick start, compiled from examples/ in the build tree.
add_executable(hyperarm_quickstart ${PROJECT_SOURCE_DIR}/examples/quickstart.cpp)
target_link_libraries(hyperarm_quickstart PRIVATE hyperarm::hyperarm)
add_test(NAME quickstart COMMAND hyperarm_quickstart)
set_tests_properties(quickstart PROPERTIES LABELS "unit;smoke")

# A scenario through the configuration library.
if(TARGET hyperarm_config)
  add_executable(hyperarm_example_scenario ${PROJECT_SOURCE_DIR}/examples/scenario.cpp)
  target_link_libraries(hyperarm_example_scenario PRIVATE hyperarm::config)
  add_test(NAME example_scenario COMMAND hyperarm_example_scenario ${PROJECT_SOURCE_DIR}/examples/default.toml)
  set_tests_properties(example_scenario PROPERTIES LABELS "unit;smoke")
endif()

# The size limits of the sources (CONTRIBUTING.md).
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
  add_test(NAME source_sizes COMMAND "${Python3_EXECUTABLE}" ${CMAKE_CURRENT_SOURCE_DIR}/check_sizes.py ${PROJECT_SOURCE_DIR})
  set_tests_properties(source_sizes PROPERTIES LABELS unit)
  # Every member of a struct with a field table is a row, a part or documented on its own.
  file(GLOB hyperarm_public_headers ${PROJECT_SOURCE_DIR}/lib/include/hyperarm/*.hpp)
  add_test(NAME docs_fields
           COMMAND "${Python3_EXECUTABLE}" ${PROJECT_SOURCE_DIR}/docs/field_docs.py --check ${hyperarm_public_headers})
  set_tests_properties(docs_fields PROPERTIES LABELS unit)
  if(TARGET hyperarm_cli)  # the generated reference lists every key and command
    add_test(NAME docs_reference
             COMMAND "${Python3_EXECUTABLE}" ${CMAKE_CURRENT_SOURCE_DIR}/check_reference.py $<TARGET_FILE:hyperarm_cli>)
    set_tests_properties(docs_reference PROPERTIES LABELS cli)
    # The hostile probe of every command (bounded: about 15 s here, a few minutes under sanitizers).
    add_test(NAME probe COMMAND "${Python3_EXECUTABLE}" ${CMAKE_CURRENT_SOURCE_DIR}/probe.py
                                $<TARGET_FILE:hyperarm_cli> ${PROJECT_SOURCE_DIR}/examples)
    # Started first (a high COST): the longest test, minutes under the sanitizers, would otherwise
    # start last and run alone.
    set_tests_properties(probe PROPERTIES LABELS cli TIMEOUT 900 COST 10000)
  endif()
endif()

# The exported package, consumed from outside the build.
add_test(NAME install_and_consume
         COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DBIN=${PROJECT_BINARY_DIR}
                 -DWORK=${PROJECT_BINARY_DIR}/install-test "-DPYTHON=$<IF:$<BOOL:${HYPERARM_WITH_PYTHON}>,${Python3_EXECUTABLE},>"
                 "-DPYDIR=${HYPERARM_PYTHON_INSTALL_DIR}" -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
set_tests_properties(install_and_consume PROPERTIES LABELS package TIMEOUT 600)

# The interpreter the Python module is built for: one without numpy switches Python off with a
# message, never stopping the configuration (cmake/HyperarmPython.cmake).
add_test(NAME python_finder
         COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DWORK=${PROJECT_BINARY_DIR}/python-finder-test
                 "-DSYSTEM_PYTHON=$<$<STREQUAL:${Python3_EXECUTABLE},/usr/bin/python3>:/usr/bin/python3>"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/python_finder_test.cmake)
set_tests_properties(python_finder PROPERTIES LABELS package TIMEOUT 300)
