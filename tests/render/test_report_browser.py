"""The reports in a real browser: Debian's Chromium, headless, driven by playwright-core from
the npm registry (installed into the build folder on first use). For the report of a run and
of a small sweep: no console or page errors, no network request at all, a click on a column
header sorts the table (then a second click reverses it), and a screenshot is kept as a test
artefact in <build>/test-artefacts/, with one of each matplotlib figure as the page shows it
(the persistence diagram; Fig. 7 and the summary charts of synthetic sweeps). For a
synthetic sweep of 300 cells: the cell table pages, filters and sorts over every row, not
only the page shown."""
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
import test_sweep_report as synthetic  # noqa: E402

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

    def check(self, report, table, column, shot, figures=None):
        """figures: {selector: png name}: screenshots of those elements into ARTEFACTS."""
        env = dict(os.environ, NODE_PATH=os.path.join(NODE_DIR, "node_modules"))
        shots = {sel: os.path.join(ARTEFACTS, name) for sel, name in (figures or {}).items()}
        for png in shots.values():
            if os.path.exists(png):
                os.remove(png)
        r = sh(["node", os.path.join(HERE, "browser_check.js"), report, shot, table, str(column),
                json.dumps(shots)], env=env, timeout=180)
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
        for sel, png in shots.items():
            box = out["elements"][sel]
            self.assertIsNotNone(box, f"{sel}: not on the page")
            self.assertGreater(min(box["width"], box["height"]), 100, (sel, box))
            self.assertTrue(os.path.getsize(png) > 1000, f"{sel}: no screenshot")
        return out

    def test_run_report(self):
        run = os.path.join(self.tmp, "run")
        synthesize(run, "--mode", "push", "--directions", "3", "--angle-limit", "30")
        r = render(run)
        self.assertEqual(r.returncode, 0, r.stdout)
        # The ranked directions by angle (column 1): ranked by energy, so the order changes.
        self.check(os.path.join(run, "report.html"), "directions", 1,
                   os.path.join(ARTEFACTS, "run-report.png"),
                   {'.pic[data-kind="diagram"]': "run-diagram.png"})

    def test_sweep_report(self):
        out = os.path.join(self.tmp, "sweep")
        cfg = write_config(self.tmp, small_config())
        r = run_sweep(cfg, out, "--jobs", "2")
        self.assertEqual(r.returncode, 0, r.stdout[-3000:])
        # Cells by best escape energy (column 7), empty cells (no cage) last.
        self.check(os.path.join(out, "report.html"), "cells", 7,
                   os.path.join(ARTEFACTS, "sweep-report.png"))

    def test_sweep_figures(self):
        """A synthetic scaling sweep (2 parts, 2 generated jaws of different openings, a gravity
        and a push set, 3 sample counts, 2 seeds, 1 and 2 threads: 96 cells, one page of the
        cell table to sort): Fig. 7 and the summary charts as the page shows them."""
        out = os.path.join(self.tmp, "figures")
        cells, timings = synthetic.scaling_rows(
            parts=2, grippers=(synthetic.jaw(12), synthetic.jaw(14)),
            sets=(("down", "gravity"), ("push3", "push")), samples=(2000, 4000, 8000), seeds=2)
        self.assertLessEqual(len(cells), synthetic.sweep_report.PAGE_ROWS)
        synthetic.write_sweep(out, cells)
        synthetic.write_timings(out, timings)
        synthetic.render_sweep(out)
        self.check(os.path.join(out, "report.html"), "cells", 7,
                   os.path.join(ARTEFACTS, "sweep-figures.png"),
                   {'.pic[data-kind="fig7"]': "sweep-fig7.png",
                    '.pic[data-kind="summary-chart"]': "sweep-energy-chart.png"})

    def test_sweep_report_paging(self):
        """300 cells (a few failed, pictures for cells 0, 1 and 120): pages of 100 rows, the
        filter and the sort apply to all rows, the inlined pictures follow their rows."""
        out = os.path.join(self.tmp, "paging")
        failed = {7, 150, 299}
        rows = synthetic.synthetic_rows(parts=3, grippers=5, seeds=4, failed=failed)
        synthetic.write_sweep(out, rows, pictures=(0, 1, 120))
        report = os.path.join(out, "report.html")
        synthetic.render_sweep(out)
        with open(report) as f:
            data = synthetic.embedded_data(f.read())
        env = dict(os.environ, NODE_PATH=os.path.join(NODE_DIR, "node_modules"))
        r = sh(["node", os.path.join(HERE, "browser_paging.js"), report,
                os.path.join(ARTEFACTS, "sweep-report-paging.png"), "failed"],
               env=env, timeout=180)
        self.assertEqual(r.returncode, 0, r.stdout)
        res = json.loads(r.stdout.strip().splitlines()[-1])
        self.assertEqual(res["consoleErrors"], [])
        self.assertEqual(res["pageErrors"], [])
        self.assertEqual(res["requests"], [], "the report asked the network for something")
        st = res["steps"]
        n, page = len(rows), synthetic.sweep_report.PAGE_ROWS
        self.assertEqual(st["first"]["rows"], list(range(page)))
        self.assertEqual(st["first"]["svgs"], 2)
        self.assertIn(f"of {n} cells", st["first"]["info"])
        self.assertEqual(st["next"]["rows"], list(range(page, 2 * page)))
        self.assertEqual(st["next"]["svgs"], 0)  # cell 120's picture is linked, not inlined
        self.assertEqual(st["next"]["links"], [
            f"{synthetic.cell_dir(rows[page])}/best.svg", f"{synthetic.cell_dir(rows[page])}/report.html"])
        self.assertEqual(st["last"]["rows"], list(range((n - 1) // page * page, n)))
        self.assertEqual(st["back"]["rows"], list(range(page)))
        self.assertEqual(st["back"]["svgs"], 2)
        # The filter finds the failed cells on every page.
        self.assertEqual(st["filtered"]["rows"], sorted(failed))
        self.assertIn(f"{len(failed)} matching (of {n} cells)", st["filtered"]["info"])
        self.assertEqual(st["filtered"]["links"], [rows[7]["status"].split("log: ")[1].rstrip(")")])
        # The sort orders all rows, empty cells last either way; ties keep config order.
        e = data["columns"].index("best_escape_energy")
        keys = [key(r[e]) for r in data["rows"]]
        asc = sorted(range(n), key=lambda i: (keys[i][0] == 2, keys[i], i))
        desc = sorted((i for i in range(n) if keys[i][0] != 2),
                      key=lambda i: (tuple(-v if isinstance(v, (int, float)) else v
                                           for v in keys[i]), i)) + \
            [i for i in range(n) if keys[i][0] == 2]
        self.assertEqual(st["ascending"]["rows"], asc[:page])
        self.assertEqual(st["descending"]["rows"], desc[:page])
        self.assertEqual(st["descendingNext"]["rows"], desc[page:2 * page])


if __name__ == "__main__":
    unittest.main(verbosity=2)
