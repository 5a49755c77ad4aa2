# The Python package `hyperarm` (pybind11). Built into ${CMAKE_BINARY_DIR}/python/hyperarm, so that
# PYTHONPATH=build/python makes `import hyperarm` work from the build tree; `cmake --install`
# puts it in the interpreter's package directory under the install prefix.
pybind11_add_module(hyperarm_python MODULE src/module.cpp)
set_target_properties(hyperarm_python PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/python/hyperarm")
target_include_directories(hyperarm_python PRIVATE "${PROJECT_SOURCE_DIR}/solvers")
target_link_libraries(hyperarm_python PRIVATE hyperarm::hyperarm hyperarm_config)
target_compile_options(hyperarm_python PRIVATE -Wall -Wextra)

# The pure-Python part and the type stubs, copied beside the extension.
set(hyperarm_python_files __init__.py _core.pyi py.typed)
foreach(f IN LISTS hyperarm_python_files)
  add_custom_command(TARGET hyperarm_python POST_BUILD
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different
                             "${CMAKE_CURRENT_SOURCE_DIR}/hyperarm/${f}" "${CMAKE_BINARY_DIR}/python/hyperarm/${f}")
endforeach()

# Debian's interpreter reads /usr/local/lib/python3.X/dist-packages; others site-packages.
execute_process(COMMAND "${Python3_EXECUTABLE}" -c
                "import sys; print('dist-packages' if any(p.endswith('dist-packages') for p in sys.path) else 'site-packages')"
                OUTPUT_VARIABLE hyperarm_py_packages OUTPUT_STRIP_TRAILING_WHITESPACE)
set(HYPERARM_PYTHON_INSTALL_DIR
    "${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/${hyperarm_py_packages}"
    CACHE STRING "Where the Python package goes, relative to the install prefix")
if(CMAKE_INSTALL_LIBDIR MATCHES "^lib/")  # Debian's multiarch libdir: Python uses plain lib/
  set(HYPERARM_PYTHON_INSTALL_DIR
      "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/${hyperarm_py_packages}"
      CACHE STRING "Where the Python package goes, relative to the install prefix" FORCE)
endif()
install(TARGETS hyperarm_python LIBRARY DESTINATION "${HYPERARM_PYTHON_INSTALL_DIR}/hyperarm")
install(FILES hyperarm/__init__.py hyperarm/_core.pyi hyperarm/py.typed
        DESTINATION "${HYPERARM_PYTHON_INSTALL_DIR}/hyperarm")

if(HYPERARM_BUILD_TESTS)
  add_test(NAME python.pytest
           COMMAND "${Python3_EXECUTABLE}" -m pytest -q -p no:cacheprovider "${CMAKE_CURRENT_SOURCE_DIR}/tests")
  set_tests_properties(python.pytest PROPERTIES LABELS python
                       ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;HYPERARM_EXAMPLES=${PROJECT_SOURCE_DIR}/examples;HYPERARM_CLI=$<TARGET_FILE:hyperarm_cli>")
endif()

# The examples of the package, run as a user runs them (a short horizon, one repetition).
if(HYPERARM_BUILD_TESTS)
  add_test(NAME python.example_reaction_diffusion
           COMMAND "${Python3_EXECUTABLE}" "${PROJECT_SOURCE_DIR}/examples/python/reaction_diffusion.py"
                   --repeat 1 --check)
  add_test(NAME python.example_arm
           COMMAND "${Python3_EXECUTABLE}" "${PROJECT_SOURCE_DIR}/examples/python/arm.py"
                   --out "${CMAKE_BINARY_DIR}/python-example-out" --set simulation.t_end=5)
  set_tests_properties(python.example_reaction_diffusion python.example_arm PROPERTIES LABELS python
                       ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python")
  set_tests_properties(python.example_arm PROPERTIES PASS_REGULAR_EXPRESSION "wrote .*arm.png")
endif()
