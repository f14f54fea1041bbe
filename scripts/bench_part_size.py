#!/usr/bin/python3
"""Part size against stage time (issue 29; prints, never asserts). obj1 with each edge turned
into a shallow arc of more vertices (as a CAD export tessellates curves; the arcs bulge out by
1% of their edge's length, so the part is obj1 up to that), 100, 1,000 and 8,000 vertices by
default, in the parallel jaw, gravity and push, at one sample count: every stage's time from
summary.json, side by side, and each stage's time at the largest part over the smallest
(target: within 3x). --straight cuts the edges without bending them (collinear vertices).

Usage: scripts/bench_part_size.py [--vertices 100 1000 8000] [--samples 8000] [--threads 2]
       [--modes gravity push]
Environment: EBCS_BIN (default build/release/bin).
"""
import argparse
import json
import math
import os
import subprocess
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.environ.get("EBCS_BIN", os.path.join(ROOT, "build", "release", "bin"))
PART = os.path.join(ROOT, "data", "parts", "obj1.wkt")
GRIPPER = os.path.join(ROOT, "data", "grippers", "parallel_jaw_fig5.wkt")
STAGES = ["sampling", "triangulation", "filtration", "persistence", "total"]


def outline(path):
    text = open(path).read()
    inner = text[text.index("((") + 2:text.index("))")]
    pts = [tuple(float(v) for v in p.split()) for p in inner.split(",")]
    return pts[:-1] if pts[0] == pts[-1] else pts


def densified(pts, n, bulge=0.01):
    """The outline with n vertices: each edge cut into pieces in proportion to its length, the
    new vertices moved outward onto a parabola through the edge's ends, `bulge` of its length
    high in the middle."""
    m = len(pts)
    lengths = [math.dist(pts[i], pts[(i + 1) % m]) for i in range(m)]
    total = sum(lengths)
    extra = n - m
    cuts = [int(extra * l / total) for l in lengths]
    for i in sorted(range(m), key=lambda i: -(extra * lengths[i] / total - cuts[i])):
        if sum(cuts) >= extra:
            break
        cuts[i] += 1
    area = sum(pts[i][0] * pts[(i + 1) % m][1] - pts[(i + 1) % m][0] * pts[i][1] for i in range(m))
    side = 1.0 if area > 0 else -1.0  # counter-clockwise: the outside is on the right
    out = []
    for i in range(m):
        a, b = pts[i], pts[(i + 1) % m]
        dx, dy = b[0] - a[0], b[1] - a[1]
        nx, ny = side * dy, -side * dx  # outward normal, the edge's length long
        k = cuts[i] + 1
        for j in range(k):
            t = j / k
            h = 4 * bulge * t * (1 - t)
            out.append((a[0] + t * dx + h * nx, a[1] + t * dy + h * ny))
    return out


def wkt(pts):
    ring = pts + [pts[0]]
    return "POLYGON((" + ", ".join(f"{x:.17g} {y:.17g}" for x, y in ring) + "))\n"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--vertices", type=int, nargs="+", default=[100, 1000, 8000])
    ap.add_argument("--samples", type=int, default=8000)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--modes", nargs="+", default=["gravity", "push"])
    ap.add_argument("--straight", action="store_true", help="collinear new vertices, no arcs")
    a = ap.parse_args()
    base = outline(PART)
    print(f"obj1 with {'straight' if a.straight else 'arc'} edges of more vertices, parallel jaw, "
          f"{a.samples} samples, --threads {a.threads} (seconds from summary.json)")
    print(f"{'mode':8} {'vertices':>8} " + " ".join(f"{s:>13}" for s in STAGES) + "   best energy")
    with tempfile.TemporaryDirectory() as tmp:
        for mode in a.modes:
            rows = {}
            for n in a.vertices:
                part = os.path.join(tmp, f"part-{n}.wkt")
                with open(part, "w") as f:
                    f.write(wkt(densified(base, max(n, len(base)), 0.0 if a.straight else 0.01)))
                out = os.path.join(tmp, f"run-{mode}-{n}")
                cmd = [os.path.join(BIN, "ebcs-synthesize"), "--part", part, "--gripper", GRIPPER,
                       "--samples", str(a.samples), "--mode", mode, "--threads", str(a.threads),
                       "--seed", "1", "--out", out, "--quiet"]
                p = subprocess.run(cmd, capture_output=True, text=True)
                if p.returncode != 0:
                    print(f"{mode:8} {n:8d}  failed: {p.stderr.strip().splitlines()[:1]}")
                    continue
                s = json.load(open(os.path.join(out, "summary.json")))
                t = s["timings_s"]
                rows[n] = t
                best = s.get("best") or {}
                energy = best.get("escape_energy")
                print(f"{mode:8} {n:8d} " + " ".join(f"{t.get(k, 0):13.3f}" for k in STAGES) +
                      f"   {energy if energy is not None else 'none'}")
            lo, hi = min(rows, default=None), max(rows, default=None)
            if lo is not None and hi != lo:
                print(f"{mode:8} {f'{hi}/{lo}':>8} " + " ".join(
                    f"{rows[hi].get(k, 0) / max(rows[lo].get(k, 0), 1e-9):12.2f}x" for k in STAGES)
                      + "   (target: each within 3x)")


if __name__ == "__main__":
    main()
