# Sphinx configuration of the documentation site (bash scripts/docs.sh). The Markdown pages are
# read by myst-parser; the C++ API comes from Doxygen's XML through breathe; the command-line,
# key and Python references are generated (docs/gen_reference.py). Warnings fail the build (-W).
import os
import re
from pathlib import Path

root = Path(__file__).resolve().parent
source_root = Path(os.environ.get("HYPERARM_SOURCE", root.parent))
version = release = re.search(r"project\(\s*hyperarm\s+VERSION\s+([0-9.]+)",
                              (source_root / "CMakeLists.txt").read_text()).group(1)
project = "hyperarm"
author = "The hyperarm authors"
copyright = "2026, The hyperarm authors (BSD-3-Clause)"

extensions = ["myst_parser", "breathe"]
source_suffix = {".md": "markdown", ".rst": "restructuredtext"}
myst_enable_extensions = ["dollarmath"]
myst_heading_anchors = 3
exclude_patterns = ["_build", "conf.py", "gen_reference.py"]

breathe_projects = {"hyperarm": os.environ.get("HYPERARM_DOXYGEN_XML", str(root / "_doxygen" / "xml"))}
breathe_default_project = "hyperarm"
breathe_default_members = ("members",)

html_theme = "alabaster"
html_title = f"hyperarm {version}"
