# The interpreter the Python module is built for. Sets HYPERARM_WITH_PYTHON (ON or OFF) and, when
# ON, Python3_EXECUTABLE, the Python3 and pybind11 packages and HYPERARM_PYTHON_INSTALL_DIR.
#
# Told which (-DPython3_EXECUTABLE=...), it takes that interpreter or none. Otherwise it takes the
# first of Debian's /usr/bin/python3 and the `python3` on PATH (pyenv's, conda's, a venv's) that
# imports numpy. Either way it says which it uses, or why Python is off; it never stops the
# configuration.
set(HYPERARM_WITH_PYTHON OFF)
set(hyperarm_python_candidates "")
if(Python3_EXECUTABLE)
  list(APPEND hyperarm_python_candidates "${Python3_EXECUTABLE}")
else()
  if(EXISTS /usr/bin/python3)
    list(APPEND hyperarm_python_candidates /usr/bin/python3)
  endif()
  find_program(hyperarm_path_python3 NAMES python3 NO_CACHE)
  if(hyperarm_path_python3)
    list(APPEND hyperarm_python_candidates "${hyperarm_path_python3}")
  endif()
  list(REMOVE_DUPLICATES hyperarm_python_candidates)
endif()

set(hyperarm_python_why "")
set(hyperarm_python "")
foreach(py IN LISTS hyperarm_python_candidates)
  execute_process(COMMAND "${py}" -c "import numpy" RESULT_VARIABLE rc OUTPUT_QUIET
                  ERROR_VARIABLE err ERROR_STRIP_TRAILING_WHITESPACE)
  if(rc EQUAL 0)
    set(hyperarm_python "${py}")
    break()
  endif()
  string(REGEX MATCH "[A-Za-z]*Error: [^\n]*" why "${err}")  # Python's own words, else pyenv's first line
  if(NOT why)
    string(REGEX REPLACE "\n.*" "" why "${err}")
  endif()
  list(APPEND hyperarm_python_why "${py} does not import numpy (${why})")
endforeach()

if(NOT hyperarm_python_candidates)
  set(hyperarm_python_why "no python3 found")
elseif(hyperarm_python)
  set(Python3_EXECUTABLE "${hyperarm_python}" CACHE FILEPATH "The interpreter the Python module is built for" FORCE)
  find_package(Python3 COMPONENTS Interpreter Development.Module NumPy QUIET)
  if(NOT Python3_FOUND OR NOT Python3_NumPy_FOUND)
    set(hyperarm_python_why "${hyperarm_python}: no development files (Debian: python3-dev) or numpy headers")
  else()
    find_package(pybind11 CONFIG QUIET)  # with Python3 found first, pybind11 builds for it
    if(NOT pybind11_FOUND)
      set(hyperarm_python_why "pybind11 not found (Debian: pybind11-dev; or -Dpybind11_DIR=...)")
    else()
      set(HYPERARM_WITH_PYTHON ON)
    endif()
  endif()
endif()

if(HYPERARM_WITH_PYTHON)
  # Debian's interpreter reads /usr/local/lib/python3.X/dist-packages; others site-packages.
  execute_process(COMMAND "${Python3_EXECUTABLE}" -c
                  "import sys; print('dist-packages' if any(p.endswith('dist-packages') for p in sys.path) else 'site-packages')"
                  OUTPUT_VARIABLE hyperarm_py_packages OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(HYPERARM_PYTHON_INSTALL_DIR
      "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/${hyperarm_py_packages}"
      CACHE STRING "Where the Python package goes, relative to the install prefix")
  message(STATUS "hyperarm: Python module ON, for ${Python3_EXECUTABLE} (Python ${Python3_VERSION}, "
                 "numpy ${Python3_NumPy_VERSION}, pybind11 ${pybind11_VERSION})")
else()
  string(REPLACE ";" "; " hyperarm_python_why "${hyperarm_python_why}")
  message(STATUS "hyperarm: Python module OFF: ${hyperarm_python_why}. "
                 "Pass -DPython3_EXECUTABLE=<a python3 with numpy> (Debian's: /usr/bin/python3)")
endif()
