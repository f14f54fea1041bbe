"""Shared fixtures of the Python package's tests: where the build, the executables and the
bundled shapes are (set by CTest: tests/python/CMakeLists.txt)."""
import os
import subprocess

import pytest

SOURCE = os.environ.get("EBCS_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
BIN = os.environ.get("EBCS_BIN_DIR", os.path.join(SOURCE, "build", "release", "bin"))
PART = os.path.join(SOURCE, "examples", "obj1.wkt")
GRIPPER = os.path.join(SOURCE, "examples", "parallel_jaw_fig5.wkt")
SMALL = 4000  # samples of the quick runs


def run_cli(*args, check=True):
    """ebcs-synthesize (or another executable: args[0] a name without a path) on the command
    line; returns the CompletedProcess."""
    tool, rest = (args[0], args[1:]) if args and args[0].startswith("ebcs-") else \
        ("ebcs-synthesize", args)
    p = subprocess.run([os.path.join(BIN, tool), *map(str, rest)], capture_output=True,
                       text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"{tool} exited {p.returncode}: {p.stderr}")
    return p


@pytest.fixture(scope="session")
def small_run(tmp_path_factory):
    """One quick gravity run through the package, in a folder (shared by read-only tests)."""
    import ebcs
    out = tmp_path_factory.mktemp("small") / "run"
    return ebcs.synthesize(PART, GRIPPER, samples=SMALL, seed=3, out=out, threads=1)
