"""ebcs-render: every SVG is well-formed XML and draws a known configuration where it must
be (the part at a cage pose covers the points it must cover, the arrow points along the push
direction), one picture per kept cage, and the report is self-contained.

Run by CTest (tests/render/CMakeLists.txt) with Debian's python3; EBCS_BIN_DIR and
EBCS_SOURCE_DIR come from CTest."""
import glob
import json
import math
import os
import re
import subprocess
import sys
import tempfile
import shutil
import unittest
import xml.etree.ElementTree as ET

BIN = os.environ.get("EBCS_BIN_DIR", "")
SRC = os.environ.get("EBCS_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
DATA = os.path.join(SRC, "data")
sys.path.insert(0, os.path.join(SRC, "pipelines", "render"))
from ebcs_render.geometry import parse_wkt, point_in_polygons  # noqa: E402

NS = {"s": "http://www.w3.org/2000/svg"}


def synthesize(out, *flags, part="obj3", samples=6000):
    cmd = [os.path.join(BIN, "ebcs-synthesize"), "--part", os.path.join(DATA, "parts", f"{part}.wkt"),
           "--gripper", os.path.join(DATA, "grippers", "parallel_jaw_fig5.wkt"),
           "--samples", str(samples), "--out", out, "--quiet", *flags]
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if r.returncode != 0:
        raise AssertionError(r.stdout)


def load_json(path):
    with open(path) as f:
        return json.load(f)


def render(folder, *flags):
    return subprocess.run([os.path.join(BIN, "ebcs-render"), folder, *flags],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


def path_polygons(d):
    """The rings of an SVG path made of M ... L ... Z runs (as ebcs-render writes them)."""
    rings = []
    for run in re.findall(r"M([^MZ]*)Z", d):
        nums = [float(v) for v in re.findall(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?", run)]
        rings.append(list(zip(nums[0::2], nums[1::2])))
    return [[r] for r in rings]  # each ring on its own: even-odd over all rings


def interior_points(polygons, n=25):
    """Points strictly inside the part (in its own frame), found on a grid."""
    xs = [p[0] for poly in polygons for ring in poly for p in ring]
    ys = [p[1] for poly in polygons for ring in poly for p in ring]
    pts = []
    for i in range(1, n):
        for j in range(1, n):
            q = (min(xs) + (max(xs) - min(xs)) * i / n, min(ys) + (max(ys) - min(ys)) * j / n)
            if point_in_polygons(q, polygons):
                pts.append(q)
    return pts


class Render(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="ebcs-render-test-")
        cls.gravity = os.path.join(cls.tmp, "gravity")
        synthesize(cls.gravity)
        cls.push = os.path.join(cls.tmp, "push")
        synthesize(cls.push, "--mode", "push", "--directions", "3", "--angle-limit", "30")
        for f in (cls.gravity, cls.push):
            r = render(f, "--top", "-1")
            if r.returncode != 0:
                raise AssertionError(r.stdout)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def svgs(self, folder):
        return sorted(glob.glob(os.path.join(folder, "render", "*.svg")))

    def test_every_svg_is_well_formed(self):
        files = self.svgs(self.gravity) + self.svgs(self.push)
        self.assertGreater(len(files), 3)
        for f in files:
            root = ET.parse(f).getroot()  # raises on malformed XML
            self.assertEqual(root.tag, "{http://www.w3.org/2000/svg}svg", f)

    def test_one_cage_picture_per_kept_cage(self):
        for folder in (self.gravity, self.push):
            s = load_json((os.path.join(folder, "summary.json")))
            kept = sum(len(d["cages"]) for d in s["directions"])
            self.assertGreater(kept, 0, folder)
            cages = glob.glob(os.path.join(folder, "render", "cage-*.svg"))
            self.assertEqual(len(cages), kept, folder)
            slices = glob.glob(os.path.join(folder, "render", "slice-*.svg"))
            self.assertEqual(len(slices), kept, folder)
            self.assertEqual(len(glob.glob(os.path.join(folder, "render", "diagram-*.svg"))),
                             len(s["directions"]))

    def test_part_drawn_at_the_cage_pose(self):
        import h5py
        with h5py.File(os.path.join(self.gravity, "complex.h5"), "r") as h:
            wkt = h["geometry/part_wkt"][()]
        part = parse_wkt(wkt.decode() if isinstance(wkt, bytes) else wkt)
        inside = interior_points(part)
        self.assertGreater(len(inside), 10)
        s = load_json((os.path.join(self.gravity, "summary.json")))
        d = next(d for d in s["directions"] if d["rank"] == 1)
        for i, cage in enumerate(d["cages"][:3], start=1):
            root = ET.parse(os.path.join(self.gravity, "render", f"cage-r1-{i}.svg")).getroot()
            drawn = path_polygons(root.find(".//s:path[@id='part']", NS).get("d"))
            th = math.radians(cage["theta_deg"])
            c, sn = math.cos(th), math.sin(th)
            for (px, py) in inside:  # R(theta) p + (x, y), computed here independently
                w = (c * px - sn * py + cage["x"], sn * px + c * py + cage["y"])
                self.assertTrue(point_in_polygons(w, drawn), (i, w))
            # A point of the part's frame far outside it is not covered.
            far = (cage["x"] + 1e3, cage["y"])
            self.assertFalse(point_in_polygons(far, drawn))
            pose = root.find(".//s:circle[@id='pose']", NS)
            self.assertAlmostEqual(float(pose.get("cx")), cage["x"], delta=1e-3 * abs(cage["x"]) + 1e-3)
            self.assertAlmostEqual(float(pose.get("cy")), cage["y"], delta=1e-3 * abs(cage["y"]) + 1e-3)

    def test_arrow_points_along_the_push_direction(self):
        s = load_json((os.path.join(self.push, "summary.json")))
        seen = 0
        for d in s["directions"]:
            for i in range(1, len(d["cages"]) + 1):
                root = ET.parse(os.path.join(self.push, "render", f"cage-r{d['rank']}-{i}.svg")).getroot()
                a = root.find(".//s:line[@id='force-arrow']", NS)
                self.assertEqual(a.get("data-kind"), "push")
                dx = float(a.get("x2")) - float(a.get("x1"))
                dy = float(a.get("y2")) - float(a.get("y1"))
                angle = math.degrees(math.atan2(dy, dx)) % 360
                self.assertAlmostEqual(angle, d["angle_deg"] % 360, delta=0.05)
                seen += 1
        self.assertGreater(seen, 0)
        # Gravity: the arrow shows the force, opposite to the uphill direction (down for 90).
        root = ET.parse(os.path.join(self.gravity, "render", "cage-r1-1.svg")).getroot()
        a = root.find(".//s:line[@id='force-arrow']", NS)
        self.assertEqual(a.get("data-kind"), "gravity")
        self.assertLess(float(a.get("y2")), float(a.get("y1")))
        self.assertAlmostEqual(float(a.get("x2")), float(a.get("x1")), delta=1e-6)

    def test_diagram_counts_every_pair(self):
        """The diagram (matplotlib SVG) has a group per pair status with pairs: its count is
        the cages file's count of that status, its dots (<use>) are the pairs drawn (all of
        them, or the most persistent max_points of a crowded class), the dots in the +inf
        band are the drawn pairs born at +inf; the axes, the u_t line and the legend are
        there."""
        import h5py
        import numpy as np
        from ebcs_render.pictures import STATUS
        code_of = {name: code for code, (name, _, _) in STATUS.items()}
        for folder in (self.gravity, self.push):
            s = load_json((os.path.join(folder, "summary.json")))
            for d in s["directions"]:
                with h5py.File(self.cages_file(folder, d["angle_deg"]), "r") as h:
                    g = h["directions/0/diagram"]
                    status, birth = g["status"][()], g["birth"][()]
                    zero = int(g.attrs["zero_persistence_pairs"])
                want = {int(c): int(n) for c, n in zip(*np.unique(status, return_counts=True))}
                svg = os.path.join(folder, "render", f"diagram-r{d['rank']}.svg")
                root = ET.parse(svg).getroot()
                groups = root.findall(".//s:g[@data-status]", NS)
                got = {code_of[g.get("data-status")]: int(g.get("data-count")) for g in groups}
                self.assertEqual(got, want, svg)
                self.assertEqual(sum(got.values()), len(status))
                self.assertEqual(got.get(0, 0), len(d["cages"]))
                band = root.find(f".//s:g[@id='diag-r{d['rank']}-inf-band']/s:path", NS)
                self.assertEqual(band is not None, bool(np.isposinf(birth).any()), svg)
                if band is not None:
                    ys = [float(v) for v in NUMBER.findall(band.get("d"))[1::2]]
                for grp in groups:
                    code = code_of[grp.get("data-status")]
                    dots = grp.findall(".//s:use", NS)
                    drawn = int(grp.get("data-drawn"))
                    self.assertEqual(len(dots), drawn, (svg, grp.get("id")))
                    self.assertEqual(drawn, want[code] if code == 0 else min(want[code], 1500))
                    self.assertEqual(grp.get("id"), f"diag-r{d['rank']}-{grp.get('data-status')}")
                    in_band = 0 if band is None else sum(
                        1 for u in dots if min(ys) <= float(u.get("y")) <= max(ys))
                    self.assertEqual(in_band, int(grp.get("data-infinite")), (svg, grp.get("id")))
                    if drawn == want[code]:  # every pair drawn: the band has every +inf birth
                        self.assertEqual(in_band, int(np.isposinf(birth[status == code]).sum()))
                text = "".join(root.itertext())
                self.assertIn(f"zero-persistence pairs (not drawn): {zero}", text)
                self.assertIn("death level (potential energy)", text)
                self.assertIn("birth level (potential energy)", text)
                for code, (name, _, label) in STATUS.items():
                    if want.get(code):
                        self.assertIn(f"{label}: {want[code]}", text)
                u_t = root.find(f".//s:g[@id='diag-r{d['rank']}-u_t']", NS)
                self.assertIsNotNone(u_t, svg)
                self.assertIn(f"u_t = {float(s['parameters']['u_t']):g}", text)
                # Round ticks, not the data's extremes: every tick label is a short number.
                ticks = [t.text for t in root.iter("{http://www.w3.org/2000/svg}text")
                         if t.text and re.fullmatch(r"[-\u2212]?[\d.]+", t.text)]
                self.assertGreater(len(ticks), 4)
                for t in ticks:
                    self.assertLessEqual(len(t.lstrip("-\u2212").replace(".", "")), 3, t)

    def cages_file(self, folder, angle):
        import h5py
        for f in glob.glob(os.path.join(folder, "cages-*.h5")):
            with h5py.File(f, "r") as h:
                if float(h["directions/0"].attrs["angle_deg"]) == float(angle):
                    return f
        raise AssertionError(f"{folder}: no cages file for {angle}")

    def test_diagram_is_deterministic(self):
        """Drawing a diagram twice gives the same bytes (a sweep's cells compare byte for byte)."""
        from ebcs_render.pictures import diagram_svg
        from ebcs_render.run import Run
        run = Run(self.push)
        d = run.directions[0]
        a = diagram_svg(d, run.params["u_t"])[0]
        with open(os.path.join(self.push, "render", f"diagram-r{d.rank}.svg")) as f:
            self.assertEqual(a, f.read())
        self.assertNotIn("xlink", a)
        self.assertNotIn("<style", a)

    def test_slice_shows_the_void_and_the_passage(self):
        root = ET.parse(os.path.join(self.gravity, "render", "slice-r1-1.svg")).getroot()
        void = root.find(".//s:path[@id='void']", NS)
        self.assertIsNotNone(void)
        self.assertGreater(int(void.get("data-tetrahedra")), 0)
        self.assertIsNotNone(root.find(".//s:path[@id='passage']", NS))
        # The pose is inside a cut of the void (it is a centroid of a void tetrahedron).
        pose = root.find(".//s:circle[@id='pose']", NS)
        self.assertTrue(point_in_polygons((float(pose.get("cx")), float(pose.get("cy"))),
                                          path_polygons(void.get("d"))))

    def test_report_is_self_contained(self):
        with open(os.path.join(self.push, "report.html")) as f:
            html = f.read()
        self.assertGreaterEqual(html.count("<svg"), len(self.svgs(self.push)))
        urls = re.findall(r"""(?:src|href)\s*=\s*["']([^"'#][^"']*)""", html)
        self.assertEqual(urls, [], urls)
        self.assertNotRegex(html.replace('xmlns="http://www.w3.org/2000/svg"', ""), r"https?://")

    def test_synthesize_render_flag(self):
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "run")
            synthesize(out, "--render", "--render-top", "1")
            self.assertTrue(os.path.exists(os.path.join(out, "report.html")))
            s = load_json(os.path.join(out, "summary.json"))
            want = sum(min(1, len(x["cages"])) for x in s["directions"])
            self.assertEqual(len(glob.glob(os.path.join(out, "render", "cage-*.svg"))), want)
            # --render-top alone is refused, and nothing is written.
            r = subprocess.run([os.path.join(BIN, "ebcs-synthesize"), "--part",
                                os.path.join(DATA, "parts", "obj3.wkt"), "--gripper",
                                os.path.join(DATA, "grippers", "parallel_jaw_fig5.wkt"),
                                "--render-top", "2", "--out", os.path.join(d, "x")],
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            self.assertEqual(r.returncode, 2, r.stdout)
            self.assertIn("--render-top needs --render", r.stdout)
            self.assertFalse(os.path.exists(os.path.join(d, "x")))

    def test_not_a_run_folder(self):
        with tempfile.TemporaryDirectory() as d:
            r = render(d)
            self.assertEqual(r.returncode, 3)
            self.assertIn("no summary.json", r.stdout)


NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


def scaled_wkt(src, dst, k):
    with open(src) as f:
        text = f.read()
    with open(dst, "w") as f:
        f.write(NUMBER.sub(lambda m: repr(float(m.group(0)) * k), text))


class PicturesUpToScale(unittest.TestCase):
    """Issue 31: the cup scene in its own units and x 1e-3 (a part in metres), with the
    defaults only, draws the same pictures up to scale: the SVGs have the same text between
    their numbers, and each number is either the same (pixels, counts, angles), k times the
    unit scene's (world lengths and energies) or 1/k times (pixels per world unit, the
    transform that draws both the same size), to the printed precision. The persistence
    diagrams are left out: a few pairs whose birth and death are equal up to rounding (of
    about 28,000, 17 in this scene) are zero-persistence at one scale and not at the other,
    as the last bit of their values falls; none of them is a cage."""

    def test_cup_in_metres_draws_the_same_pictures(self):
        k = 1e-3
        tmp = tempfile.mkdtemp()
        self.addCleanup(shutil.rmtree, tmp)
        runs = {}
        for tag, scale in (("unit", 1.0), ("metres", k)):
            part, gripper = os.path.join(tmp, f"{tag}-part.wkt"), os.path.join(tmp, f"{tag}-gripper.wkt")
            scaled_wkt(os.path.join(DATA, "scenes", "cup", "part.wkt"), part, scale)
            scaled_wkt(os.path.join(DATA, "scenes", "cup", "gripper.wkt"), gripper, scale)
            out = os.path.join(tmp, tag)
            r = subprocess.run([os.path.join(BIN, "ebcs-synthesize"), "--part", part, "--gripper", gripper,
                                "--samples", "3000", "--out", out, "--quiet"],
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            self.assertEqual(r.returncode, 0, r.stdout)
            r = render(out)
            self.assertEqual(r.returncode, 0, r.stdout)
            runs[tag] = out
        def pictures(folder):
            return sorted(os.path.relpath(p, folder) for p in glob.glob(os.path.join(folder, "render", "*.svg"))
                          if not os.path.basename(p).startswith("diagram"))
        unit, metres = pictures(runs["unit"]), pictures(runs["metres"])
        self.assertTrue(unit, "no picture drawn")
        self.assertEqual(unit, metres)
        scaled = 0
        for name in unit:
            with open(os.path.join(runs["unit"], name)) as f:
                a = f.read()
            with open(os.path.join(runs["metres"], name)) as f:
                b = f.read()
            self.assertEqual(NUMBER.split(a), NUMBER.split(b), f"{name}: the text between numbers differs")
            for x, y in zip(NUMBER.findall(a), NUMBER.findall(b)):
                x, y = float(x), float(y)
                same = math.isclose(x, y, rel_tol=2e-4, abs_tol=1e-12)
                times_k = math.isclose(y, k * x, rel_tol=2e-4, abs_tol=1e-12 * k)
                per_k = math.isclose(y, x / k, rel_tol=2e-4, abs_tol=1e-12 / k)
                self.assertTrue(same or times_k or per_k, f"{name}: {x} in its own units, {y} in metres")
                scaled += times_k and not same
        self.assertGreater(scaled, 0, "no world length in the pictures: the check proves nothing")


if __name__ == "__main__":
    unittest.main(verbosity=2)
