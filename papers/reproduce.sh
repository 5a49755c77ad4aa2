#!/usr/bin/env bash
# Regenerates every table and figure of papers/README.md into papers/out (or $1).
# Needs the build of scripts/run.sh (build/solvers/hyperarm); builds it if missing.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$root/papers/out}"
bin="${HYPERARM_BIN:-$root/build/solvers/hyperarm}"
if [ ! -x "$bin" ]; then
  cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$root/build" --target hyperarm_cli -j "$(nproc)" >/dev/null
fi
mkdir -p "$out"
cfg="$root/papers/configs"
echo "E2: least-squares residual of the printed kernel system"
"$bin" kernel-system --variant paper --grids 16,32,64,128,256 | tee "$out/E2_paper.txt"
"$bin" kernel-system --variant corrected --grids 16,32,64,128,256 | tee "$out/E2_corrected.txt"
"$bin" kernel-system --variant paper --set observer.cbar=3 --grids 16,64 | tee "$out/E2_c_equals_cbar.txt"
echo "E3: the printed gains"
"$bin" spectrum --set observer.variant=paper --set spectrum.discretisation=collocation --set spectrum.N=32 | tee "$out/E3_paper.txt"
"$bin" spectrum --set spectrum.discretisation=collocation --set spectrum.N=32 | tee "$out/E3_corrected.txt"
for c in 1 2 3; do
  "$bin" spectrum --set observer.variant=paper --set plant.c=$c --set spectrum.discretisation=collocation --set spectrum.N=32 --modes 2 | tee "$out/E3_paper_c$c.txt"
done
echo "E4: cbar = 0"
"$bin" spectrum --set observer.cbar=0 --modes 4 | tee "$out/E4.txt"
echo "E5: the static law (4.14)"
for c in 1 2 3; do
  "$bin" spectrum --system closed_loop --set controller.type=paper --set observer.cbar=-4 --set simulation.N=100 --set plant.c=$c --modes 2 | tee "$out/E5_paper_c$c.txt"
  "$bin" spectrum --system closed_loop --set controller.type=output_feedback --set observer.cbar=-4 --set simulation.N=100 --set plant.c=$c --modes 2 | tee "$out/E5_backstepping_c$c.txt"
done
echo "E6: an unreachable curve"
"$bin" simulate --out "$out/E6" --set reference.curve=0,0.3 --set simulation.t_end=40 | tee "$out/E6.txt"
echo "The two settings side by side (figures)"
"$bin" run "$cfg/corrected_setting.toml" --out "$out/corrected" | tee "$out/corrected.txt"
"$bin" spectrum "$cfg/paper_setting.toml" --modes 4 | tee "$out/paper_setting_spectrum.txt"
"$bin" simulate "$cfg/paper_setting.toml" --out "$out/paper_setting" 2>&1 | tee "$out/paper_setting_refused.txt" || true   # refused: cbar = 0 does not decay
echo "wrote $out"
