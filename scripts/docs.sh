#!/usr/bin/env bash
# Builds the documentation site into $build/docs/html: Doxygen's XML of the public headers,
# the generated references (command line, keys, Python API), then Sphinx with breathe and
# myst-parser over docs/. Any warning fails the build. Needs the command line and the Python
# module built (this script builds them).
#   bash scripts/docs.sh && xdg-open build/docs/html/index.html
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${HYPERARM_BUILD_DIR:-$root/build}"
py=/usr/bin/python3  # Debian's, with sphinx, breathe and myst-parser (and the module's numpy)
[ -x "$py" ] || py=python3
bash "$root/scripts/install-deps.sh" >&2
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >&2
cmake --build "$build" --target hyperarm_cli hyperarm_python -j "$(nproc)" >&2

site="$build/docs"
src="$site/src"
rm -rf "$src" "$site/html" "$site/doxygen"
mkdir -p "$src" "$site/doxygen"
cp -r "$root/docs/." "$src/"
cp "$root/papers/README.md" "$src/errata.md"
ln -sfn "$root/examples" "$site/examples"  # the pages include ../examples/... as in the source tree

# The C++ API: Doxygen's XML, warnings as errors; each field's brief is its table row's
# (docs/field_docs.py, Doxygen's input filter).
cat > "$site/Doxyfile" <<DOXY
PROJECT_NAME      = hyperarm
INPUT             = $root/lib/include/hyperarm $root/config/include/hyperarm/config $root/verification/include/hyperarm
FILE_PATTERNS     = *.hpp
INPUT_FILTER      = "$py $root/docs/field_docs.py"
OUTPUT_DIRECTORY  = $site/doxygen
GENERATE_HTML     = NO
GENERATE_LATEX    = NO
GENERATE_XML      = YES
EXTRACT_ALL       = NO
MAX_INITIALIZER_LINES = 0
EXCLUDE_SYMBOLS   = detail hyperarm::detail hyperarm::EnumNames
WARN_IF_UNDOCUMENTED = YES
DISTRIBUTE_GROUP_DOC = YES
WARN_AS_ERROR     = FAIL_ON_WARNINGS
QUIET             = YES
FULL_PATH_NAMES   = YES
STRIP_FROM_PATH   = $root/lib/include $root/config/include $root/verification/include
STRIP_FROM_INC_PATH = $root/lib/include $root/config/include $root/verification/include
DOXY
doxygen "$site/Doxyfile"

# The tutorials' figures, drawn by the commands themselves on this build (they cannot go stale).
cli="$build/solvers/hyperarm"
runs="$site/runs"
fig="$src/figures"
rm -rf "$runs"
mkdir -p "$runs" "$fig"
"$cli" run --set "robustness.compare=$root/examples/robust_tip_rate.toml" --out "$runs/run" >&2
for f in tip_angle observer_error torque gains eigenvalues kernels backbone robustness_maps perturbed exported; do
  cp "$runs/run/$f.png" "$fig/"
done
"$cli" verify --quick --out "$runs/verify" >&2
cp "$runs/verify/overview.png" "$fig/verification.png"
"$cli" sweep --quiet --over truth.a=0.8:1.2:9 --over truth.c=2.4:3.6:9 --out "$runs/sweep" >&2
cp "$runs/sweep/heatmap.png" "$fig/"
"$cli" tune "$root/examples/tune.toml" --quiet --out "$runs/tune" >&2
cp "$runs/tune/history.png" "$fig/tuning.png"
"$cli" robustness "$root/examples/robust_tip_rate.toml" --out "$runs/robustness" >&2
cp "$runs/robustness/map.png" "$fig/robust_map.png"
PYTHONPATH="$build/python" "$py" "$root/examples/python/arm.py" --out "$runs/python" >&2
cp "$runs/python/arm.png" "$fig/python_arm.png"
PYTHONPATH="$build/python" "$py" "$root/examples/python/env_policies.py" --out "$runs/python" >&2
cp "$runs/python/env_policies.png" "$fig/"

# The references generated from the command line and the package.
PYTHONPATH="$build/python" "$py" "$root/docs/gen_reference.py" "$build/solvers/hyperarm" "$src/reference" "$site/doxygen/xml"

HYPERARM_SOURCE="$root" HYPERARM_DOXYGEN_XML="$site/doxygen/xml" \
  "$py" -m sphinx -W --keep-going -q -b html -c "$src" "$src" "$site/html"
echo "docs: $site/html/index.html" >&2
