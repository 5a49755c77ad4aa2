"""The generated command-line reference lists every key of `hyperarm keys` and every command of
`hyperarm --help` (CTest: docs_reference).

    python3 tests/check_reference.py HYPERARM_CLI"""
import re
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "docs"))
import gen_reference  # noqa: E402


def main(exe):
    keys = [line.split()[0] for line in subprocess.run([exe, "keys"], capture_output=True, text=True,
                                                       check=True).stdout.splitlines() if line.strip()]
    page = gen_reference.command_line_page(exe)
    listed = re.findall(r"^\| `([^`]+)` \|", page, re.M)
    missing = [k for k in keys if k not in listed]
    extra = [k for k in listed if k not in keys]
    help_text = subprocess.run([exe, "--help"], capture_output=True, text=True, check=True).stdout
    commands = re.findall(r"^  ([a-z][a-z-]+)\s{2,}", help_text.split("Subcommands:")[1], re.M)
    unlisted = [c for c in commands if f"## hyperarm {c}\n" not in page]
    print(f"reference: {len(listed)} keys listed of {len(keys)}, {len(commands)} commands")
    if missing or extra or unlisted or len(keys) < 50:
        print(f"missing keys {missing}, keys not in `hyperarm keys` {extra}, commands missing {unlisted}")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
