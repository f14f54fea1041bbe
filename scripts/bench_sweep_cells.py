#!/usr/bin/python3
"""Sweep benchmark parts (a), (b) and (d) of scripts/bench-sweep.sh (prints, never asserts).

(a)/(b) `cells SAMPLES`: a small-cell sweep, parts x parallel-jaw openings x 10 direction sets
(7 gravity directions, push M = 3, 5, 7 over 90 +- 45), through ebcs-sweep (local, all cores,
job_size auto) against a plain loop of `ebcs-synthesize --refine 0` over the same cells (one
process per cell, each on all cores, one after the other, as a shell loop runs them), in ABBA
order; the ratio of the sums. Targets: at most 1.15x at 2,000 samples, 1.1x at 20,000.
(d) `plan CELLS`: the time and peak memory of planning a config of that many cells (the plan,
and Snakemake's dry run of the whole DAG).

Grid size: EBCS_BENCH_PARTS (default 10: obj1..obj7 and obj1..obj3 scaled by 0.9) and
EBCS_BENCH_OPENINGS (default 10: 12, 13, ..., 21).
"""
import os
import re
import resource
import subprocess
import sys
import tempfile
import time

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, "build", "release", "bin")
SETS = ([{"name": f"g{a}", "mode": "gravity", "direction": a} for a in (60, 70, 80, 90, 100, 110, 120)]
        + [{"name": f"push{m}", "mode": "push", "directions": m, "angle_limit": 45, "center": 90}
           for m in (3, 5, 7)])


def set_flags(s):
    if s["mode"] == "gravity":
        return ["--mode", "gravity", "--direction", str(s["direction"])]
    return ["--mode", "push", "--directions", str(s["directions"]), "--angle-limit",
            str(s["angle_limit"]), "--center", str(s["center"])]


