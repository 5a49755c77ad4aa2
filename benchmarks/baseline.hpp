// The machine's own speed, measured in every benchmark program's run: the page divides each median
// by this one of the same run, so that a figure compared with the previous page's is compared as a
// ratio to work that does not change (benchmarks/results_page.py marks a ratio grown past 1.5x as
// a regression), not as an absolute time that moves with the machine's load and clock.
#pragma once

#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

// A fixed amount of arithmetic and memory traffic, written without the library: a 128 x 128
// matrix product by three loops, then a dependent chain of 10^5 square roots.
static void BM_Baseline(benchmark::State& state) {
  constexpr int n = 128;
  std::vector<double> a(n * n), b(n * n), c(n * n);
  for (int i = 0; i < n * n; ++i) {
    a[i] = std::sin(0.001 * i);
    b[i] = std::cos(0.002 * i);
  }
  for (auto _ : state) {
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < n; ++k) {
        const double aik = a[i * n + k];
        for (int j = 0; j < n; ++j) c[i * n + j] += aik * b[k * n + j];
      }
    double x = 2.0;
    for (int i = 0; i < 100000; ++i) x = std::sqrt(x + 1.0);
    benchmark::DoNotOptimize(x);
    benchmark::DoNotOptimize(c.data());
  }
}
BENCHMARK(BM_Baseline)->Unit(benchmark::kMicrosecond);
