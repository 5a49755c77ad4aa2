// The opening example of hyperarm/parallel.hpp, compiled and run by the tests.
#include <cmath>
#include <vector>
#include "hyperarm/parallel.hpp"

int main() {
  // example begin
  std::vector<double> out(1000);
  hyperarm::parallel_for(out.size(), 0, [&](std::size_t i) { out[i] = std::sqrt(double(i)); });
  // out[i] == sqrt(i) for every i, whatever the number of threads (0 = all cores).
  // example end
  for (std::size_t i = 0; i < out.size(); ++i)
    if (out[i] != std::sqrt(double(i))) return 1;
  return 0;
}
