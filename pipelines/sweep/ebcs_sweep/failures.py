"""What a sweep knows about its failed jobs: one small record per failed job.

A job of the sweep runs under a guard (`guarded_run`): when the command fails, or the job is
terminated (SIGTERM: `scancel`, a Slurm time limit), the guard writes
OUT/failures/<job>.json = {"cells": [cell folders], "status": "failed: ...", "log": path,
"exit_code": N, "slurm_job_id": id or null} and the job fails as before, so Snakemake keeps
going with the other jobs (--keep-going) and retries it where asked (--retries). A job that
succeeds removes its record. A job killed outright (SIGKILL: the out-of-memory killer, a node
lost) leaves no record: its cells have no result, and the aggregate says so.

The aggregate (aggregate.py) gives every cell a status from these records, the progress line
(progress.py) counts them, and ebcs-sweep prints them. Slurm's own word for a failed job
(TIMEOUT, CANCELLED, NODE_FAIL, OUT_OF_MEMORY) is appended by the profile's status script to
logs/slurm/failed-jobs.tsv and makes the status precise.
"""
from __future__ import annotations

import json
import os
import signal
import subprocess

from .cell import write_atomically

FAILURES_DIR = "failures"
SLURM_FAILED = os.path.join("logs", "slurm", "failed-jobs.tsv")

EXIT_MEANING = {1: "an error", 2: "a usage error", 3: "bad input", 4: "a broken lower bound"}
SIGNAL_MEANING = {
    signal.SIGKILL: "killed (SIGKILL: out of memory, or its job or node was lost)",
    signal.SIGTERM: "terminated (SIGTERM: cancelled, or past its time limit)",
    signal.SIGINT: "interrupted (SIGINT)",
}
SLURM_MEANING = {
    "TIMEOUT": "past its Slurm time limit (TIMEOUT)",
    "CANCELLED": "cancelled (Slurm CANCELLED: scancel)",
    "NODE_FAIL": "its node failed (Slurm NODE_FAIL)",
    "OUT_OF_MEMORY": "out of memory (Slurm OUT_OF_MEMORY)",
    "PREEMPTED": "preempted (Slurm PREEMPTED)",
    "BOOT_FAIL": "its node did not boot (Slurm BOOT_FAIL)",
    "DEADLINE": "past its deadline (Slurm DEADLINE)",
}


def record_path(out_dir: str, job: str) -> str:
    return os.path.join(out_dir, FAILURES_DIR, job + ".json")


def describe_exit(code: int) -> str:
    """A process's exit code (negative: the signal that ended it; 128 + n from a shell)."""
    sig = -code if code < 0 else (code - 128 if code > 128 else None)
    if sig is not None:
        try:
            return SIGNAL_MEANING.get(sig, f"ended by signal {signal.Signals(sig).name}")
        except ValueError:
            return f"ended by signal {sig}"
    return f"exit {code} ({EXIT_MEANING.get(code, 'failed')})"


def log_reason(log: str | None) -> str:
    """The line of a job's log that says what went wrong (the last one naming an error)."""
    if not log or not os.path.exists(log):
        return ""
    try:
        with open(log, errors="replace") as f:
            lines = [ln.strip() for ln in f.read()[-20000:].splitlines() if ln.strip()]
    except OSError:
        return ""
    for ln in reversed(lines):
        if "error" in ln.lower() or "failed" in ln.lower():
            return ln[:300]
    return lines[-1][:300] if lines else ""


def write_json_atomically(path: str, doc) -> None:
    os.makedirs(os.path.dirname(path), exist_ok=True)
    write_atomically(path, json.dumps(doc, indent=1) + "\n")


def write_record(path: str, cells, code: int, log: str | None) -> dict:
    reason = log_reason(log)
    status = "failed: " + describe_exit(code) + (f": {reason}" if reason else "")
    doc = {"cells": list(cells), "status": status, "log": log, "exit_code": code,
           "slurm_job_id": os.environ.get("SLURM_JOB_ID")}
    write_json_atomically(path, doc)
    return doc


def clear_record(path: str) -> None:
    try:
        os.remove(path)
    except FileNotFoundError:
        pass


def slurm_states(out_dir: str) -> dict:
    """Slurm job id -> its final state, as the profile's status script saw it fail."""
    states = {}
    path = os.path.join(out_dir, SLURM_FAILED)
    if os.path.exists(path):
        with open(path) as f:
            for line in f:
                parts = line.split()
                if len(parts) >= 2:
                    states[parts[0]] = parts[1]
    return states


def records(out_dir: str):
    """Every readable failure record under OUT/failures, oldest first (a record being written,
    or a file that is not one, is skipped)."""
    found = []
    for dirpath, _, names in os.walk(os.path.join(out_dir, FAILURES_DIR)):
        for n in names:
            if not n.endswith(".json"):
                continue
            p = os.path.join(dirpath, n)
            try:
                with open(p) as f:
                    doc = json.load(f)
                mtime = os.path.getmtime(p)
            except (OSError, ValueError):
                continue
            if isinstance(doc, dict) and isinstance(doc.get("cells"), list):
                found.append((mtime, p, doc))
    return [doc for _, _, doc in sorted(found, key=lambda t: (t[0], t[1]))]


def read_records(out_dir: str) -> dict:
    """Cell folder -> the record of the (last written) failed job that names it, its status
    made precise by Slurm's state where the profile's status script saw one."""
    found = records(out_dir)
    states = slurm_states(out_dir) if found else {}
    by_cell = {}
    for doc in found:
        state = states.get(str(doc.get("slurm_job_id") or ""))
        if state:
            base = state.split()[0].rstrip("+")
            if base in SLURM_MEANING:
                doc = dict(doc, status="failed: " + SLURM_MEANING[base])
        for c in doc["cells"]:
            by_cell[c] = doc
    return by_cell


def guarded_run(cmd, record: str, cells, log: str | None, stdout=None) -> int:
    """Runs `cmd`; on failure or SIGTERM writes the job's failure record, on success removes
    it. Returns the exit code for the job (128 + n for signal n, like a shell)."""
    child = None
    terminated = []

    def on_term(signum, frame):
        terminated.append(signum)
        if child is not None and child.poll() is None:
            child.send_signal(signum)

    old = signal.signal(signal.SIGTERM, on_term)
    try:
        child = subprocess.Popen(cmd, stdout=stdout, stderr=subprocess.STDOUT if stdout else None)
        while True:
            try:
                code = child.wait()
                break
            except InterruptedError:
                continue
    finally:
        signal.signal(signal.SIGTERM, old)
    if terminated:
        code = -signal.SIGTERM
    if code == 0:
        clear_record(record)
        return 0
    write_record(record, cells, code, log)
    return 128 - code if code < 0 else code
