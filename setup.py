"""The build of the Python package: setuptools' build_ext runs the project's CMake.

The extension hyperarm._core is the CMake target hyperarm_python. Where the project's own build
tree (build/, as scripts/run.sh leaves it) was configured for the interpreter that runs pip (the
same executable once symbolic links and virtual environments are resolved), that tree builds it,
so nothing is compiled twice. Otherwise it is built in a tree of its own (build-pip/cmake, or
$HYPERARM_PIP_CMAKE_DIR) with that interpreter, without the tests, benchmarks, studies and
command line. `pip install -v` shows the build's progress. The version is CMake's project(VERSION).
"""
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = Path(__file__).resolve().parent


def cmake_version():
    text = (ROOT / "CMakeLists.txt").read_text()
    found = re.search(r"project\(\s*hyperarm\s+VERSION\s+([0-9][0-9.]*)", text)
    if not found:
        raise RuntimeError("CMakeLists.txt: no project(hyperarm VERSION x.y.z)")
    return found.group(1)


class CMakeExtension(Extension):
    def __init__(self, name, target):
        super().__init__(name, sources=[])
        self.target = target


def same_interpreter(python):
    """Whether `python` is the interpreter running this build (resolved through links and venvs)."""
    mine = getattr(sys, "_base_executable", sys.executable)
    try:
        return os.path.samefile(os.path.realpath(python), os.path.realpath(mine))
    except OSError:
        return False


def reusable_tree():
    """The project's build/ when it was configured with the Python module for this interpreter."""
    if "HYPERARM_PIP_CMAKE_DIR" in os.environ:
        return None
    cache = ROOT / "build" / "CMakeCache.txt"
    if not cache.is_file():
        return None
    text = cache.read_text(errors="replace")
    python = re.search(r"^Python3_EXECUTABLE:[A-Z]+=(.*)$", text, re.M)
    with_python = re.search(r"^HYPERARM_BUILD_PYTHON:BOOL=(ON|TRUE|1)$", text, re.M)
    if not python or not with_python or not same_interpreter(python.group(1).strip()):
        return None
    return (ROOT / "build").resolve()


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        if shutil.which("cmake") is None:
            raise RuntimeError("hyperarm needs cmake to build (bash scripts/install-deps.sh installs it)")
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", str(os.cpu_count() or 1))
        tree = reusable_tree()
        if tree is not None:
            print(f"hyperarm: building the module in the existing tree {tree}", flush=True)
        else:
            tree = Path(os.environ.get("HYPERARM_PIP_CMAKE_DIR", ROOT / "build-pip" / "cmake")).resolve()
            self.configure(tree)
        subprocess.run(["cmake", "--build", str(tree), "--target", ext.target, "-j", jobs], check=True)
        built = sorted((tree / "python" / "hyperarm").glob("_core*.so"))
        if not built:
            raise RuntimeError(f"the CMake build left no _core*.so in {tree / 'python' / 'hyperarm'}"
                               " (was Python with numpy and pybind11 found? see the configure output)")
        target = Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(built[-1], target)

    @staticmethod
    def configure(tree):
        configure = [
            "cmake", "-S", str(ROOT), "-B", str(tree),
            "-DCMAKE_BUILD_TYPE=Release",
            f"-DPython3_EXECUTABLE={sys.executable}",
            "-DHYPERARM_BUILD_TESTS=OFF", "-DHYPERARM_BUILD_BENCHMARKS=OFF",
            "-DHYPERARM_BUILD_VERIFICATION=OFF", "-DHYPERARM_BUILD_SOLVERS=OFF",
            "-DHYPERARM_BUILD_PYTHON=ON", "-DHYPERARM_WITH_MPI=OFF",
        ]
        subprocess.run(configure, check=True)


(ROOT / "build-pip").mkdir(exist_ok=True)  # egg_info writes its metadata here, not into python/
setup(
    version=cmake_version(),
    ext_modules=[CMakeExtension("hyperarm._core", "hyperarm_python")],
    cmdclass={"build_ext": CMakeBuild},
    options={"build": {"build_base": "build-pip"}, "egg_info": {"egg_base": "build-pip"}},
)
