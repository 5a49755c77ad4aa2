#!/usr/bin/env bash
# Installs what is missing, builds hyperarm (the command line and the Python module) and runs the
# main job: `hyperarm run` on the default
# scenario (an unstable segment; corrected observer and output feedback beside the paper's design
# and law; the robustness section beside examples/robust_tip_rate.toml, the most robust shipped design). Writes ./hyperarm-out/report.md
# with figures; a one-screen summary on stdout.
# Extra arguments go to `hyperarm run`, e.g.  bash scripts/run.sh --out /tmp/report --set plant.c=2
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/install-deps.sh" >&2
build="${HYPERARM_BUILD_DIR:-$root/build}"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >&2
cmake --build "$build" --target hyperarm_cli -j "$(nproc)" >&2
# The Python module too (PYTHONPATH=build/python), when CMake found Python with numpy and pybind11.
if [ -f "$build/python/Makefile" ]; then cmake --build "$build" --target hyperarm_python -j "$(nproc)" >&2; fi
exec "$build/solvers/hyperarm" run --set "robustness.compare=$root/examples/robust_tip_rate.toml" "$@"
