# Installs hyperarm into a scratch prefix, then configures, builds and runs examples/ against it
# with find_package(hyperarm): the package a research project would consume.
foreach(v SRC BIN WORK)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "install_test.cmake needs -D${v}=...")
  endif()
endforeach()
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
execute_process(COMMAND ${CMAKE_COMMAND} --install "${BIN}" --prefix "${WORK}/prefix"
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S "${SRC}/examples" -B "${WORK}/build"
                        -DCMAKE_PREFIX_PATH=${WORK}/prefix -DCMAKE_BUILD_TYPE=Release
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring examples/ against the installed package failed (${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build "${WORK}/build" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "building examples/ against the installed package failed (${rc})")
endif()
execute_process(COMMAND "${WORK}/build/quickstart" RESULT_VARIABLE rc OUTPUT_VARIABLE out)
message(STATUS "${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the installed-package example failed (${rc})")
endif()

execute_process(COMMAND "${WORK}/build/scenario" "${SRC}/examples/default.toml" RESULT_VARIABLE rc OUTPUT_VARIABLE out)
message(STATUS "${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the installed configuration library's example failed (${rc})")
endif()

# The Python package, imported from the install prefix alone (not the build tree).
if(PYTHON)
  execute_process(COMMAND ${CMAKE_COMMAND} -E env "PYTHONPATH=${WORK}/prefix/${PYDIR}"
                          "${PYTHON}" -c "import hyperarm, sys; d = hyperarm.design_observer(hyperarm.PlantCoefficients(c=3.0, b=-0.5), hyperarm.ObserverTarget()); print(hyperarm.__file__, d.status, d.k01); sys.exit(0 if hyperarm.__file__.startswith('${WORK}/prefix/') and d.ok and abs(d.k01 - (d.k1(1.0, 1.0) - d.k0(1.0, 1.0))) < 1e-13 else 1)"
                  WORKING_DIRECTORY "${WORK}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "python: ${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the installed Python package failed (${rc})")
  endif()
endif()
