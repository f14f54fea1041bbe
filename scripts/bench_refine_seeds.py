#!/usr/bin/python3
"""Refinement against uniform sampling over seeds (issue 31; prints, never asserts).

For every row of data/reference-energies.csv (or those matching --rows), at each sample count
and seed, runs ebcs-synthesize twice: with its default (whatever rounds it picks) and with
--refine 0. Prints per row and sample count the worst seed's best energy as a ratio of the
reference, for both, their means and the default's mean wall time over the uniform one's.
The target (docs/design.md, "Adaptive refinement"): the default's worst at least the uniform's
worst on every row, and at least 0.9 of the reference from 12,500 samples.

Two runs go side by side (one thread each), so the times are comparable within one table.
Extra ebcs-synthesize options for the default column: --default-args "--refine 2".

Usage: scripts/bench_refine_seeds.py [--samples 12500 25000 50000] [--seeds 1-6]
       [--rows REGEX] [--jobs 2] [--default-args ARGS] [--per-seed]
Environment: EBCS_BIN (default build/release/bin).
"""
import argparse
import concurrent.futures
import json
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def seeds(text):
    if "-" in text:
        a, b = text.split("-")
        return list(range(int(a), int(b) + 1))
    return [int(s) for s in text.split(",")]


def reference_rows(pattern):
    rows = []
    with open(os.path.join(ROOT, "data/reference-energies.csv")) as f:
        lines = [l.strip() for l in f if l.strip() and not l.startswith("#")]
    for line in lines[1:]:
        part, gripper, direction, ref, source = line.split(",")
        name = f"{os.path.basename(part)[:-4]} in {os.path.basename(gripper)[:-4]}"
        if source == "analytic":
            name = f"{os.path.basename(os.path.dirname(part))}"
        if re.search(pattern, name) or re.search(pattern, part + "," + gripper):
            rows.append((name, part, gripper, direction, float(ref)))
    return rows


def run(binary, work, part, gripper, direction, samples, seed, extra):
    out = tempfile.mkdtemp(dir=work)
    cmd = [binary, "--part", os.path.join(ROOT, part), "--gripper", os.path.join(ROOT, gripper),
           "--direction", direction, "--samples", str(samples), "--seed", str(seed),
           "--min-energy", "0", "--threads", "1", "--out", out, "--quiet", *extra]
    t0 = time.monotonic()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    seconds = time.monotonic() - t0
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    shutil.rmtree(out)
    best = summary["best"]
    return (best["escape_energy"] if best else 0.0), seconds, summary["parameters"]["refine"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--samples", nargs="+", type=int, default=[12500, 25000, 50000])
    ap.add_argument("--seeds", type=seeds, default=seeds("1-6"))
    ap.add_argument("--rows", default=".")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--default-args", default="")
    ap.add_argument("--per-seed", action="store_true", help="also print every seed's ratios")
    a = ap.parse_args()
    binary = os.path.join(os.environ.get("EBCS_BIN", os.path.join(ROOT, "build/release/bin")),
                          "ebcs-synthesize")
    if not os.access(binary, os.X_OK):
        sys.exit(f"bench_refine_seeds: build first ({binary})")
    extra = shlex.split(a.default_args)
    rows = reference_rows(a.rows)
    work = tempfile.mkdtemp(prefix="ebcs-bench-refine-")
    print(f"{'pair':<34} {'samples':>7} {'rounds':>6} | {'default worst':>13} {'uniform worst':>13} |"
          f" {'default mean':>12} {'uniform mean':>12} | {'t d/u':>5}")
    worst_gap = None
    try:
        with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
            for name, part, gripper, direction, ref in rows:
                for n in a.samples:
                    jobs = {(kind, s): pool.submit(run, binary, work, part, gripper, direction, n, s,
                                                   extra if kind == "d" else ["--refine", "0"])
                            for s in a.seeds for kind in ("d", "u")}
                    res = {k: f.result() for k, f in jobs.items()}
                    d = [res[("d", s)][0] / ref for s in a.seeds]
                    u = [res[("u", s)][0] / ref for s in a.seeds]
                    td = sum(res[("d", s)][1] for s in a.seeds)
                    tu = sum(res[("u", s)][1] for s in a.seeds)
                    rounds = res[("d", a.seeds[0])][2]
                    flag = "" if min(d) >= min(u) - 1e-9 and min(d) >= 0.9 else "  <-"
                    print(f"{name:<34} {n:>7} {rounds:>6} | {min(d):>13.3f} {min(u):>13.3f} |"
                          f" {sum(d) / len(d):>12.3f} {sum(u) / len(u):>12.3f} | {td / tu:>5.2f}{flag}",
                          flush=True)
                    if a.per_seed:
                        print(f"{'':<34} {'':>7} {'':>6} |  default: " + " ".join(f"{v:.3f}" for v in d)
                              + "  uniform: " + " ".join(f"{v:.3f}" for v in u), flush=True)
                    gap = min(d) - min(u)
                    worst_gap = gap if worst_gap is None else min(worst_gap, gap)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    print(f"worst (default worst - uniform worst) over rows: {worst_gap:+.3f}")


if __name__ == "__main__":
    main()