def make_parts(work, n):
    parts = [os.path.join(ROOT, "data", "parts", f"obj{k}.wkt") for k in range(1, 8)]
    k = 1
    while len(parts) < n:  # more parts: the paper's, scaled by 0.9 (new shapes, same kind)
        src = open(os.path.join(ROOT, "data", "parts", f"obj{(k - 1) % 7 + 1}.wkt")).read()
        scaled = re.sub(r"-?\d+(\.\d+)?(e-?\d+)?",
                        lambda m: repr(round(float(m.group(0)) * 0.9 ** ((k - 1) // 7 + 1), 9)), src)
        path = os.path.join(work, f"obj{(k - 1) % 7 + 1}s{(k - 1) // 7 + 1}.wkt")
        open(path, "w").write(scaled)
        parts.append(path)
        k += 1
    return parts[:n]


def openings(n):
    return [12 + k for k in range(n)]


def config(work, samples, parts, opens, name="cells"):
    cfg = {"name": name, "parts": parts,
           "grippers": [{"generator": "parallel-jaw", "jaw_width": 3.8, "jaw_height": 6.1,
                         "opening": opens}],
           "direction_sets": SETS, "samples": [samples], "seeds": [1],
           "options": {"min-energy": 0.5}, "render": False}
    path = os.path.join(work, f"{name}.yaml")
    yaml.safe_dump(cfg, open(path, "w"), sort_keys=False)
    return path


def now():
    return time.monotonic()


def cells_bench(samples):
    nparts = int(os.environ.get("EBCS_BENCH_PARTS", 10))
    nopen = int(os.environ.get("EBCS_BENCH_OPENINGS", 10))
    rounds = int(os.environ.get("EBCS_BENCH_ROUNDS", 2))
    jobs = os.cpu_count() or 2
    with tempfile.TemporaryDirectory(prefix="ebcs-bench-cells-") as work:
        parts = make_parts(work, nparts)
        opens = openings(nopen)
        cfg = config(work, samples, parts, opens)
        grippers = []
        for o in opens:  # the loop's gripper files (the sweep makes its own, timed with it)
            g = os.path.join(work, f"jaw{o}.wkt")
            subprocess.run([os.path.join(BIN, "ebcs-gripper"), "parallel-jaw", "--jaw-width",
                            "3.8", "--jaw-height", "6.1", "--opening", str(o), "--output", g,
                            "--quiet"], check=True)
            grippers.append(g)
        cells = len(parts) * len(grippers) * len(SETS)
        print(f"({'a' if samples < 10000 else 'b'}) {cells} cells: {len(parts)} parts x "
              f"{len(grippers)} jaw openings x {len(SETS)} direction sets, {samples} samples, "
              f"{jobs} cores, {rounds} round(s)", flush=True)

        def sweep(r):
            t = now()
            out = os.path.join(work, f"sweep-{r}")
            p = subprocess.run([os.path.join(BIN, "ebcs-sweep"), cfg, "--out", out, "--jobs",
                                str(jobs), "--quiet", "--no-progress"],
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            if p.returncode != 0:
                sys.exit("ebcs-sweep failed:\n" + p.stdout[-3000:])
            dt = now() - t
            subprocess.run(["rm", "-rf", out])
            return dt

        def loop(r):
            t = now()
            for part in parts:
                for g in grippers:
                    for s in SETS:
                        out = os.path.join(work, f"loop-{r}", "x")
                        subprocess.run([os.path.join(BIN, "ebcs-synthesize"), "--part", part,
                                        "--gripper", g, "--samples", str(samples),
                                        *set_flags(s), "--min-energy", "0.5", "--refine", "0",
                                        "--quiet", "--out", out, "--force"],
                                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                       check=True)
            dt = now() - t
            subprocess.run(["rm", "-rf", os.path.join(work, f"loop-{r}")])
            return dt

        t_sweep = t_loop = 0.0
        for r in range(1, rounds + 1):
            order = (sweep, loop) if r % 2 else (loop, sweep)
            for side in order:
                dt = side(r)
                print(f"    {side.__name__} round {r}: {dt:.1f} s", flush=True)
                if side is sweep:
                    t_sweep += dt
                else:
                    t_loop += dt
        target = 1.15 if samples < 10000 else 1.1
        print(f"    workflow {t_sweep:.1f} s, plain loop {t_loop:.1f} s: ratio "
              f"{t_sweep / t_loop:.3f} (target <= {target})")


def plan_bench(cells):
    # Parts x openings x the 10 sets, with as many generated openings as make `cells`.
    nparts = 100
    nopen = max(1, cells // (nparts * len(SETS)))
    with tempfile.TemporaryDirectory(prefix="ebcs-bench-plan-") as work:
        parts = []
        src = open(os.path.join(ROOT, "data", "parts", "obj1.wkt")).read()
        for k in range(nparts):
            p = os.path.join(work, f"p{k:03d}.wkt")
            open(p, "w").write(src)
            parts.append(p)
        cfg = config(work, 2000, parts, openings(nopen), name="plan")
        n = nparts * nopen * len(SETS)
        code = ("import sys, time, resource; sys.path.insert(0, sys.argv[1]);"
                "from ebcs_sweep import plan as pm; t = time.monotonic();"
                "c = pm.load_yaml(sys.argv[2]); p = pm.build_plan(c, sys.argv[2]); pm.check_schema(c, sys.argv[2]);"
                "cells = p.cells(); dt = time.monotonic() - t;"
                "print(len(cells), dt, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)")
        r = subprocess.run(["/usr/bin/python3", "-c", code, os.path.join(ROOT, "pipelines", "sweep"),
                            cfg], stdout=subprocess.PIPE, text=True, check=True)
        got, dt, mb = r.stdout.split()
        print(f"(d) {got} cells ({nparts} parts x {nopen} openings x {len(SETS)} sets): plan "
              f"{float(dt):.2f} s, peak {float(mb):.0f} MB", flush=True)
        t = now()
        p = subprocess.run(["/usr/bin/time", "-f", "%M", os.path.join(BIN, "ebcs-sweep"), cfg,
                            "--out", os.path.join(work, "out"), "--dry-run", "--quiet"],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        dt = now() - t
        peak = p.stderr.strip().splitlines()[-1] if p.stderr.strip() else "?"
        jobs = re.search(r"total\s+(\d+)", p.stdout)
        print(f"    dry run of the whole DAG ({jobs.group(1) if jobs else '?'} jobs): {dt:.1f} s, "
              f"peak {int(peak) / 1024:.0f} MB (targets: 30 s, 1 GB)" if peak.isdigit() else
              f"    dry run: {dt:.1f} s (exit {p.returncode})", flush=True)
        # The aggregate and the report of that many finished cells: every cell folder holds
        # one real cell's summary.json and cages.csv (one direct run at 2,000 samples).
        one = os.path.join(work, "one")
        subprocess.run([os.path.join(BIN, "ebcs-synthesize"), "--part", parts[0], "--gripper",
                        os.path.join(ROOT, "data", "grippers", "parallel_jaw_fig5.wkt"),
                        "--samples", "2000", "--mode", "push", "--directions", "5",
                        "--refine", "0", "--quiet", "--out", one], check=True,
                       stdout=subprocess.DEVNULL)
        out = os.path.join(work, "out")
        summary, cages = (open(os.path.join(one, f)).read() for f in ("summary.json", "cages.csv"))
        code = ("import sys, os, time; sys.path.insert(0, sys.argv[1]); sys.path.insert(0, sys.argv[2]);"
                "from ebcs_sweep import plan as pm; from ebcs_sweep.aggregate import write_aggregate;"
                "from ebcs_render.report import render_sweep;"
                "c = pm.load_yaml(sys.argv[3]); p = pm.build_plan(c, sys.argv[3]); out = sys.argv[4];"
                "s = open(sys.argv[5]).read(); g = open(sys.argv[6]).read()\n"
                "for cell in p.cells():\n"
                "    d = os.path.join(out, pm.Plan.cell_dir(*cell)); os.makedirs(d, exist_ok=True)\n"
                "    open(os.path.join(d, 'summary.json'), 'w').write(s); open(os.path.join(d, 'cages.csv'), 'w').write(g)\n"
                "t = time.monotonic(); write_aggregate(p, out); a = time.monotonic() - t\n"
                "t = time.monotonic(); render_sweep(out); r = time.monotonic() - t\n"
                "print(a, r, os.path.getsize(os.path.join(out, 'report.html')))")
        open(os.path.join(work, "summary.tmpl"), "w").write(summary)
        open(os.path.join(work, "cages.tmpl"), "w").write(cages)
        r = subprocess.run(["/usr/bin/python3", "-c", code, os.path.join(ROOT, "pipelines", "sweep"),
                            os.path.join(ROOT, "pipelines", "render"), cfg, out,
                            os.path.join(work, "summary.tmpl"), os.path.join(work, "cages.tmpl")],
                           stdout=subprocess.PIPE, text=True, check=True)
        agg, rep, size = r.stdout.split()
        print(f"    aggregate of {got} finished cells {float(agg):.1f} s, sweep report "
              f"{float(rep):.1f} s ({int(size) / 2**20:.1f} MB)", flush=True)


if __name__ == "__main__":
    what = sys.argv[1]
    if what == "cells":
        cells_bench(int(sys.argv[2]))
    elif what == "plan":
        plan_bench(int(sys.argv[2]))
    else:
        sys.exit(f"usage: {sys.argv[0]} cells SAMPLES | plan CELLS")
