# The library, in the layers its includes form (each uses only the ones above it):
#   core        names, status, rules, quadrature, grids, time steppers, convergence, metrics, threads
#   kernel      the plant and the Goursat kernel solvers
#   observer    the Fredholm transform, the observer design, error-system spectra
#   closed_loop the control laws, the closed loop, its simulation and modal costs
#   analysis    robustness and tuning
#   export      the observer and law as a discrete-time controller, its C code and its check
#   studies     the analyses the command line reports, on the library's structs (studies.hpp)
add_library(hyperarm
  src/core/fields.cpp
  src/core/rules.cpp
  src/core/quadrature.cpp
  src/core/grid.cpp
  src/core/integrate.cpp
  src/core/convergence.cpp
  src/core/metrics.cpp
  src/core/parallel.cpp
  src/core/version.cpp
  src/kernel/plant.cpp
  src/kernel/taper.cpp
  src/kernel/equilibrium.cpp
  src/kernel/goursat.cpp
  src/kernel/lattice_interpolation.cpp
  src/kernel/lattice_march.cpp
  src/kernel/lattice_extrapolation.cpp
  src/kernel/lattice_sparse.cpp
  src/kernel/goursat_spectral.cpp
  src/kernel/kernels.cpp
  src/observer/fredholm.cpp
  src/observer/observer.cpp
  src/observer/tapered.cpp
  src/observer/spectrum.cpp
  src/closed_loop/control/laws.cpp
  src/closed_loop/control/none.cpp
  src/closed_loop/control/paper.cpp
  src/closed_loop/control/backstepping.cpp
  src/closed_loop/closed_loop.cpp
  src/closed_loop/simulate.cpp
  src/closed_loop/set_point.cpp
  src/closed_loop/schedule.cpp
  src/closed_loop/modal.cpp
  src/closed_loop/arm.cpp
  src/closed_loop/environment.cpp
  src/analysis/robustness.cpp
  src/analysis/optimize.cpp
  src/analysis/tuning.cpp
  src/export/discrete.cpp
  src/export/codegen.cpp
  src/export/check.cpp
  src/export/state.cpp
  src/export/modal_plant.cpp
  src/export/loop_roots.cpp
  src/export/rod_run.cpp
  src/export/scheduled.cpp
  src/closed_loop/coupled.cpp
  src/export/coupled_loop.cpp
  src/export/coupled_design.cpp
  src/export/coupled_response.cpp
  src/rod/rod.cpp
  src/rod/rod_prestress.cpp
  src/rod/reduction.cpp
  src/rod/rod_loop.cpp
  src/rod/rod_plant.cpp
  src/rod/validity.cpp
  src/studies/studies.cpp
)
add_library(hyperarm::hyperarm ALIAS hyperarm)
# The one version (project(VERSION)), compiled into version.cpp alone.
set_source_files_properties(src/core/version.cpp PROPERTIES
                            COMPILE_DEFINITIONS "HYPERARM_VERSION=\"${PROJECT_VERSION}\"")
target_compile_features(hyperarm PUBLIC cxx_std_20)
target_include_directories(hyperarm PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(hyperarm PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hyperarm
  PUBLIC Eigen3::Eigen
  PRIVATE SuiteSparse::UMFPACK SuiteSparse::SPQR SuiteSparse::CHOLMOD SuiteSparse::KLU NLopt::nlopt)
find_package(Threads REQUIRED)
target_link_libraries(hyperarm PUBLIC Threads::Threads)
target_compile_options(hyperarm PRIVATE -Wall -Wextra -Wpedantic)
set_target_properties(hyperarm PROPERTIES POSITION_INDEPENDENT_CODE ON)
