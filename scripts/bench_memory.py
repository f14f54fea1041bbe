#!/usr/bin/python3
"""ebcs-synthesize's pre-run memory estimate against its measured peak (issue 29; prints, never
asserts). For each sample count and mode, runs ebcs-synthesize on obj1 in the parallel jaw
(defaults, no --force) under /usr/bin/time -v and prints the peak resident memory, the estimate
(ebcs.synthesize_peak_bytes for the directions that run at once) and their ratio (target: within
1.25x either way), the peak per sample, and the wall time against a linear one from the
smallest count of the mode (target: at most 1.15x from 1M).

Usage: scripts/bench_memory.py [--samples 200000 1000000 2000000] [--modes gravity push]
       [--threads 2]
       scripts/bench_memory.py --large   (the large-run bench: 1M, 2M, 5M and 10M, gravity)
Environment: EBCS_BIN (default build/release/bin), EBCS_PYTHON (default build/release/python).
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.environ.get("EBCS_BIN", os.path.join(ROOT, "build", "release", "bin"))
sys.path.insert(0, os.environ.get("EBCS_PYTHON", os.path.join(ROOT, "build", "release", "python")))
import ebcs  # noqa: E402

PART = os.path.join(ROOT, "data", "parts", "obj1.wkt")
GRIPPER = os.path.join(ROOT, "data", "grippers", "parallel_jaw_fig5.wkt")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, nargs="+", default=[200000, 1000000, 2000000])
    ap.add_argument("--modes", nargs="+", default=["gravity", "push"])
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--large", action="store_true",
                    help="1M, 2M, 5M and 10M samples, gravity (issue 29's large-run bench)")
    ap.add_argument("--no-files", action="store_true",
                    help="--no-filtration-files (less disk at 10M; about 6%% less memory)")
    a = ap.parse_args()
    if a.large:
        a.samples, a.modes = [1000000, 2000000, 5000000, 10000000], ["gravity"]
    print(f"obj1 in the parallel jaw, --threads {a.threads}, defaults otherwise"
          + (", --no-filtration-files" if a.no_files else ""))
    print(f"{'mode':8} {'samples':>9} {'peak':>10} {'estimate':>10} {'est/peak':>9} "
          f"{'bytes/sample':>13} {'wall s':>7} {'vs linear':>9}")
    for mode in a.modes:
        first = None  # (samples, wall) of the mode's first run: the linear reference
        for n in sorted(a.samples):
            with tempfile.TemporaryDirectory() as tmp:
                cmd = ["/usr/bin/time", "-v", os.path.join(BIN, "ebcs-synthesize"), "--part",
                       PART, "--gripper", GRIPPER, "--samples", str(n), "--mode", mode,
                       "--threads", str(a.threads), "--out", os.path.join(tmp, "run"),
                       "--quiet"] + (["--no-filtration-files"] if a.no_files else [])
                p = subprocess.run(cmd, capture_output=True, text=True)
                if p.returncode != 0:
                    print(f"{mode:8} {n:9d}  failed: {p.stderr.strip().splitlines()[:1]}")
                    continue
                kb = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", p.stderr).group(1))
                wall = re.search(r"Elapsed \(wall clock\) time.*: (?:(\d+):)?(\d+):([\d.]+)", p.stderr)
                secs = (int(wall.group(1) or 0) * 3600 + int(wall.group(2)) * 60 +
                        float(wall.group(3)))
                dirs = 1 if mode == "gravity" else ebcs.DEFAULTS["directions"]
                est = ebcs.synthesize_peak_bytes(n, min(a.threads, dirs))
                peak = kb * 1024
                first = first or (n, secs)
                linear = secs / (first[1] * n / first[0])
                print(f"{mode:8} {n:9d} {peak / 2**20:8.0f} M {est / 2**20:8.0f} M "
                      f"{est / peak:9.2f} {peak / n:13.0f} {secs:7.1f} {linear:8.2f}x", flush=True)


if __name__ == "__main__":
    main()
