"""The sweep's report.html at 10,000 cells, on a synthetic sweep folder (aggregate.csv and a
few best.svg; no executable runs): it is written, its size stays bounded, only the first
cells' pictures are inlined, every cell is in the embedded table data, the failed cells are
listed, and the summaries (counts, the parts x grippers heat map, the per-set table) are
static HTML. Also an older sweep without a status column (all ok), a small sweep with more
failures than are listed, the charts (matplotlib SVG) of a synthetic scaling sweep (Fig. 7)
and of a sweep with gripper parameters and push directions.

Run by CTest (tests/render/CMakeLists.txt) with Debian's python3; EBCS_SOURCE_DIR from CTest."""
import csv
import html
import json
import os
import re
import shutil
import sys
import tempfile
import unittest

SRC = os.environ.get("EBCS_SOURCE_DIR", os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                     "..", ".."))
sys.path.insert(0, os.path.join(SRC, "pipelines", "render"))
from ebcs_render import sweep_report  # noqa: E402
from ebcs_render.report import render_sweep  # noqa: E402

COLUMNS = ["part", "gripper", "direction_set", "mode", "samples", "seed", "threads",
           "best_escape_energy", "best_angle_deg", "best_x", "best_y", "best_theta_deg",
           "best_reachable", "cages", "reachable_cages", "directions", "hidden_fraction",
           "complex_vertices", "bytes_kept", "best_escape_energy_upper", "status"]
RESULTS = COLUMNS[7:-1]
SETS = [("down", "gravity"), ("left", "gravity"), ("push3", "push"), ("push5", "push"),
        ("up", "gravity")]


def cell_dir(r):
    return (f"cells/{r['part']}/{r['gripper']}/{r['direction_set']}/"
            f"s{r['samples']}-seed{r['seed']}-t{r['threads']}")


def synthetic_rows(parts=20, grippers=10, seeds=10, failed=(), status=True):
    """parts x grippers x 5 direction sets x 1 sample count x seeds cells, in config order;
    the rows at the indices in failed have a failed status and empty results."""
    rows = []
    for p in range(parts):
        for g in range(grippers):
            for s, mode in SETS:
                for seed in range(1, seeds + 1):
                    i = len(rows)
                    e = "" if i % 7 == 3 else ("inf" if i % 11 == 5 else "%.10g" % (0.5 + (i % 97) / 13))
                    r = {"part": f"obj{p}", "gripper": f"grip{g}", "direction_set": s,
                         "mode": mode, "samples": "2000", "seed": str(seed), "threads": "1",
                         "best_escape_energy": e, "best_angle_deg": "90" if e else "",
                         "best_x": "0.1" if e else "", "best_y": "0.2" if e else "",
                         "best_theta_deg": "12" if e else "", "best_reachable": "1" if e else "",
                         "cages": "3" if e else "0", "reachable_cages": "2" if e else "0",
                         "directions": "1", "hidden_fraction": "0.01",
                         "complex_vertices": "12000", "bytes_kept": "4000",
                         "best_escape_energy_upper": "", "status": "ok"}
                    if i in failed:
                        run = f"work/obj{p}/grip{g}/s2000-seed{seed}-t1"
                        r.update({c: "" for c in RESULTS})
                        r["status"] = f"failed: exit 3 (log: logs/{run}/run.log)"
                    if not status:
                        del r["status"]
                    rows.append(r)
    return rows


