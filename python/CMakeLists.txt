# The Python package `hyperarm` (pybind11). Built into ${CMAKE_BINARY_DIR}/python/hyperarm, so that
# PYTHONPATH=build/python makes `import hyperarm` work from the build tree; `cmake --install`
# puts it in the interpreter's package directory under the install prefix.
# The headers' comments as docstrings (python/header_docs.py -> hyperarm_docs.hpp).
file(GLOB hyperarm_public_headers CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/lib/include/hyperarm/*.hpp")
add_custom_command(OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/hyperarm_docs.hpp"
                   COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/header_docs.py"
                           "${CMAKE_CURRENT_BINARY_DIR}/hyperarm_docs.hpp" ${hyperarm_public_headers}
                   DEPENDS ${hyperarm_public_headers} "${CMAKE_CURRENT_SOURCE_DIR}/header_docs.py"
                   COMMENT "Docstrings from the public headers")
# One binding file per area of the library (src/bind_<area>.cpp, init_<area>), src/common.hpp the
# helpers they share, src/module.cpp the module.
file(GLOB hyperarm_binding_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/bind_*.cpp")
# NO_EXTRAS: without pybind11's link-time optimisation, whose serial link of the bindings took
# minutes of every build; the numerical work is in the library, which is not link-time optimised.
pybind11_add_module(hyperarm_python MODULE NO_EXTRAS src/module.cpp ${hyperarm_binding_sources}
                    "${CMAKE_CURRENT_BINARY_DIR}/hyperarm_docs.hpp")
target_include_directories(hyperarm_python PRIVATE "${CMAKE_CURRENT_BINARY_DIR}")
set_target_properties(hyperarm_python PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/python/hyperarm")
target_link_libraries(hyperarm_python PRIVATE hyperarm::hyperarm hyperarm::config)
target_compile_options(hyperarm_python PRIVATE -Wall -Wextra)

# The pure-Python part and the type stubs, copied beside the extension.
set(hyperarm_python_files __init__.py _arguments.py env.py lti.py _core.pyi py.typed)
# Copied again whenever a source file changes (a target of their own: the module's build does not
# depend on them).
set(hyperarm_python_copies "")
foreach(f IN LISTS hyperarm_python_files)
  add_custom_command(OUTPUT "${CMAKE_BINARY_DIR}/python/hyperarm/${f}"
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different
                             "${CMAKE_CURRENT_SOURCE_DIR}/hyperarm/${f}" "${CMAKE_BINARY_DIR}/python/hyperarm/${f}"
                     DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/hyperarm/${f}")
  list(APPEND hyperarm_python_copies "${CMAKE_BINARY_DIR}/python/hyperarm/${f}")
endforeach()
add_custom_target(hyperarm_python_files ALL DEPENDS ${hyperarm_python_copies})
add_dependencies(hyperarm_python hyperarm_python_files)

install(TARGETS hyperarm_python LIBRARY DESTINATION "${HYPERARM_PYTHON_INSTALL_DIR}/hyperarm")
list(TRANSFORM hyperarm_python_files PREPEND "hyperarm/" OUTPUT_VARIABLE hyperarm_python_paths)
install(FILES ${hyperarm_python_paths} DESTINATION "${HYPERARM_PYTHON_INSTALL_DIR}/hyperarm")

if(HYPERARM_BUILD_TESTS)
  set(hyperarm_cli_env "")
  if(TARGET hyperarm_cli)
    set(hyperarm_cli_env ";HYPERARM_CLI=$<TARGET_FILE:hyperarm_cli>")  # the outputs' test drives it
  endif()
  add_test(NAME python.pytest
           COMMAND "${Python3_EXECUTABLE}" -m pytest -q -p no:cacheprovider "${CMAKE_CURRENT_SOURCE_DIR}/tests")
  set_tests_properties(python.pytest PROPERTIES LABELS python
                       ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;HYPERARM_EXAMPLES=${PROJECT_SOURCE_DIR}/examples${hyperarm_cli_env}")
endif()

# The examples of the package, run as a user runs them (a short horizon, one repetition).
if(HYPERARM_BUILD_TESTS)
  add_test(NAME python.example_reaction_diffusion
           COMMAND "${Python3_EXECUTABLE}" "${PROJECT_SOURCE_DIR}/examples/python/reaction_diffusion.py"
                   --repeat 1 --check)
  add_test(NAME python.example_arm
           COMMAND "${Python3_EXECUTABLE}" "${PROJECT_SOURCE_DIR}/examples/python/arm.py"
                   --out "${CMAKE_BINARY_DIR}/python-example-out" --set simulation.t_end=5)
  add_test(NAME python.example_quickstart
           COMMAND "${Python3_EXECUTABLE}" "${PROJECT_SOURCE_DIR}/examples/python/quickstart.py")
  set_tests_properties(python.example_reaction_diffusion python.example_arm python.example_quickstart
                       PROPERTIES LABELS python
                       ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python")
  set_tests_properties(python.example_arm PROPERTIES PASS_REGULAR_EXPRESSION "wrote .*arm.png")
endif()
