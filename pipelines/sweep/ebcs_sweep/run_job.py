"""A sweep's `run` job: one part x gripper x samples x seed, all its cells in one process.

ebcs-synthesize --cells samples and triangulates once, computes every distinct direction of
every set once (its persistence once per mode asked of it) and writes each cell's
summary.json and cages.csv as a run of that cell's options would (the same code); each cell
folder is then finished by cell.finish_cell, the owner of what a cell folder holds, exactly
as a stage-wise cell's is. So a cell's files are the same bytes whichever way it was computed.
Stage files are put where the stage-wise jobs would leave them when the sweep keeps
intermediates, and removed otherwise.

    python -m ebcs_sweep.run_job --spec JSON
where JSON (one argument) holds bin, run_dir, record, log, threads, keep, render_dir, verify,
synthesize (the run's ebcs-synthesize arguments) and cells: [{dir, args, mode, part_display,
gripper_display, akeys}].
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import signal
import sys

from .cell import finish_cell, write_atomically
from .failures import clear_record, guarded_run, write_record
from .plan import number_text


def link_stage_files(scratch: str, work: str, files: dict):
    for name, target in files.items():
        dst = os.path.join(scratch, name)
        if not os.path.lexists(dst):
            os.symlink(os.path.abspath(os.path.join(work, target)), dst)


def keep_stage_files(work: str, run_dir: str, manifest: dict):
    """The stage files under the names the stage-wise jobs give them (Snakefile: RUN/...)."""
    for name in manifest["stage_files"]:
        os.replace(os.path.join(work, name), os.path.join(run_dir, name))
    for d in manifest["directions"]:
        out = os.path.join(run_dir, "dir", "a" + number_text(d["angle_deg"]), "out")
        os.makedirs(out, exist_ok=True)
        if d.get("filtration"):
            os.replace(os.path.join(work, d["filtration"]), os.path.join(out, "filtration.h5"))
        for mode, f in d["cages"].items():
            os.replace(os.path.join(work, f), os.path.join(out, f"cages-{mode}.h5"))


def test_kill_once(run_dir: str):
    """Test-only (docs/cli.md): with EBCS_SWEEP_TEST_KILL_ONCE=DIR, the first attempt of each
    run job kills itself with SIGKILL (as the out-of-memory killer or a lost node would end
    it, leaving no failure record); DIR remembers which runs were killed."""
    marks = os.environ.get("EBCS_SWEEP_TEST_KILL_ONCE")
    if not marks:
        return
    os.makedirs(marks, exist_ok=True)
    mark = os.path.join(marks, run_dir.replace("/", "_"))
    if not os.path.exists(mark):
        open(mark, "w").close()
        os.kill(os.getpid(), 9)


def test_sleep(run_dir: str):
    """Test-only (docs/cli.md): with EBCS_SWEEP_TEST_SLEEP=TEXT:SECONDS, a run job whose run
    folder contains TEXT first sleeps that long (a slow job, for the Slurm fault tests)."""
    v = os.environ.get("EBCS_SWEEP_TEST_SLEEP")
    if not v or ":" not in v:
        return
    text, seconds = v.rsplit(":", 1)
    if text in run_dir:
        import time
        time.sleep(float(seconds))


def main(argv=None):
    ap = argparse.ArgumentParser(description="Run one sweep run job (all its cells)")
    ap.add_argument("--spec", required=True, help="the job, as JSON")
    a = ap.parse_args(argv)
    spec = json.loads(a.spec)
    cell_dirs = [c["dir"] for c in spec["cells"]]

    def on_term(signum, frame):  # scancel or a time limit, outside ebcs-synthesize itself
        write_record(spec["record"], cell_dirs, -signum, spec["log"])
        os._exit(128 + signum)

    signal.signal(signal.SIGTERM, on_term)
    test_kill_once(spec["run_dir"])
    test_sleep(spec["run_dir"])
    run_dir, cells = spec["run_dir"], spec["cells"]
    record, log = spec["record"], spec["log"]
    work = os.path.join(run_dir, ".run")
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    scratch = [os.path.join(work, f"cell-{i}") for i in range(len(cells))]
    cells_file = os.path.join(work, "cells-in.json")
    with open(cells_file, "w") as f:
        json.dump({"cells": [{"out": s, "args": c["args"]} for s, c in zip(scratch, cells)]}, f)
    cmd = [os.path.join(spec["bin"], "ebcs-synthesize"), *spec["synthesize"],
           "--threads", str(spec["threads"]), "--quiet", "--cells", cells_file, "--out", work]
    if not spec["keep"]:
        cmd.append("--no-filtration-files")
    sys.stdout.flush()
    code = guarded_run(cmd, record, cell_dirs, log)
    if code != 0:
        print(f"ebcs-sweep run: ebcs-synthesize failed (exit {code}): {' '.join(cmd)}",
              file=sys.stderr)
        return code
    with open(os.path.join(work, "cells.json")) as f:
        manifest = json.load(f)
    verify = spec.get("verify")
    verify = (verify["planner"], verify["time_limit"], str(verify["cages"])) if verify else None
    try:
        for s, c, m in zip(scratch, cells, manifest["cells"]):
            if verify or spec.get("render_dir"):
                link_stage_files(s, work, m["files"])
            rc = finish_cell(s, c["dir"], spec["bin"], spec["threads"], c["part_display"],
                             c["gripper_display"], verify=verify,
                             render_dir=spec.get("render_dir"), check_reused=False)
            if rc != 0:
                write_record(record, cell_dirs, rc, log)
                return rc
        if spec["keep"]:
            keep_stage_files(work, run_dir, manifest)
    except Exception as e:  # noqa: BLE001 - recorded, then the job fails as it would
        print(f"ebcs-sweep run: {type(e).__name__}: {e}", file=sys.stderr)
        sys.stderr.flush()
        write_record(record, cell_dirs, 1, log)
        raise
    shutil.rmtree(work, ignore_errors=True)
    clear_record(record)
    # The job's output (Snakemake's record that the run is done): which cells it wrote.
    write_atomically(os.path.join(run_dir, "run.json"),
                     json.dumps({"cells": cell_dirs}, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