def write_sweep(out, rows, pictures=(), reports=True):
    os.makedirs(out, exist_ok=True)
    cols = [c for c in COLUMNS if c in rows[0]]
    with open(os.path.join(out, "aggregate.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, cols, lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
    for i in pictures:
        d = os.path.join(out, cell_dir(rows[i]))
        os.makedirs(d, exist_ok=True)
        with open(os.path.join(d, "best.svg"), "w") as f:
            f.write(f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 10 10" '
                    f'data-test-thumb="{i}"><rect width="10" height="10"/></svg>')
        if reports:
            with open(os.path.join(d, "report.html"), "w") as f:
                f.write("<!DOCTYPE html><html><body>cell</body></html>\n")


TIMING_COLUMNS = ["stage", "part", "gripper", "samples", "seed", "threads", "direction",
                  "mode", "direction_set", "seconds", "cpu_s", "max_rss_mb"]


def jaw(opening):
    """A generated gripper's name as ebcs_sweep.plan writes it (its parameters in the name)."""
    return f"parallel-jaw-jaw_width3.8-jaw_height6.1-opening{opening:g}"


def scaling_rows(parts=3, grippers=("jaw",), sets=(("down", "gravity"),),
                 samples=(2000, 4000, 8000, 16000), seeds=3, threads=(1, 2)):
    """A scaling study's cells and their stage timings: energies that grow with the sample
    count toward each part's own level; obj1 with complete cages for every seed at the largest
    count, obj2 without a cage at the smallest; push cells whose best cage is in one of three
    directions; times and memory that grow with s."""
    cells, timings = [], []
    for p in range(parts):
        for gi, g in enumerate(grippers):
            for si, (dset, mode) in enumerate(sets):
                for k, s in enumerate(samples):
                    for seed in range(1, seeds + 1):
                        for t in threads:
                            e = (1.0 + p + 0.3 * gi + 0.2 * si) * (1 - 0.5 * samples[0] / s) \
                                + 0.01 * seed
                            text = "%.10g" % e
                            if p == 1 and s == samples[-1]:
                                text = "inf"
                            if p == 2 and s == samples[0]:
                                text = ""
                            angle = "90" if mode == "gravity" else str(60 + 30 * ((seed + k) % 3))
                            r = {c: "" for c in COLUMNS}
                            r.update({"part": f"obj{p}", "gripper": g, "direction_set": dset,
                                      "mode": mode, "samples": str(s), "seed": str(seed),
                                      "threads": str(t), "best_escape_energy": text,
                                      "best_angle_deg": angle if text else "",
                                      "cages": "1" if text else "0",
                                      "reachable_cages": "1" if text else "0", "directions": "1",
                                      "status": "ok"})
                            cells.append(r)
        for g in grippers:
            for s in samples:
                for seed in range(1, seeds + 1):
                    for t in threads:
                        for k, st in enumerate(("sample", "triangulate", "direction", "summary")):
                            sec = (k + 1) * 1e-4 * s * (1.0 + 0.1 * seed + 0.05 * p) / t
                            timings.append({
                                "stage": st, "part": f"obj{p}", "gripper": g, "samples": str(s),
                                "seed": str(seed), "threads": str(t),
                                "direction": "90" if st == "direction" else "", "mode": "gravity",
                                "direction_set": sets[0][0], "seconds": "%.6g" % sec,
                                "cpu_s": "%.6g" % (sec * t),
                                "max_rss_mb": "%.6g" % (50 + 0.002 * s * (k + 1))})
    return cells, timings


def write_timings(out, timings):
    with open(os.path.join(out, "timings.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, TIMING_COLUMNS, lineterminator="\n")
        w.writeheader()
        w.writerows(timings)


def report_of(out):
    render_sweep(out)
    with open(os.path.join(out, "report.html")) as f:
        return f.read()


def element(page, tag, ident):
    """The text of the first <tag id="ident"> ... </tag> (tables do not nest here)."""
    m = re.search(rf'<{tag}\b[^>]*\bid="{ident}"[^>]*>(.*?)</{tag}>', page, re.S)
    return m.group(1) if m else None


def embedded_data(page):
    m = re.search(r'<script type="application/json" id="cells-data">(.*?)</script>', page, re.S)
    return json.loads(m.group(1)) if m else None


def body_rows(table):
    tbody = re.search(r"<tbody>(.*?)</tbody>", table, re.S).group(1)
    return re.findall(r"<tr\b.*?</tr>", tbody, re.S)


class BigSweep(unittest.TestCase):
    """10,000 cells, 7 failed, pictures for a handful of cells (some past the first rows)."""

    FAILED = (2, 60, 1234, 5000, 7777, 9998, 9999)
    PICTURES = (0, 1, 4, 49, 50, 120, 5001)

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="ebcs-sweep-report-test-")
        cls.out = os.path.join(cls.tmp, "big")
        cls.rows = synthetic_rows(failed=set(cls.FAILED))
        write_sweep(cls.out, cls.rows, cls.PICTURES)
        cls.page = report_of(cls.out)
        cls.data = embedded_data(cls.page)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_written_and_bounded(self):
        self.assertEqual(len(self.rows), 10000)
        size = os.path.getsize(os.path.join(self.out, "report.html"))
        self.assertLess(size, 5 * 1024 * 1024, size)
        self.assertTrue(self.page.startswith("<!DOCTYPE html>"))
        self.assertTrue(self.page.rstrip().endswith("</html>"))

    def test_self_contained(self):
        self.assertNotRegex(self.page, r"""\bsrc\s*=""")
        self.assertNotRegex(self.page.replace('xmlns="http://www.w3.org/2000/svg"', ""),
                            r"https?://")
        # The links are relative paths into the sweep folder.
        for url in re.findall(r'href="([^"#][^"]*)"', self.page):
            self.assertFalse(os.path.isabs(url), url)
            self.assertTrue(url.startswith(("cells/", "logs/")), url)

    def test_thumbnails_only_for_first_rows(self):
        inlined = sorted(int(v) for v in re.findall(r'data-test-thumb="(\d+)"', self.page))
        limit = sweep_report.THUMBNAILS
        self.assertLessEqual(len(inlined), limit)
        self.assertEqual(inlined, [i for i in self.PICTURES if i < limit])
        # Each inlined once, in its own row of the first page.
        for i in inlined:
            self.assertRegex(self.page, rf'<tr data-i="{i}">(?:(?!</tr>).)*data-test-thumb="{i}"')
        # Later rows link to their cell's picture and report.
        d = cell_dir(self.rows[120])
        self.assertNotIn(f'{d}/best.svg"', self.page)  # row 120 is not on the first page
        self.assertTrue(self.data["links"])

    def test_every_cell_in_the_data(self):
        data = self.data
        self.assertIsNotNone(data)
        self.assertEqual(len(data["rows"]), len(self.rows))
        cols = data["columns"]
        k = [cols.index(c) for c in ("part", "gripper", "direction_set", "samples", "seed",
                                     "threads")]
        got = [tuple(r[i] for i in k) for r in data["rows"]]
        want = [(r["part"], r["gripper"], r["direction_set"], r["samples"], r["seed"],
                 r["threads"]) for r in self.rows]
        self.assertEqual(got, want)  # every cell, in config order
        e, s = cols.index("best_escape_energy"), cols.index("status")
        self.assertEqual([r[e] for r in data["rows"]], [r["best_escape_energy"] for r in self.rows])
        self.assertEqual([i for i, r in enumerate(data["rows"]) if r[s] != "ok"], list(self.FAILED))
        self.assertEqual(data["page"], sweep_report.PAGE_ROWS)
        # The keys the script builds a cell's folder from.
        self.assertEqual(data["keys"], k)
        self.assertEqual(data["energy"], e)
        self.assertEqual(data["status"], s)
        # A failed row carries its log path after the columns.
        self.assertEqual(data["rows"][5000][len(cols)],
                         self.rows[5000]["status"].split("log: ")[1].rstrip(")"))

    def test_first_page_static(self):
        rows = body_rows(element(self.page, "table", "cells"))
        self.assertEqual(len(rows), sweep_report.PAGE_ROWS)
        self.assertEqual([int(re.search(r'data-i="(\d+)"', r).group(1)) for r in rows],
                         list(range(sweep_report.PAGE_ROWS)))
        # The failed cell 60 shows its status in the main table too.
        self.assertIn(html.escape(self.rows[60]["status"]), rows[60])

    def test_counts(self):
        counts = dict(re.findall(r'data-count="([\w-]+)">(?:<a [^>]*>)?<b>(\d+)</b>', self.page))
        n = len(self.rows)
        ok = [r for r in self.rows if r["status"] == "ok"]
        self.assertEqual(counts["cells"], str(n))
        self.assertEqual(counts["failed"], str(len(self.FAILED)))
        self.assertEqual(counts["ok"], str(n - len(self.FAILED)))
        self.assertEqual(counts["with-cage"], str(sum(1 for r in ok if r["best_escape_energy"])))
        self.assertEqual(counts["complete"], str(sum(1 for r in ok if r["best_escape_energy"] == "inf")))

    def test_failed_cells_listed(self):
        table = element(self.page, "table", "failures")
        self.assertIsNotNone(table)
        rows = body_rows(table)
        self.assertEqual(len(rows), len(self.FAILED))
        for i, tr in zip(self.FAILED, rows):
            r = self.rows[i]
            self.assertIn(html.escape(r["status"]), tr)
            self.assertIn(f'href="{r["status"].split("log: ")[1].rstrip(")")}"', tr)
            self.assertIn(f">{r['part']}<", tr)
            self.assertIn(f">{r['seed']}<", tr)
        self.assertIn(f"Failed cells ({len(self.FAILED)})", self.page)

    def test_heat_map(self):
        table = element(self.page, "table", "heatmap")
        self.assertIsNotNone(table)
        rows = body_rows(table)
        parts = list(dict.fromkeys(r["part"] for r in self.rows))
        grippers = list(dict.fromkeys(r["gripper"] for r in self.rows))
        self.assertEqual(len(rows), len(parts))
        for p, tr in zip(parts, rows):
            self.assertIn(f">{p}</th>", tr)
            self.assertEqual(len(re.findall(r"<td\b", tr)), len(grippers) + 1)  # + all
            # Every pair has a complete cage among its cells here.
            self.assertIn("complete cage", tr)
        head = re.search(r"<thead>(.*?)</thead>", table, re.S).group(1)
        for g in grippers:
            self.assertIn(f">{g}</th>", head)
        # Numbers are coloured on the scale.
        self.assertIn("background:#", table)

    def test_per_direction_set(self):
        table = element(self.page, "table", "by-set")
        self.assertIsNotNone(table)
        rows = body_rows(table)
        self.assertEqual(len(rows), len(SETS))
        for (s, mode), tr in zip(SETS, rows):
            self.assertIn(f">{s}</th>", tr)
            self.assertIn(f"<td>{mode}</td>", tr)


SVG = "{http://www.w3.org/2000/svg}"


def svg_of(page, ident):
    """The inline <svg id="ident"> of a page, parsed (xml.etree)."""
    import xml.etree.ElementTree as ET
    m = re.search(rf'<svg\b[^>]*\bid="{ident}".*?</svg>', page, re.S)
    return ET.fromstring(m.group(0)) if m else None


def series_groups(root, prefix):
    """{gid: (data-series, data-points, <use> marks in it)} of the groups whose id starts with
    prefix and that carry data-series."""
    out = {}
    for g in root.iter(f"{SVG}g"):
        if g.get("id", "").startswith(prefix) and g.get("data-series") is not None:
            out[g.get("id")] = (g.get("data-series"), int(g.get("data-points")),
                                len(list(g.iter(f"{SVG}use"))))
    return out


def tick_labels(root, axes_id):
    ax = next(g for g in root.iter(f"{SVG}g") if g.get("id") == axes_id)
    return [t.text for t in ax.iter(f"{SVG}text") if t.text]


class Fig7(unittest.TestCase):
    """The paper's Fig. 7 in a scaling sweep's report: one figure of four panels; every
    series has as many points (marks in its group) as the scaling table has rows for it:
    build_table's per (samples, threads) for time and memory, build_part_table's per part for
    the escape energy and its ratio; complete cages in the band; the log axes have round
    ticks. scripts/plot-scaling.py writes the same figure as scaling.png and scaling.svg."""

    @classmethod
    def setUpClass(cls):
        sys.path.insert(0, os.path.join(SRC, "pipelines", "sweep"))
        from ebcs_sweep import scaling
        cls.tmp = tempfile.mkdtemp(prefix="ebcs-fig7-test-")
        cls.out = os.path.join(cls.tmp, "scaling")
        cells, timings = scaling_rows()
        write_sweep(cls.out, cells)
        write_timings(cls.out, timings)
        cls.page = report_of(cls.out)
        cls.rows = scaling.build_table(cls.out)
        cls.parts = scaling.build_part_table(cls.out)
        cls.stages = scaling.stages_in(cls.rows)
        cls.root = svg_of(cls.page, "fig7")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_panels(self):
        self.assertIsNotNone(self.root)
        ids = {g.get("id") for g in self.root.iter(f"{SVG}g")}
        for panel in ("fig7-time", "fig7-memory", "fig7-energy", "fig7-ratio"):
            self.assertIn(panel, ids)
        self.assertEqual(self.page.count('<svg id="fig7"'), 1)

    def test_time_and_memory_points(self):
        time = series_groups(self.root, "fig7-time-")
        memory = series_groups(self.root, "fig7-memory-")
        threads = sorted({r["threads"] for r in self.rows})
        self.assertEqual(len(time), len(threads) * len(self.stages))
        for t in threads:
            rs = [r for r in self.rows if r["threads"] == t]
            for st in self.stages:
                label, points, marks = time[f"fig7-time-{st}-t{t}"]
                self.assertEqual(label, f"{st} ({t} thr)")
                self.assertEqual(points, sum(1 for r in rs if r[f"{st}_s"]))
                self.assertEqual(marks, points)
            label, points, marks = memory[f"fig7-memory-t{t}"]
            self.assertEqual(points, sum(1 for r in rs if r["peak_rss_mb"]))
            self.assertEqual(marks, points)
        self.assertEqual(points, 4)

    def test_energy_per_part(self):
        import math
        energy = series_groups(self.root, "fig7-energy-p")
        ratio = series_groups(self.root, "fig7-ratio-p")
        t0 = min(r["threads"] for r in self.parts)
        parts = sorted({r["part"] for r in self.parts})
        self.assertEqual(len([k for k in energy if not k.endswith("-inf")]), len(parts))
        for i, p in enumerate(parts):
            rs = [r for r in self.parts if r["part"] == p and r["threads"] == t0]
            fin = sum(1 for r in rs if r["energy_mean"] is not None and math.isfinite(r["energy_mean"]))
            label, points, marks = energy[f"fig7-energy-p{i}"]
            self.assertEqual((label, points, marks), (p, fin, fin))
            band = sum(1 for r in rs if r["energy_mean"] is None and r["complete_cages"])
            self.assertEqual(energy.get(f"fig7-energy-p{i}-inf", (p, 0, 0))[1:], (band, band))
            rat = sum(1 for r in rs if r["ratio_to_largest_mean"] is not None)
            self.assertEqual(ratio[f"fig7-ratio-p{i}"][1:], (rat, rat))
        # obj1: complete cages at the largest count (in the band, no ratio); obj2: no cage at
        # the smallest.
        self.assertEqual(energy["fig7-energy-p1-inf"][1], 1)
        self.assertEqual(energy["fig7-energy-p2"][1], 3)
        self.assertEqual(ratio["fig7-ratio-p1"][1], 0)
        band = next(g for g in self.root.iter(f"{SVG}g") if g.get("id") == "fig7-energy-inf-band")
        self.assertIsNotNone(band)

    def test_round_log_ticks(self):
        for panel in ("fig7-time", "fig7-memory", "fig7-energy", "fig7-ratio"):
            labels = tick_labels(self.root, panel)
            xs = [t for t in labels if t.endswith("k")]
            self.assertEqual(xs, ["2k", "5k", "10k"], panel)  # not the data's 16k
        secs = [float(t) for t in tick_labels(self.root, "fig7-time") if re.fullmatch(r"[\d.]+", t)]
        self.assertGreater(len(secs), 3)
        for v in secs:
            self.assertRegex(f"{v:g}", r"^(0\.0*)?[125]0*$", secs)

    def test_plot_scaling_script(self):
        import subprocess
        r = subprocess.run(["/usr/bin/python3", os.path.join(SRC, "scripts", "plot-scaling.py"),
                            self.out], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        self.assertEqual(r.returncode, 0, r.stdout)
        import xml.etree.ElementTree as ET
        self.assertGreater(os.path.getsize(os.path.join(self.out, "scaling.png")), 10000)
        root = ET.parse(os.path.join(self.out, "scaling.svg")).getroot()
        for prefix in ("fig7-time-", "fig7-memory-", "fig7-energy-p", "fig7-ratio-p"):
            self.assertEqual(series_groups(root, prefix), series_groups(self.root, prefix))


class SummaryCharts(unittest.TestCase):
    """The charts after the heat maps: the best escape energy against a swept gripper
    parameter (generated jaws of three openings, one file gripper) and against the push
    direction (the best cage's direction of each push cell; the sweep has no cages.csv):
    a series per part (per gripper for the directions: parts x grippers are more than ten
    series), a point per value with a cage, at the best energy over its cells (complete cages
    in the band). A sweep without such axes has none (BigSweep)."""

    def test_charts(self):
        import math
        rows = synthetic_rows(parts=3, grippers=4, seeds=2)
        names = [jaw(12), jaw(14), jaw(16), "barrett_fig5"]
        for i, r in enumerate(rows):
            r["gripper"] = names[int(r["gripper"][4:])]
            if r["mode"] == "push" and r["best_escape_energy"]:
                r["best_angle_deg"] = str(60 + 15 * (i % 5))
        with tempfile.TemporaryDirectory() as d:
            write_sweep(d, rows)
            page = report_of(d)
        self.assertIn('href="#charts"', page)

        def expected(key, x_of, rs):
            best = {}
            for r in rs:
                if r["best_escape_energy"] == "":
                    continue
                e = float(r["best_escape_energy"])
                k = (r[key], x_of(r))
                best[k] = max(best.get(k, e), e)
            out = {}
            for (label, _), e in best.items():
                fin, inf = out.get(label, (0, 0))
                out[label] = (fin + math.isfinite(e), inf + math.isinf(e))
            return out

        jaws = [r for r in rows if r["gripper"] != "barrett_fig5"]
        want = expected("part", lambda r: r["gripper"], jaws)
        root = svg_of(page, "energy-vs-opening")
        got = series_groups(root, "energy-vs-opening-s")
        self.assertEqual(len([k for k in got if not k.endswith("-inf")]), 3)
        for gid, (label, points, marks) in got.items():
            self.assertEqual(points, marks)
        for label, (fin, inf) in want.items():
            i = next(k for k, v in got.items() if v[0] == label and not k.endswith("-inf"))
            self.assertEqual(got[i][1], fin, label)
            self.assertEqual(got.get(f"{i}-inf", (label, 0, 0))[1], inf, label)
        self.assertEqual(sorted(t for t in tick_labels(root, "energy-vs-opening-axes")
                                if t in ("12", "14", "16")), ["12", "14", "16"])

        push = [r for r in rows if r["mode"] == "push"]
        want = expected("gripper", lambda r: r["best_angle_deg"], push)
        root = svg_of(page, "energy-vs-push-direction")
        got = series_groups(root, "energy-vs-push-direction-s")
        labels = {v[0] for v in got.values()}
        self.assertEqual(labels, set(names))
        for label, (fin, inf) in want.items():
            i = next(k for k, v in got.items() if v[0] == label and not k.endswith("-inf"))
            self.assertEqual(got[i][1:], (fin, fin), label)
            self.assertEqual(got.get(f"{i}-inf", (label, 0, 0))[1:], (inf, inf), label)
        self.assertIsNone(svg_of(page, "energy-vs-gravity-direction"))  # one gravity direction

    def test_parameter_names_follow_the_plan(self):
        sys.path.insert(0, os.path.join(SRC, "pipelines", "sweep"))
        try:
            from ebcs_sweep.plan import GENERATOR_PARAMS
        except ImportError as e:  # the plan needs what the sweep needs (its own tests run it)
            self.skipTest(f"ebcs_sweep.plan: {e}")
        want = {k for ks in GENERATOR_PARAMS.values() for k in ks} - {"centers", "centres"}
        self.assertEqual(set(sweep_report.GRIPPER_PARAMS), want)

    def test_gripper_parameters(self):
        keys = sweep_report.GRIPPER_PARAMS
        self.assertEqual(sweep_report.gripper_parameters(jaw(12.5), keys),
                         {"jaw_width": 3.8, "jaw_height": 6.1, "opening": 12.5})
        self.assertEqual(sweep_report.gripper_parameters(
            "discs-radius0.5-ring4-ring_radius2-phase-30", keys),
            {"radius": 0.5, "ring": 4.0, "ring_radius": 2.0, "phase": -30.0})
        self.assertEqual(sweep_report.gripper_parameters("parallel_jaw_fig5", keys), {})

    def test_none_without_axes(self):
        rows = synthetic_rows(parts=2, grippers=2, seeds=2)
        with tempfile.TemporaryDirectory() as d:
            write_sweep(d, rows)
            page = report_of(d)
        self.assertNotIn('id="charts"', page)
        self.assertNotIn("<svg id=", page)


class HeatValues(unittest.TestCase):
    """The heat map's value is the best (highest) energy of a pair's ok cells; a pair whose
    cells all failed says so, and one without a cage says 'no cage'."""

    def test_values(self):
        rows = synthetic_rows(parts=3, grippers=2, seeds=2)
        for r in rows:
            r["best_escape_energy"] = "1.5"
        # obj0/grip0: best 7.25; obj0/grip1: complete cage; obj1/grip0: every cell failed;
        # obj1/grip1: no cage in any cell; obj2: numbers.
        for i, r in enumerate(rows):
            pair = (r["part"], r["gripper"])
            if pair == ("obj0", "grip0") and i % 3 == 0:
                r["best_escape_energy"] = "7.25"
            elif pair == ("obj0", "grip1") and i % 4 == 1:
                r["best_escape_energy"] = "inf"
            elif pair == ("obj1", "grip0"):
                r.update({c: "" for c in RESULTS})
                r["status"] = "failed: exit 2 (log: logs/x/run.log)"
            elif pair == ("obj1", "grip1"):
                r["best_escape_energy"] = ""
        with tempfile.TemporaryDirectory() as d:
            write_sweep(d, rows)
            page = report_of(d)
        tr = body_rows(element(page, "table", "heatmap"))
        self.assertEqual(len(tr), 3)
        cells = [re.findall(r"<td\b[^>]*>(.*?)</td>", t) for t in tr]
        self.assertEqual(cells[0][0], "7.25")
        self.assertEqual(cells[0][1], "complete cage")
        self.assertEqual(cells[0][2], "complete cage")  # all grippers
        self.assertEqual(cells[1][0], "failed")
        self.assertEqual(cells[1][1], "no cage")
        self.assertEqual(cells[1][2], "no cage<small>10 failed</small>")
        self.assertEqual(cells[2][0], "1.5")


class OlderAndSmall(unittest.TestCase):
    def test_no_status_column(self):
        """An aggregate.csv from before the status column: every cell is ok."""
        rows = synthetic_rows(parts=2, grippers=2, seeds=3, status=False)
        with tempfile.TemporaryDirectory() as d:
            write_sweep(d, rows, pictures=(0, 1), reports=False)
            page = report_of(d)
        self.assertIsNone(element(page, "table", "failures"))
        self.assertIn("none failed", page)
        data = embedded_data(page)
        s = data["columns"].index("status")
        self.assertEqual({r[s] for r in data["rows"]}, {"ok"})
        self.assertEqual(len(data["rows"]), len(rows))
        # The cells were not drawn (no report.html): no links to pictures or reports.
        self.assertFalse(data["links"])
        self.assertFalse('/report.html"' in page or '/best.svg"' in page)
        # One page, every row static; the pictures there are inlined anyway.
        self.assertEqual(len(body_rows(element(page, "table", "cells"))), len(rows))
        self.assertEqual(len(re.findall(r"data-test-thumb=", page)), 2)

    def test_many_failures(self):
        """More failed cells than are listed: the first ones, and how many more."""
        rows = synthetic_rows(parts=3, grippers=5, seeds=10)  # 750 cells
        failed = set(range(0, 750, 5))  # 150
        rows = synthetic_rows(parts=3, grippers=5, seeds=10, failed=failed)
        with tempfile.TemporaryDirectory() as d:
            write_sweep(d, rows)
            page = report_of(d)
        listed = body_rows(element(page, "table", "failures"))
        self.assertEqual(len(listed), sweep_report.FAILED_LISTED)
        self.assertIn(f"The first {sweep_report.FAILED_LISTED} of 150 failed cells", page)
        self.assertIn("50 more", page)
        self.assertIn("Failed cells (150)", page)

    def test_one_direction_set(self):
        rows = [r for r in synthetic_rows(parts=2, grippers=3, seeds=2)
                if r["direction_set"] == "down"]
        with tempfile.TemporaryDirectory() as d:
            write_sweep(d, rows)
            page = report_of(d)
        self.assertIsNone(element(page, "table", "by-set"))
        self.assertEqual(len(body_rows(element(page, "table", "heatmap"))), 2)

    def test_json_cannot_close_its_script(self):
        rows = synthetic_rows(parts=1, grippers=1, seeds=2, failed={0})
        rows[0]["status"] = "failed: </script><b>x</b> & more (log: logs/a/run.log)"
        with tempfile.TemporaryDirectory() as d:
            write_sweep(d, rows)
            page = report_of(d)
        data = embedded_data(page)
        s = data["columns"].index("status")
        self.assertEqual(data["rows"][0][s], rows[0]["status"])
        self.assertNotIn("</script><b>", page)


if __name__ == "__main__":
    unittest.main(verbosity=2)
