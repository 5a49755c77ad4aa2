# The verification studies (manufactured solutions, convergence studies, spectral proofs) as a
# library of their own (hyperarm::verification), and the program that writes their tables.
add_library(hyperarm_verification src/manufactured.cpp src/verification.cpp)
add_library(hyperarm::verification ALIAS hyperarm_verification)
set_target_properties(hyperarm_verification PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME verification)
target_include_directories(hyperarm_verification PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hyperarm_verification PUBLIC hyperarm::hyperarm)
target_compile_options(hyperarm_verification PRIVATE -Wall -Wextra -Wpedantic)

if(HYPERARM_BUILD_VERIFICATION)
  add_executable(run_verification run_verification.cpp)
  target_link_libraries(run_verification PRIVATE hyperarm::verification)
  if(HYPERARM_BUILD_TESTS)
    add_test(NAME verification_quick COMMAND run_verification --quick ${PROJECT_BINARY_DIR}/verification-results)
    set_tests_properties(verification_quick PROPERTIES LABELS verification TIMEOUT 900)
  endif()
endif()
