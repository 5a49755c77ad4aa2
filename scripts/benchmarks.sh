#!/usr/bin/env bash
# Runs the benchmark programs on one core and writes docs/benchmarks.md from their JSON output:
# the machine, the date, the repetitions and each benchmark's median (and spread), so that the
# measurements live in one generated page. The JSON files stay in $build/benchmark-results/.
#   bash scripts/benchmarks.sh              # every program, 5 repetitions
#   REPS=3 bash scripts/benchmarks.sh bench_kernels bench_observer
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${HYPERARM_BUILD_DIR:-$root/build}"
reps="${REPS:-5}"
programs=("$@")
[ ${#programs[@]} -eq 0 ] && programs=(bench_kernels bench_observer bench_closed_loop bench_tuning bench_robustness)
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DHYPERARM_BUILD_BENCHMARKS=ON >/dev/null
cmake --build "$build" --target "${programs[@]}" -j "$(nproc)" >/dev/null
out="$build/benchmark-results"
mkdir -p "$out"
pin=()
command -v taskset >/dev/null && [ "$(nproc)" -gt 1 ] && pin=(taskset -c 1)
for p in "${programs[@]}"; do
  echo "benchmarks: $p ($reps repetitions)" >&2
  "${pin[@]}" "$build/benchmarks/$p" --benchmark_repetitions="$reps" --benchmark_report_aggregates_only=true \
    --benchmark_out="$out/$p.json" --benchmark_out_format=json >/dev/null
done
HYPERARM_CPU="$(sed -n 's/^model name\s*: //p' /proc/cpuinfo | head -1)" HYPERARM_REPS="$reps" \
HYPERARM_CXX="$(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$build/CMakeCache.txt") $("$(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$build/CMakeCache.txt")" -dumpfullversion)" \
  python3 "$root/benchmarks/results_page.py" "$out" "${programs[@]}" > "$root/docs/benchmarks.md"
echo "benchmarks: wrote docs/benchmarks.md" >&2
