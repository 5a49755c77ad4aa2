# The project configured with an interpreter that lacks numpy (a stand-in for a pyenv or conda
# python3 first on PATH): the configuration succeeds, says that Python is off and why, and builds
# nothing of Python; told nothing, it finds SYSTEM_PYTHON (Debian's) and says so.
#   cmake -DSRC=<source> -DWORK=<scratch> -DSYSTEM_PYTHON=<python with numpy or empty> -P python_finder_test.cmake
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
set(fake "${WORK}/python3")
file(WRITE "${fake}" "#!/bin/sh\necho \"ModuleNotFoundError: No module named 'numpy'\" >&2\nexit 1\n")
file(CHMOD "${fake}" PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE)
set(off -DHYPERARM_BUILD_TESTS=OFF -DHYPERARM_BUILD_BENCHMARKS=OFF -DHYPERARM_BUILD_VERIFICATION=OFF
        -DHYPERARM_BUILD_SOLVERS=OFF -DHYPERARM_WITH_MPI=OFF)
execute_process(COMMAND ${CMAKE_COMMAND} -S "${SRC}" -B "${WORK}/told" -DPython3_EXECUTABLE=${fake} ${off}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring with a python3 without numpy failed (${rc}):\n${out}\n${err}")
endif()
if(NOT out MATCHES "hyperarm: Python module OFF: [^\n]*python3 does not import numpy \\(ModuleNotFoundError: No module named 'numpy'\\)")
  message(FATAL_ERROR "no message naming the interpreter and why Python is off:\n${out}")
endif()
if(EXISTS "${WORK}/told/python/Makefile")
  message(FATAL_ERROR "the Python module is configured for an interpreter without numpy")
endif()
if(SYSTEM_PYTHON)
  # PATH's python3 is the one without numpy; /usr/bin/python3 (Debian's) is tried first.
  execute_process(COMMAND ${CMAKE_COMMAND} -E env "PATH=${WORK}:$ENV{PATH}"
                          ${CMAKE_COMMAND} -S "${SRC}" -B "${WORK}/found" ${off}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT out MATCHES "hyperarm: Python module ON, for ${SYSTEM_PYTHON} \\(Python ")
    message(FATAL_ERROR "the system's python with numpy was not found and named (${rc}):\n${out}\n${err}")
  endif()
endif()
file(REMOVE_RECURSE "${WORK}")
