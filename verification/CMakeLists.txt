add_executable(kernel_convergence kernel_convergence.cpp)
target_link_libraries(kernel_convergence PRIVATE hyperarm::hyperarm)
if(HYPERARM_BUILD_TESTS)
  add_test(NAME verification_kernel_convergence
           COMMAND kernel_convergence ${PROJECT_BINARY_DIR}/verification-results)
  set_tests_properties(verification_kernel_convergence PROPERTIES LABELS verification TIMEOUT 900)
endif()

add_executable(fredholm_convergence fredholm_convergence.cpp)
target_link_libraries(fredholm_convergence PRIVATE hyperarm::hyperarm)
if(HYPERARM_BUILD_TESTS)
  add_test(NAME verification_fredholm_convergence
           COMMAND fredholm_convergence ${PROJECT_BINARY_DIR}/verification-results)
  set_tests_properties(verification_fredholm_convergence PROPERTIES LABELS verification TIMEOUT 900)
endif()

add_executable(closed_loop_convergence closed_loop_convergence.cpp)
target_link_libraries(closed_loop_convergence PRIVATE hyperarm::hyperarm)
if(HYPERARM_BUILD_TESTS)
  add_test(NAME verification_closed_loop_convergence
           COMMAND closed_loop_convergence ${PROJECT_BINARY_DIR}/verification-results)
  set_tests_properties(verification_closed_loop_convergence PROPERTIES LABELS verification TIMEOUT 900)
endif()
