cmake_minimum_required(VERSION 3.20)
project(hyperarm VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Boundary observers and boundary control of continuum arm segments by backstepping")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# As a subproject (add_subdirectory, FetchContent) the tests and benchmarks are off unless asked for.
string(COMPARE EQUAL "${CMAKE_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}" HYPERARM_TOP_LEVEL)
option(HYPERARM_BUILD_TESTS "Build the GoogleTest suite" ${HYPERARM_TOP_LEVEL})
option(HYPERARM_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${HYPERARM_TOP_LEVEL})
option(HYPERARM_BUILD_VERIFICATION "Build the convergence studies" ON)
option(HYPERARM_BUILD_SOLVERS "Build the hyperarm command line" ON)
option(HYPERARM_BUILD_PYTHON "Build the Python package (pybind11) when Python 3, numpy and pybind11 are found" ON)
option(HYPERARM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)

if(HYPERARM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SuiteSparse REQUIRED COMPONENTS UMFPACK CHOLMOD SPQR KLU)
find_package(NLopt 2.7 REQUIRED)
# MPI for campaigns over a cluster: on by default when found; off, everything runs on one rank.
find_package(MPI COMPONENTS CXX QUIET)
include(CMakeDependentOption)
cmake_dependent_option(HYPERARM_WITH_MPI "Build the command line with MPI (campaigns over ranks)" ON
                       "MPI_CXX_FOUND" OFF)
message(STATUS "hyperarm: MPI ${HYPERARM_WITH_MPI}")

add_subdirectory(lib)
add_subdirectory(config)
add_subdirectory(verification)

# Python (optional): on when an interpreter with numpy, its development files and pybind11 are
# found (cmake/HyperarmPython.cmake says which, or why not). Uses the configuration library.
set(HYPERARM_WITH_PYTHON OFF)
if(HYPERARM_BUILD_PYTHON AND NOT HYPERARM_SANITIZE)
  include(HyperarmPython)
endif()

if(HYPERARM_BUILD_SOLVERS)
  add_subdirectory(solvers)
endif()

if(HYPERARM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(HYPERARM_WITH_PYTHON)
  add_subdirectory(python)
endif()

if(HYPERARM_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

# ---- package export: find_package(hyperarm) + hyperarm::hyperarm ----
include(CMakePackageConfigHelpers)
install(TARGETS hyperarm hyperarm_config hyperarm_verification EXPORT hyperarmTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY lib/include/hyperarm config/include/hyperarm verification/include/hyperarm
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT hyperarmTargets NAMESPACE hyperarm::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hyperarm)
configure_package_config_file(cmake/hyperarmConfig.cmake.in
        ${CMAKE_CURRENT_BINARY_DIR}/hyperarmConfig.cmake
        INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hyperarm)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/hyperarmConfigVersion.cmake
        COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/hyperarmConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/hyperarmConfigVersion.cmake
              cmake/FindSuiteSparse.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hyperarm)
