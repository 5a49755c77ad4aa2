"""The committed type stubs are the ones python/gen_stubs.py writes from the built module."""
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def test_stubs_are_current(tmp_path):
    out = tmp_path / "_core.pyi"
    subprocess.run([sys.executable, os.path.join(HERE, "..", "gen_stubs.py"), str(out)], check=True)
    committed = open(os.path.join(HERE, "..", "hyperarm", "_core.pyi")).read()
    assert out.read_text() == committed, "regenerate: python3 python/gen_stubs.py python/hyperarm/_core.pyi"
    compile(committed, "_core.pyi", "exec")  # valid Python
