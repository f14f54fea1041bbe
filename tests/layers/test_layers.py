"""The layer-order check (check_layers.py) passes on this tree and fails on an upward
include, a stage that includes another stage, a pipeline that includes one it does not
link, and a unit test outside the folder of the layer it tests."""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.environ.get("EBCS_SOURCE_DIR", os.path.join(HERE, "..", ".."))
CHECK = os.path.join(HERE, "check_layers.py")


def run(root):
    return subprocess.run([sys.executable, CHECK, root], capture_output=True, text=True)


class Layers(unittest.TestCase):
    def test_this_tree_follows_the_order(self):
        p = run(SOURCE)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        self.assertIn("layers, bottom up: util, geometry", p.stdout)

    def bad_tree(self, path, include):
        tmp = tempfile.mkdtemp()
        self.addCleanup(shutil.rmtree, tmp)
        for f in ("common/CMakeLists.txt", "pipelines/CMakeLists.txt",
                  "pipelines/python/CMakeLists.txt"):
            os.makedirs(os.path.join(tmp, os.path.dirname(f)), exist_ok=True)
            shutil.copy(os.path.join(SOURCE, f), os.path.join(tmp, f))
        os.makedirs(os.path.join(tmp, os.path.dirname(path)), exist_ok=True)
        with open(os.path.join(tmp, path), "w") as f:
            f.write(f'#pragma once\n#include <vector>\n#include "{include}"\n')
        return run(tmp)

    def test_an_upward_include_fails(self):
        p = self.bad_tree("common/geometry/x.h", "common/io/samples_file.h")
        self.assertEqual(p.returncode, 1)
        self.assertIn("common/geometry/x.h:3: includes common/io/samples_file.h: io is not below "
                      "geometry", p.stdout)

    def test_a_stage_including_a_stage_fails(self):
        p = self.bad_tree("stages/filtration/x.cpp", "stages/sample/sample_stage.h")
        self.assertEqual(p.returncode, 1)
        self.assertIn("a stage depends on common/ only", p.stdout)

    def test_a_pipeline_including_an_unlinked_one_fails(self):
        p = self.bad_tree("pipelines/verify/x.cpp", "pipelines/synthesize/synthesize.h")
        self.assertEqual(p.returncode, 1)
        self.assertIn("pipelines/verify does not link pipelines/synthesize", p.stdout)

    def test_a_unit_test_outside_its_layer_fails(self):
        p = self.bad_tree("tests/unit/test_loose.cpp", "common/geometry/shape.h")
        self.assertEqual(p.returncode, 1)
        self.assertIn("tests/unit/test_loose.cpp: a unit test lives in tests/unit/<layer>/",
                      p.stdout)
        p = self.bad_tree("tests/unit/io/test_misplaced.cpp", "common/geometry/shape.h")
        self.assertEqual(p.returncode, 1)
        self.assertIn("tests/unit/io/test_misplaced.cpp: includes no common/io header", p.stdout)
        p = self.bad_tree("tests/unit/geometry/test_placed.cpp", "common/geometry/shape.h")
        self.assertEqual(p.returncode, 0, p.stdout)


if __name__ == "__main__":
    unittest.main()
