#!/usr/bin/env bash
# Runs the benchmark programs on one core and writes docs/benchmarks.md from their JSON output:
# the machine, the date, the repetitions, each benchmark's median (and spread) and its change
# against the page it replaces (as a multiple of the same run's BM_Baseline; a regression beyond
# 1.5x is marked and printed), so that the measurements live in one generated page. The JSON files
# stay in $build/benchmark-results/. bench_installed is built against the installed package (the
# build installed into $build/benchmark-results/prefix), as a user's own program is.
#   bash scripts/benchmarks.sh              # every program, 5 repetitions
#   REPS=3 bash scripts/benchmarks.sh bench_kernels bench_observer
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${HYPERARM_BUILD_DIR:-$root/build}"
reps="${REPS:-5}"
programs=("$@")
all=(bench_kernels bench_observer bench_closed_loop bench_tuning bench_robustness bench_export bench_rod bench_installed)
[ ${#programs[@]} -eq 0 ] && programs=("${all[@]}")
targets=()
for p in "${programs[@]}"; do [ "$p" != bench_installed ] && targets+=("$p"); done
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DHYPERARM_BUILD_BENCHMARKS=ON >/dev/null
cmake --build "$build" ${targets[@]:+--target "${targets[@]}"} -j "$(nproc)" >/dev/null
# The Python comparison (examples/python/reaction_diffusion.py) when the module is built.
py=/usr/bin/python3
[ -x "$py" ] || py=python3
if [ -f "$build/python/Makefile" ]; then cmake --build "$build" --target hyperarm_python -j "$(nproc)" >/dev/null; fi
out="$build/benchmark-results"
mkdir -p "$out"
cp "$root/docs/benchmarks.md" "$out/previous.md" 2>/dev/null || : >"$out/previous.md"
if [[ " ${programs[*]} " == *" bench_installed "* ]]; then
  cmake --build "$build" -j "$(nproc)" >/dev/null
  rm -rf "$out/prefix" "$out/installed-build"
  cmake --install "$build" --prefix "$out/prefix" >/dev/null
  cmake -S "$root/benchmarks/installed" -B "$out/installed-build" -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_PREFIX_PATH="$out/prefix" -DHYPERARM_EXAMPLES="$root/examples" >/dev/null
  cmake --build "$out/installed-build" -j "$(nproc)" >/dev/null
fi
pin=()
command -v taskset >/dev/null && [ "$(nproc)" -gt 1 ] && pin=(taskset -c 1)
for p in "${programs[@]}"; do
  echo "benchmarks: $p ($reps repetitions)" >&2
  exe="$build/benchmarks/$p"
  [ "$p" = bench_installed ] && exe="$out/installed-build/bench_installed"
  rm -f "$out/$p.json"
  "${pin[@]}" "$exe" --benchmark_repetitions="$reps" --benchmark_report_aggregates_only=true \
    --benchmark_out="$out/$p.json" --benchmark_out_format=json >/dev/null
done
# Programs not run this time keep their previous section: the page lists every program, in one order.
ran="$(IFS=,; echo "${programs[*]}")"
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
# The same work from Python and from the command line (benchmarks/python_calls.py), pinned.
rm -f "$out/python_calls.txt"
if [ -d "$build/python/hyperarm" ] && [ -x "$build/solvers/hyperarm" ] &&
   PYTHONPATH="$build/python" "$py" -c "import hyperarm" 2>/dev/null; then
  echo "benchmarks: benchmarks/python_calls.py ($reps repetitions)" >&2
  PYTHONPATH="$build/python" "${pin[@]}" "$py" "$root/benchmarks/python_calls.py" --cli "$build/solvers/hyperarm" \
    --repeat "$reps" > "$out/python_calls.txt"
fi
HYPERARM_CPU="$(sed -n 's/^model name\s*: //p' /proc/cpuinfo | head -1)" HYPERARM_REPS="$reps" \
HYPERARM_CXX="$(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$build/CMakeCache.txt") $("$(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$build/CMakeCache.txt")" -dumpfullversion)" \
  python3 "$root/benchmarks/results_page.py" "$out" --previous "$out/previous.md" --ran "$ran" "${all[@]}" \
  > "$out/benchmarks.md"
mv "$out/benchmarks.md" "$root/docs/benchmarks.md"
echo "benchmarks: wrote docs/benchmarks.md" >&2
