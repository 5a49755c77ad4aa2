add_library(hyperarm
  src/quadrature.cpp
  src/plant.cpp
  src/convergence.cpp
  src/goursat.cpp
  src/goursat_lattice.cpp
  src/goursat_spectral.cpp
  src/kernels.cpp
  src/manufactured.cpp
  src/fredholm.cpp
  src/observer.cpp
  src/spectrum.cpp
  src/rules.cpp
  src/grid.cpp
  src/metrics.cpp
  src/integrate.cpp
  src/control/laws.cpp
  src/control/none.cpp
  src/control/paper.cpp
  src/control/backstepping.cpp
  src/closed_loop.cpp
  src/simulate.cpp
  src/modal.cpp
  src/robustness.cpp
  src/parallel.cpp
  src/tuning.cpp
  src/verification.cpp
)
add_library(hyperarm::hyperarm ALIAS hyperarm)
target_compile_features(hyperarm PUBLIC cxx_std_20)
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
