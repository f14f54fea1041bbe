"""The reports in a real browser: Debian's Chromium, headless, driven by playwright-core from
the npm registry (installed into the build folder on first use). For the report of a run and
of a small sweep: no console or page errors, no network request at all, a click on a column
header sorts the table (then a second click reverses it), and a screenshot is kept as a test
artefact in <build>/test-artefacts/."""
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "sweep"))
from sweep_support import run_sweep, small_config, write_config  # noqa: E402
from test_render import render, synthesize  # noqa: E402

BIN = os.environ.get("EBCS_BIN_DIR", "")
BUILD = os.path.dirname(BIN.rstrip("/")) if BIN else tempfile.gettempdir()
ARTEFACTS = os.path.join(BUILD, "test-artefacts")
NODE_DIR = os.path.join(BUILD, "node")
PLAYWRIGHT = "playwright-core@1"


def sh(cmd, **kw):
    return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, **kw)


def ensure_browser():
    if not os.path.exists("/usr/bin/chromium"):
        if os.geteuid() != 0:
            raise unittest.SkipTest("chromium is missing and installing it needs root")
        env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
        sh(["apt-get", "update", "-qq"], env=env)
        r = sh(["apt-get", "install", "-y", "-qq", "chromium"], env=env)
        if r.returncode != 0:
            raise AssertionError("cannot install chromium:\n" + r.stdout[-3000:])
    if not shutil.which("node") or not shutil.which("npm"):
        raise AssertionError("node and npm are needed for the browser test")
    if not os.path.isdir(os.path.join(NODE_DIR, "node_modules", "playwright-core")):
        os.makedirs(NODE_DIR, exist_ok=True)
        r = sh(["npm", "install", "--prefix", NODE_DIR, "--no-audit", "--no-fund",
                "--loglevel=error", PLAYWRIGHT])
        if r.returncode != 0:
            raise AssertionError("cannot install playwright-core from the npm registry:\n" + r.stdout)


def key(text):
    if text in ("", "none"):
        return (2, 0.0)
    if text == "inf":
        return (0, math.inf)
    try:
        return (0, float(text))
    except ValueError:
        return (1, text.lower())


class Browser(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        ensure_browser()
        os.makedirs(ARTEFACTS, exist_ok=True)
        cls.tmp = tempfile.mkdtemp(prefix="ebcs-browser-test-")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def check(self, report, table, column, shot):
        env = dict(os.environ, NODE_PATH=os.path.join(NODE_DIR, "node_modules"))
        r = sh(["node", os.path.join(HERE, "browser_check.js"), report, shot, table, str(column)],
               env=env, timeout=180)
        self.assertEqual(r.returncode, 0, r.stdout)
        out = json.loads(r.stdout.strip().splitlines()[-1])
        self.assertEqual(out["consoleErrors"], [])
        self.assertEqual(out["pageErrors"], [])
        self.assertEqual(out["requests"], [], "the report asked the network for something")
        self.assertGreater(len(out["before"]), 1, "too few rows to see a sort")
        self.assertEqual(out["ascending"], sorted(out["before"], key=key))
        keys = [key(v) for v in out["before"]]
        self.assertEqual([key(v) for v in out["descending"]],
                         sorted((k for k in keys if k[0] != 2), reverse=True) +
                         [k for k in keys if k[0] == 2])  # empty cells stay last
        self.assertGreater(out["svgs"], 0)
        self.assertTrue(os.path.getsize(shot) > 1000, "no screenshot")
        return out

    def test_run_report(self):
        run = os.path.join(self.tmp, "run")
        synthesize(run, "--mode", "push", "--directions", "3", "--angle-limit", "30")
        r = render(run)
        self.assertEqual(r.returncode, 0, r.stdout)
        # The ranked directions by angle (column 1): ranked by energy, so the order changes.
        self.check(os.path.join(run, "report.html"), "directions", 1,
                   os.path.join(ARTEFACTS, "run-report.png"))

    def test_sweep_report(self):
        out = os.path.join(self.tmp, "sweep")
        cfg = write_config(self.tmp, small_config())
        r = run_sweep(cfg, out, "--jobs", "2")
        self.assertEqual(r.returncode, 0, r.stdout[-3000:])
        # Cells by best escape energy (column 7), empty cells (no cage) last.
        self.check(os.path.join(out, "report.html"), "cells", 7,
                   os.path.join(ARTEFACTS, "sweep-report.png"))


if __name__ == "__main__":
    unittest.main(verbosity=2)
