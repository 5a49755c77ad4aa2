# The studies live in the library (hyperarm/verification.hpp); this program writes their tables.
add_executable(run_verification run_verification.cpp)
target_link_libraries(run_verification PRIVATE hyperarm::hyperarm)
if(HYPERARM_BUILD_TESTS)
  add_test(NAME verification_quick COMMAND run_verification --quick ${PROJECT_BINARY_DIR}/verification-results)
  set_tests_properties(verification_quick PROPERTIES LABELS verification TIMEOUT 900)
endif()
