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

# The C++ API: Doxygen's XML, warnings as errors.
cat > "$site/Doxyfile" <<DOXY
PROJECT_NAME      = hyperarm
INPUT             = $root/lib/include/hyperarm $root/config/include/hyperarm/config $root/verification/include/hyperarm
FILE_PATTERNS     = *.hpp
OUTPUT_DIRECTORY  = $site/doxygen
GENERATE_HTML     = NO
GENERATE_LATEX    = NO
GENERATE_XML      = YES
EXTRACT_ALL       = YES
MAX_INITIALIZER_LINES = 0
EXCLUDE_SYMBOLS   = detail hyperarm::detail
WARN_IF_UNDOCUMENTED = NO
WARN_AS_ERROR     = FAIL_ON_WARNINGS
QUIET             = YES
DOXY
doxygen "$site/Doxyfile"

# The references generated from the command line and the package.
PYTHONPATH="$build/python" "$py" "$root/docs/gen_reference.py" "$build/solvers/hyperarm" "$src/reference"

HYPERARM_SOURCE="$root" HYPERARM_DOXYGEN_XML="$site/doxygen/xml" \
  "$py" -m sphinx -W --keep-going -q -b html -c "$src" "$src" "$site/html"
echo "docs: $site/html/index.html" >&2
