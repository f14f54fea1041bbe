"""The sweep's aggregate: one row per cell, every cage, and the timings apart.

aggregate.csv, aggregate.json and cages.csv hold only results, in a fixed order (part,
gripper, direction set, samples, seed, threads), so two runs of one sweep compare byte for
byte; the run-dependent figures (seconds, peak memory) go to timings.csv.
"""
from __future__ import annotations

import csv
import io
import json
import os

from .failures import read_records
from .plan import Plan

AGGREGATE_COLUMNS = [
    "part", "gripper", "direction_set", "mode", "samples", "seed", "threads",
    "best_escape_energy", "best_angle_deg", "best_x", "best_y", "best_theta_deg",
    "best_reachable", "cages", "reachable_cages", "directions", "hidden_fraction",
    "complex_vertices", "bytes_kept", "best_escape_energy_upper",
    # "ok", or "failed: <what happened>" with the log's path (failures.py); a failed cell
    # has no results.
    "status",
]
FAILURE_COLUMNS = ["part", "gripper", "direction_set", "mode", "samples",
                                        "seed", "threads", "status", "log", "cell"]
TIMING_COLUMNS = ["stage", "part", "gripper", "samples", "seed", "threads", "direction",
                  "mode", "direction_set", "seconds", "cpu_s", "max_rss_mb"]
CELL_KEYS = ["part", "gripper", "direction_set", "samples", "seed", "threads"]


def text(v) -> str:
    """A value as the CSV shows it: numbers as ebcs-synthesize prints them (%.10g)."""
    if v is None:
        return ""
    if isinstance(v, bool):
        return "1" if v else "0"
    if isinstance(v, float):
        return "%.10g" % v
    return str(v)


def file_bytes(path: str) -> int:
    total = 0
    if os.path.isfile(path):
        return os.path.getsize(path)
    for root, _, files in os.walk(path):
        for f in files:
            total += os.path.getsize(os.path.join(root, f))
    return total


def cell_row(plan: Plan, cell, summary: dict, out_dir: str) -> dict:
    part, gripper, dset, samples, seed, threads = cell
    best = summary.get("best")
    cages = sum(len(d["cages"]) for d in summary["directions"])
    reachable = sum(1 for d in summary["directions"] for c in d["cages"] if c["reachable"])
    cell_dir = os.path.join(out_dir, Plan.cell_dir(*cell))
    # What the cell keeps (results and pictures), its timing record aside: timings differ
    # from run to run, and bytes_kept must not.
    kept = file_bytes(cell_dir) - file_bytes(os.path.join(cell_dir, "timings.json"))
    # Stage files still on disk (keep_intermediates: true) count toward every cell using them.
    run_dir = os.path.join(out_dir, Plan.run_dir(part, gripper, samples, seed, threads))
    mode = plan.sets[dset].mode
    for name in ("samples.h5", "complex.h5"):
        kept += file_bytes(os.path.join(run_dir, name))
    for akey in plan.angle_keys(dset):
        kept += file_bytes(os.path.join(run_dir, "dir", akey, "out", "filtration.h5"))
        kept += file_bytes(os.path.join(run_dir, "dir", akey, "out", f"cages-{mode}.h5"))
    energy = None if best is None else best["escape_energy"]
    return {
        "part": part, "gripper": gripper, "direction_set": dset, "mode": mode,
        "samples": samples, "seed": seed, "threads": threads,
        "best_escape_energy": energy,
        "best_angle_deg": None if best is None else best["angle_deg"],
        "best_x": None if best is None else best["x"],
        "best_y": None if best is None else best["y"],
        "best_theta_deg": None if best is None else best["theta_deg"],
        "best_reachable": None if best is None else best["reachable"],
        "cages": cages, "reachable_cages": reachable,
        "directions": len(summary["directions"]),
        "hidden_fraction": summary["complex"].get("hidden_fraction"),
        "complex_vertices": summary["complex"]["vertices"],
        "bytes_kept": kept,
        # With verify: the proved upper bound of the best cage (a number, "none" when no
        # escape path was found); empty when not verified.
        "best_escape_energy_upper": None if best is None else best.get("escape_energy_upper"),
        "status": "ok",
    }


def failed_row(plan: Plan, cell, record) -> dict:
    part, gripper, dset, samples, seed, threads = cell
    row = {c: None for c in AGGREGATE_COLUMNS}
    row.update({"part": part, "gripper": gripper, "direction_set": dset,
                "mode": plan.sets[dset].mode, "samples": samples, "seed": seed,
                "threads": threads})
    if record is None:
        row["status"] = "failed: no result (its job did not finish: killed, or not run yet)"
        row["log"] = ""
    else:
        log = record.get("log") or ""
        row["status"] = record["status"] + (f" (log: {log})" if log else "")
        row["log"] = log
    row["cell"] = Plan.cell_dir(*cell)
    return row


