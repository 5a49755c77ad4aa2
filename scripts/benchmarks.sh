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
[ ${#programs[@]} -eq 0 ] && programs=(bench_kernels bench_observer bench_closed_loop bench_tuning bench_robustness bench_export)
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DHYPERARM_BUILD_BENCHMARKS=ON >/dev/null
cmake --build "$build" --target "${programs[@]}" -j "$(nproc)" >/dev/null
# The Python comparison (examples/python/reaction_diffusion.py) when the module is built.
py=/usr/bin/python3
[ -x "$py" ] || py=python3
if [ -f "$build/python/Makefile" ]; then cmake --build "$build" --target hyperarm_python -j "$(nproc)" >/dev/null; fi
out="$build/benchmark-results"
mkdir -p "$out"
pin=()
command -v taskset >/dev/null && [ "$(nproc)" -gt 1 ] && pin=(taskset -c 1)
for p in "${programs[@]}"; do
  echo "benchmarks: $p ($reps repetitions)" >&2
  "${pin[@]}" "$build/benchmarks/$p" --benchmark_repetitions="$reps" --benchmark_report_aggregates_only=true \
    --benchmark_out="$out/$p.json" --benchmark_out_format=json >/dev/null
done
rm -f "$out/reaction_diffusion.txt"
if [ -d "$build/python/hyperarm" ] && PYTHONPATH="$build/python" "$py" -c "import hyperarm" 2>/dev/null; then
  echo "benchmarks: examples/python/reaction_diffusion.py ($reps repetitions)" >&2
  PYTHONPATH="$build/python" "${pin[@]}" "$py" "$root/examples/python/reaction_diffusion.py" --repeat "$reps" \
    > "$out/reaction_diffusion.txt"
fi
# The environments' throughput and accuracy against a numpy peer (benchmarks/env_throughput.py), on
# both cores: its VectorArmEnv row runs two threads.
rm -f "$out/env_throughput.txt"
if [ -d "$build/python/hyperarm" ] && PYTHONPATH="$build/python" "$py" -c "import hyperarm" 2>/dev/null; then
  echo "benchmarks: benchmarks/env_throughput.py ($reps repetitions)" >&2
  PYTHONPATH="$build/python" "$py" "$root/benchmarks/env_throughput.py" --repeat "$reps" > "$out/env_throughput.txt"
fi
HYPERARM_CPU="$(sed -n 's/^model name\s*: //p' /proc/cpuinfo | head -1)" HYPERARM_REPS="$reps" \
HYPERARM_CXX="$(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$build/CMakeCache.txt") $("$(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$build/CMakeCache.txt")" -dumpfullversion)" \
  python3 "$root/benchmarks/results_page.py" "$out" "${programs[@]}" > "$root/docs/benchmarks.md"
echo "benchmarks: wrote docs/benchmarks.md" >&2
