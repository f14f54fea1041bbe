"""Helpers for the sweep tests: where things are, a small sweep config, running ebcs-sweep."""
import json
import os
import shutil
import subprocess
import tempfile

BIN = os.environ.get("EBCS_BIN_DIR", "")
SRC = os.environ.get("EBCS_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
SWEEP = os.path.join(BIN, "ebcs-sweep")
DATA = os.path.join(SRC, "data")
SAMPLES = 6000  # enough for cages of obj3 in the jaw, small enough for seconds per cell


def small_config(**overrides):
    """The acceptance sweep: 2 parts x 2 grippers (one from ebcs-gripper parameters) x
    2 direction sets (gravity 90, push M = 3 over 90 +- 30), 1 seed."""
    cfg = {
        "name": "test",
        "parts": [os.path.join(DATA, "parts", "obj1.wkt"), os.path.join(DATA, "parts", "obj3.wkt")],
        "grippers": [os.path.join(DATA, "grippers", "parallel_jaw_fig5.wkt"),
                     {"generator": "parallel-jaw", "jaw_width": 3.8, "jaw_height": 6.1,
                      "opening": 12}],
        "direction_sets": [{"name": "down", "mode": "gravity", "direction": 90},
                           {"name": "push3", "mode": "push", "directions": 3,
                            "angle_limit": 30, "center": 90}],
        "samples": [SAMPLES],
        "seeds": [1],
        "threads": [1],
        "options": {"min-energy": 0.5},
    }
    cfg.update(overrides)
    return cfg


def write_config(folder, cfg, name="sweep.yaml"):
    import yaml
    path = os.path.join(folder, name)
    with open(path, "w") as f:
        yaml.safe_dump(cfg, f, sort_keys=False)
    return path


def run_sweep(config, out, *args, **kw):
    return subprocess.run([SWEEP, config, "--out", out, *args], stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True, **kw)


RESULT_FILES = ("aggregate.csv", "aggregate.json", "cages.csv")


def result_files(out):
    """Every result file of a sweep (aggregate and per-cell summaries), relative paths."""
    files = [f for f in RESULT_FILES if os.path.exists(os.path.join(out, f))]
    for root, _, names in os.walk(os.path.join(out, "cells")):
        for n in names:
            if n in ("summary.json", "cages.csv", "best.svg", "report.html") or n.endswith(".svg"):
                files.append(os.path.relpath(os.path.join(root, n), out))
    return sorted(files)


def read_bytes(path):
    with open(path, "rb") as f:
        return f.read()


def job_counts(dry_run_output):
    """Snakemake's 'Job stats' table from a dry run: rule -> number of jobs."""
    counts, on = {}, False
    for line in dry_run_output.splitlines():
        if line.startswith("Job stats"):
            on = True
            continue
        if not on:
            continue
        parts = line.split()
        if not parts or parts[0].startswith("---") or parts[0] == "job":
            continue
        if parts[0] == "total":
            break
        if len(parts) >= 2 and parts[1].isdigit():
            counts[parts[0]] = int(parts[1])
    return counts


class TempDir:
    def __init__(self):
        self.path = tempfile.mkdtemp(prefix="ebcs-sweep-test-")

    def __enter__(self):
        return self.path

    def __exit__(self, *exc):
        shutil.rmtree(self.path, ignore_errors=True)


def load_json(path):
    with open(path) as f:
        return json.load(f)
