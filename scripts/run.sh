#!/usr/bin/env bash
# Installs what is missing, builds hyperarm and runs the main job: the kernel solve of the
# default scenario (observer kernels k0, k1, controller kernel kappa; JSON on stdout).
# Extra arguments go to `hyperarm kernel`, e.g.  bash scripts/run.sh --method marching
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/install-deps.sh" >&2
build="${HYPERARM_BUILD_DIR:-$root/build}"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >&2
cmake --build "$build" --target hyperarm_cli -j "$(nproc)" >&2
exec "$build/solvers/hyperarm" kernel --json "$@"
