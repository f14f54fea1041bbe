#!/usr/bin/python3
"""The Python package against the CLI on the same run (issue 28; prints, never asserts).

Runs ebcs-synthesize and ebcs.synthesize (each in a fresh process, alternating, --reps times)
on obj1 in the parallel jaw with the same options, each into a new folder, and prints the
median wall times: the CLI process, the Python call (ebcs.synthesize alone) and the whole
Python process (interpreter start and import included), and the call's ratio to the CLI
(target: at most 1.05). Also two syntheses on two threads of one process against one (target:
under 1.6x on 2 cores), each on one thread. Checks that every run wrote the same cages.csv.

Usage: scripts/bench_python.py [--samples 200000] [--reps 3] [--threads 0]
Environment: EBCS_BIN (default build/release/bin), EBCS_PYTHON (default build/release/python).
"""
import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.environ.get("EBCS_BIN", os.path.join(ROOT, "build", "release", "bin"))
PYDIR = os.environ.get("EBCS_PYTHON", os.path.join(ROOT, "build", "release", "python"))
PART = os.path.join(ROOT, "examples", "obj1.wkt")
GRIPPER = os.path.join(ROOT, "examples", "parallel_jaw_fig5.wkt")

CALL = """
import sys, time, ebcs
t = time.perf_counter()
ebcs.synthesize(sys.argv[1], sys.argv[2], out=sys.argv[3], samples=int(sys.argv[4]),
                threads=int(sys.argv[5]))
print(time.perf_counter() - t)
"""

TWO = """
import sys, threading, time, ebcs
n = int(sys.argv[3])
def run():
    ebcs.synthesize(sys.argv[1], sys.argv[2], samples=n, threads=1)
t = time.perf_counter(); run(); one = time.perf_counter() - t
ts = [threading.Thread(target=run) for _ in range(2)]
t = time.perf_counter()
for x in ts: x.start()
for x in ts: x.join()
print(one, time.perf_counter() - t)
"""


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, default=200000)
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--threads", type=int, default=0)
    a = ap.parse_args()
    env = dict(os.environ, PYTHONPATH=PYDIR)
    cli, call, proc, csvs = [], [], [], set()
    with tempfile.TemporaryDirectory() as tmp:
        for rep in range(a.reps):
            out = os.path.join(tmp, f"cli{rep}")
            t = time.perf_counter()
            subprocess.run([os.path.join(BIN, "ebcs-synthesize"), "--part", PART, "--gripper",
                            GRIPPER, "--samples", str(a.samples), "--out", out, "--quiet",
                            "--threads", str(a.threads)], check=True, stdout=subprocess.DEVNULL)
            cli.append(time.perf_counter() - t)
            csvs.add(open(os.path.join(out, "cages.csv")).read())
            out = os.path.join(tmp, f"py{rep}")
            t = time.perf_counter()
            p = subprocess.run([sys.executable, "-c", CALL, PART, GRIPPER, out, str(a.samples),
                                str(a.threads)], check=True, capture_output=True, text=True,
                               env=env)
            proc.append(time.perf_counter() - t)
            call.append(float(p.stdout.split()[-1]))
            csvs.add(open(os.path.join(out, "cages.csv")).read())
        two = subprocess.run([sys.executable, "-c", TWO, PART, GRIPPER, str(a.samples // 4)],
                             check=True, capture_output=True, text=True, env=env).stdout.split()
    m = statistics.median
    print(f"obj1 in the parallel jaw, {a.samples} samples, threads {a.threads or 'all'}, "
          f"median of {a.reps} (cold processes, alternating)")
    print(f"  CLI process              {m(cli):7.3f} s")
    print(f"  ebcs.synthesize call     {m(call):7.3f} s   ratio to the CLI {m(call) / m(cli):.3f} "
          "(target <= 1.05)")
    print(f"  Python process (import)  {m(proc):7.3f} s   ratio to the CLI {m(proc) / m(cli):.3f}")
    one, both = float(two[0]), float(two[1])
    print(f"  two syntheses on two threads ({a.samples // 4} samples, 1 thread each): "
          f"{both:.3f} s against {one:.3f} s for one ({both / one:.2f}x; target < 1.6x on 2 cores)")
    print(f"  cages.csv identical across all runs: {len(csvs) == 1}")


if __name__ == "__main__":
    main()
