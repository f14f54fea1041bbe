"""examples/python_cage.py runs as the README says and prints the best cage and its picture;
the generated grippers are ebcs-gripper's."""
import os
import subprocess
import sys

import ebcs
from conftest import SOURCE, run_cli


def test_the_python_example(tmp_path):
    png = tmp_path / "cage.png"
    p = subprocess.run([sys.executable, os.path.join(SOURCE, "examples", "python_cage.py"),
                        "20000", str(png)], capture_output=True, text=True, cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert p.stdout.startswith("best cage: x ")
    assert png.stat().st_size > 5000


def test_generated_grippers_are_ebcs_grippers(tmp_path):
    run_cli("ebcs-gripper", "parallel-jaw", "--jaw-width", 2, "--jaw-height", 10, "--opening", 12,
            "-o", tmp_path / "jaw.wkt", "--quiet")
    assert ebcs.shape(str(tmp_path / "jaw.wkt")) == ebcs.grippers.parallel_jaw(2, 10, 12)
    run_cli("ebcs-gripper", "discs", "--radius", 1.5, "--ring", 3, "--ring-radius", 8,
            "-o", tmp_path / "discs.wkt", "--quiet")
    assert ebcs.shape(str(tmp_path / "discs.wkt")) == \
        ebcs.grippers.disc_fingers(1.5, ring=3, ring_radius=8)
