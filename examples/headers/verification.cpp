// The opening example of hyperarm/verification.hpp, compiled and run by the tests.
#include <iostream>
#include "hyperarm/verification.hpp"

int main() {
  int failed = 0;
  // example begin
  for (const auto& s : hyperarm::run_verification(/*quick=*/true))
    if (!s.pass) std::cerr << s.id << ": " << s.criterion << '\n', ++failed;
  // example end
  return failed == 0 ? 0 : 1;
}