def read_benchmark(path: str):
    """Snakemake's benchmark file: a header line and one row (s, h:m:s, max_rss, ...)."""
    if not os.path.exists(path):
        return None
    with open(path) as f:
        rows = list(csv.DictReader(f, delimiter="\t"))
    if not rows:
        return None
    r = rows[-1]

    def num(k):
        try:
            return float(r.get(k, ""))
        except ValueError:
            return None
    return {"seconds": num("s"), "cpu_s": num("cpu_time"), "max_rss_mb": num("max_rss")}


def timing_rows(plan: Plan, out_dir: str):
    rows = []

    def add(stage, bench, part, gripper, samples, seed, threads, direction="", mode="", dset=""):
        b = read_benchmark(os.path.join(out_dir, bench))
        if b is None:
            return
        rows.append({"stage": stage, "part": part, "gripper": gripper, "samples": samples,
                     "seed": seed, "threads": threads, "direction": direction, "mode": mode,
                     "direction_set": dset, **b})

    for (p, g, n, seed, t) in plan.runs():
        rd = Plan.run_dir(p, g, n, seed, t)
        if plan.run_sized(n):  # one job for the whole run: all its cells
            add("run", f"benchmarks/{rd}/run.tsv", p, g, n, seed, t)
            continue
        if plan.refine:  # one ebcs-synthesize job per cell, then its summary
            for dset in plan.sets_of(p, g):
                mode = plan.sets[dset].mode
                add("refined", f"benchmarks/{rd}/refined/{dset}.tsv", p, g, n, seed, t, "",
                    mode, dset)
                add("summary", f"benchmarks/{Plan.cell_dir(p, g, dset, n, seed, t)}/summary.tsv",
                    p, g, n, seed, t, "", mode, dset)
            continue
        add("sample", f"benchmarks/{rd}/sample.tsv", p, g, n, seed, t)
        add("triangulate", f"benchmarks/{rd}/triangulate.tsv", p, g, n, seed, t)
        done = set()
        for dset in plan.sets_of(p, g):
            ds = plan.sets[dset]
            for akey in plan.angle_keys(dset):
                if akey not in done:  # filtration and the persistence of its modes
                    add("direction", f"benchmarks/{rd}/dir/{akey}/direction.tsv", p, g, n,
                        seed, t, akey[1:], "+".join(plan.akey_modes(akey, p, g)))
                    done.add(akey)
            add("summary", f"benchmarks/{Plan.cell_dir(p, g, dset, n, seed, t)}/summary.tsv",
                p, g, n, seed, t, "", ds.mode, dset)
    return rows


def write_csv(path: str, columns, rows):
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(columns)
    for r in rows:
        w.writerow([text(r[c]) for c in columns])
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(buf.getvalue())
    os.replace(tmp, path)


def write_aggregate(plan: Plan, out_dir: str) -> list:
    """Writes aggregate.csv, aggregate.json, cages.csv, timings.csv and failures.csv (the
    failed cells; header only when none failed). A cell without summary.json is a failed
    one. Returns the failed cells' rows."""
    rows, cage_rows, failed = [], [], []
    records = None
    cells = sorted(plan.cells(), key=lambda c: (c[0], c[1], c[2], c[3], c[4], c[5]))
    for cell in cells:
        cdir = os.path.join(out_dir, Plan.cell_dir(*cell))
        try:
            with open(os.path.join(cdir, "summary.json")) as f:
                summary = json.load(f)
        except FileNotFoundError:
            if records is None:
                records = read_records(out_dir)
            row = failed_row(plan, cell, records.get(Plan.cell_dir(*cell)))
            rows.append(row)
            failed.append(row)
            continue
        row = cell_row(plan, cell, summary, out_dir)
        rows.append(row)
        with open(os.path.join(cdir, "cages.csv")) as f:
            for r in csv.DictReader(f):
                cage_rows.append({**{k: row[k] for k in CELL_KEYS}, **r})
    write_csv(os.path.join(out_dir, "aggregate.csv"), AGGREGATE_COLUMNS, rows)
    doc = {"name": plan.name, "columns": AGGREGATE_COLUMNS,
           "cells": [{k: (r[k] if not (isinstance(r[k], float) and r[k] != r[k]) else None)
                      for k in AGGREGATE_COLUMNS} for r in rows]}
    tmp = os.path.join(out_dir, "aggregate.json.tmp")
    with open(tmp, "w") as f:
        json.dump(doc, f, indent=2)
        f.write("\n")
    os.replace(tmp, os.path.join(out_dir, "aggregate.json"))
    cage_cols = CELL_KEYS + (list(cage_rows[0].keys())[len(CELL_KEYS):] if cage_rows else [
        "direction_rank", "angle_deg", "cage_rank", "x", "y", "theta_deg", "escape_energy",
        "paper_energy", "void_tetrahedra", "void_volume", "potential", "reachable"])
    write_csv(os.path.join(out_dir, "cages.csv"), cage_cols, cage_rows)
    write_csv(os.path.join(out_dir, "timings.csv"), TIMING_COLUMNS, timing_rows(plan, out_dir))
    write_csv(os.path.join(out_dir, "failures.csv"), FAILURE_COLUMNS, failed)
    return failed
