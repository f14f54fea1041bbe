"""A cell's summary: ebcs-synthesize itself ranks the cell's directions.

The stage files the workflow made (samples, complex, and per direction the cages, and the
filtration where the sweep keeps intermediates) are linked into a scratch folder under the
names ebcs-synthesize uses, and
ebcs-synthesize runs there with the cell's options: it finds every stage file with matching
provenance, reuses it, and writes summary.json and cages.csv with the very code a direct
run uses. So a cell summary equals a direct run's summary by construction; the job fails
loudly if any stage was not reused (that would be a bug in how the workflow names or
parameterises a stage, never something to paper over by recomputing).

The cell keeps a summary.json without run-dependent fields (timings, reuse flags and the
absolute paths move to timings.json), so that two runs of one sweep give byte-identical
result files.
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys


def write_atomically(path: str, text: str):
    tmp = f"{path}.tmp.{os.getpid()}"
    with open(tmp, "w") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def finish_cell(scratch: str, cell_dir: str, bin_dir: str, threads: int, part_display: str,
                gripper_display: str, verify=None, render_dir=None, check_reused=True) -> int:
    """From a run folder of ebcs-synthesize (`scratch`: summary.json, cages.csv and the stage
    files, or links to them) to the cell's folder: ebcs-verify where asked, the summary
    without its run-dependent fields (timings.json keeps them), the pictures where asked, and
    summary.json last. The one owner of what a cell folder holds, for a stage-wise cell and
    for a cell of a run job alike. `verify`: (planner, time limit, cages) or None;
    `check_reused`: the stage files must all have been reused (a stage-wise cell)."""
    os.makedirs(cell_dir, exist_ok=True)
    if verify:
        vcmd = [os.path.join(bin_dir, "ebcs-verify"), scratch, "--planner", verify[0],
                "--time-limit", verify[1], "--cages", verify[2],
                "--threads", str(threads), "--quiet"]
        v = subprocess.run(vcmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if v.returncode != 0:
            sys.stderr.write(v.stdout)
            sys.stderr.write(f"ebcs-sweep cell: ebcs-verify failed (exit {v.returncode}"
                             f"{': a broken lower bound' if v.returncode == 4 else ''}): "
                             f"{' '.join(vcmd)}\n")
            return v.returncode
    with open(os.path.join(scratch, "summary.json")) as f:
        summary = json.load(f)
    not_reused = [k for k, v in summary.get("reused", {}).items() if not v]
    if check_reused and not_reused:
        sys.stderr.write(f"ebcs-sweep cell: ebcs-synthesize recomputed {', '.join(not_reused)} "
                         f"for {cell_dir}: the workflow's stage files do not match the cell's "
                         "options (a bug in the sweep workflow)\n")
        return 1
    run = {"timings_s": summary.pop("timings_s", {}), "reused": summary.pop("reused", {}),
           "part": summary["parameters"]["part"], "gripper": summary["parameters"]["gripper"]}
    # Verification seconds are run-dependent like the timings: kept in timings.json.
    vsec = []
    for d in summary["directions"]:
        for c in d["cages"]:
            if "verify_seconds" in c:
                vsec.append(c.pop("verify_seconds"))
        if isinstance(d.get("best"), dict):
            d["best"].pop("verify_seconds", None)
    if vsec:
        run["verify_seconds"] = vsec
    summary["parameters"]["part"] = part_display
    summary["parameters"]["gripper"] = gripper_display
    with open(os.path.join(scratch, "cages.csv")) as f:
        cages_csv = f.read()
    write_atomically(os.path.join(cell_dir, "cages.csv"), cages_csv)
    write_atomically(os.path.join(cell_dir, "timings.json"), json.dumps(run, indent=2) + "\n")
    if render_dir:
        # Pictures while the stage files are at hand: best.svg for the sweep's report and a
        # light report.html (no slices, no timings: deterministic like the summary).
        sys.path.insert(0, render_dir)
        from ebcs_render.report import render_cell
        with open(os.path.join(scratch, "summary.json"), "w") as f:
            json.dump(summary, f)
        render_cell(scratch, os.path.join(cell_dir, "best.svg"))
        shutil.rmtree(os.path.join(cell_dir, "render"), ignore_errors=True)
        os.replace(os.path.join(scratch, "render"), os.path.join(cell_dir, "render"))
        os.replace(os.path.join(scratch, "report.html"), os.path.join(cell_dir, "report.html"))
    if os.path.exists(os.path.join(scratch, "verify.h5")):  # the escape paths (ebcs-verify)
        os.replace(os.path.join(scratch, "verify.h5"), os.path.join(cell_dir, "verify.h5"))
    # summary.json last: its presence means the cell is done.
    write_atomically(os.path.join(cell_dir, "summary.json"), json.dumps(summary, indent=2) + "\n")
    return 0


def main(argv=None):
    ap = argparse.ArgumentParser(description="Write one sweep cell's summary")
    ap.add_argument("--bin", required=True)
    ap.add_argument("--cell-dir", required=True)
    ap.add_argument("--samples-file", required=True)
    ap.add_argument("--complex-file", required=True)
    ap.add_argument("--filtration", action="append", default=[])
    ap.add_argument("--cages", action="append", default=[])
    ap.add_argument("--part-display", required=True)
    ap.add_argument("--gripper-display", required=True)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--verify-planner", default=None,
                    help="run ebcs-verify on the cell with this planner (upper bounds)")
    ap.add_argument("--verify-time-limit", default="5")
    ap.add_argument("--verify-cages", default="1")
    ap.add_argument("--render-dir", default=None,
                    help="ebcs-render's package folder: draw the cell's best cage and report")
    ap.add_argument("synthesize_args", nargs=argparse.REMAINDER)
    a = ap.parse_args(argv)
    args = a.synthesize_args[1:] if a.synthesize_args[:1] == ["--"] else a.synthesize_args

    os.makedirs(a.cell_dir, exist_ok=True)
    scratch = os.path.join(a.cell_dir, ".synthesize")
    shutil.rmtree(scratch, ignore_errors=True)
    os.makedirs(scratch)
    links = [("samples.h5", a.samples_file), ("complex.h5", a.complex_file)]
    links += [(f"filtration-{k}.h5", p) for k, p in enumerate(a.filtration)]
    links += [(f"cages-{k}.h5", p) for k, p in enumerate(a.cages)]
    for name, target in links:
        os.symlink(os.path.abspath(target), os.path.join(scratch, name))
    # The caller passes the cell's --refine: 0 for samples from ebcs-sample, else the rounds
    # its `refined` job ran with.
    cmd = [os.path.join(a.bin, "ebcs-synthesize"), *args, "--out", scratch,
           "--threads", str(a.threads), "--quiet"]
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if r.returncode != 0:
        sys.stderr.write(r.stdout)
        sys.stderr.write(f"ebcs-sweep cell: ebcs-synthesize failed (exit {r.returncode}): "
                         f"{' '.join(cmd)}\n")
        return r.returncode
    verify = (a.verify_planner, a.verify_time_limit, a.verify_cages) if a.verify_planner else None
    rc = finish_cell(scratch, a.cell_dir, a.bin, a.threads, a.part_display, a.gripper_display,
                     verify=verify, render_dir=a.render_dir, check_reused=True)
    if rc == 0:
        shutil.rmtree(scratch, ignore_errors=True)
    return rc


if __name__ == "__main__":
    sys.exit(main())
