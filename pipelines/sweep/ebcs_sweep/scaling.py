"""The table behind the paper's Fig. 7 from a scaling sweep (configs/sweeps/scaling.yaml).

Reads OUT/aggregate.csv and OUT/timings.csv of a finished sweep and writes OUT/scaling.csv,
one row per (samples, threads): per-stage time (mean over parts and seeds, and its spread),
the peak memory of any stage job, and the escape energy of the best cage against s, as it is
and as a ratio to the value at the largest s of the same part, seed and thread count (mean
and spread over the cells where both are finite), and OUT/scaling-parts.csv, the escape
energy per part (build_part_table: one row per part, gripper, samples and threads, over the
seeds). Prints the first as a Markdown table.

Usage: /usr/bin/python3 scripts/sweep-scaling-table.py OUT (a thin front end of this module;
ebcs-render draws the same table as Fig. 7's plots in the sweep's report).
"""
import csv
import math
import os
import statistics
import sys
from collections import defaultdict

# A direction job is the filtration and the persistence of one direction (in one process).
STAGES = ["sample", "triangulate", "direction", "summary"]
# A refined sweep (options.refine >= 1) runs one `refined` job per cell in place of the first
# three.
REFINED_STAGES = ["refined", "summary"]
# A sweep of run jobs (job_size auto or run) times each run as a whole: one `run` job per
# (part, gripper, samples, seed, threads); configs/sweeps/scaling.yaml asks for stage jobs.
RUN_STAGES = ["run"]
ALL_STAGES = STAGES[:-1] + REFINED_STAGES + RUN_STAGES  # the columns of scaling.csv


def stages_in(rows):
    """The stages a table's rows have times for: STAGES, REFINED_STAGES for a refined sweep,
    RUN_STAGES for a sweep of run jobs."""
    if rows and all(r.get("sample_s") is None for r in rows):
        if any(r.get("refined_s") is not None for r in rows):
            return REFINED_STAGES
        if any(r.get("run_s") is not None for r in rows):
            return RUN_STAGES
    return STAGES


def mean_spread(values):
    values = [v for v in values if v is not None and math.isfinite(v)]
    if not values:
        return None, None
    return statistics.fmean(values), (statistics.pstdev(values) if len(values) > 1 else 0.0)


def number(text):
    if text in ("", None):
        return None
    return math.inf if text == "inf" else float(text)


def build_table(out):
    with open(os.path.join(out, "aggregate.csv")) as f:
        cells = list(csv.DictReader(f))
    with open(os.path.join(out, "timings.csv")) as f:
        timings = list(csv.DictReader(f))

    # Seconds per (samples, threads, stage): each cell's stage time summed over its jobs.
    per_cell = defaultdict(float)
    rss = defaultdict(float)
    for t in timings:
        key = (int(t["samples"]), int(t["threads"]), t["stage"], t["part"], t["gripper"], t["seed"])
        per_cell[key] += float(t["seconds"] or 0)
        if t["max_rss_mb"]:
            k = (int(t["samples"]), int(t["threads"]))
            rss[k] = max(rss[k], float(t["max_rss_mb"]))
    stage_times = defaultdict(list)
    for (s, th, stage, *_), sec in per_cell.items():
        stage_times[(s, th, stage)].append(sec)

    energy = {}
    for c in cells:
        energy[(c["part"], c["gripper"], c["seed"], int(c["threads"]), int(c["samples"]))] = \
            number(c["best_escape_energy"])
    largest = max(int(c["samples"]) for c in cells)

    groups = sorted({(int(c["samples"]), int(c["threads"])) for c in cells})
    rows = []
    for s, th in groups:
        row = {"samples": s, "threads": th}
        total = 0.0
        for stage in ALL_STAGES:
            m, sd = mean_spread(stage_times.get((s, th, stage), []))
            row[f"{stage}_s"], row[f"{stage}_s_sd"] = m, sd
            total += m or 0.0
        row["total_s"] = total
        row["peak_rss_mb"] = rss.get((s, th))
        es, ratios = [], []
        for (p, g, seed, t2, s2), e in energy.items():
            if t2 != th or s2 != s:
                continue
            es.append(e)
            ref = energy.get((p, g, seed, th, largest))
            if e is not None and ref is not None and math.isfinite(e) and math.isfinite(ref) and ref > 0:
                ratios.append(e / ref)
        row["energy_mean"], row["energy_sd"] = mean_spread(es)
        row["ratio_to_largest_mean"], row["ratio_to_largest_sd"] = mean_spread(ratios)
        row["cells_with_cage"] = sum(1 for e in es if e is not None)
        row["cells"] = len(es)
        rows.append(row)
    return rows


def min_max(values):
    values = [v for v in values if v is not None and math.isfinite(v)]
    return (min(values), max(values)) if values else (None, None)


def build_part_table(out):
    """Fig. 7's escape energy per part (not averaged across parts): one row per (part,
    gripper, direction set, samples, threads), over its seeds: the best cage's escape energy
    (mean, sd, min and max of the finite ones), its ratio to the value at the largest s of the
    same part, gripper, direction set, seed and thread count (the same over the seeds where
    both are finite), and how many seeds found a cage and a complete cage."""
    with open(os.path.join(out, "aggregate.csv")) as f:
        cells = list(csv.DictReader(f))
    if not cells:
        return []
    largest = max(int(c["samples"]) for c in cells)
    energy, seeds = {}, defaultdict(list)
    for c in cells:
        k = (c["part"], c["gripper"], c.get("direction_set", ""), int(c["samples"]),
             int(c["threads"]))
        energy[k + (c["seed"],)] = number(c.get("best_escape_energy"))
        seeds[k].append(c["seed"])
    rows = []
    for k in sorted(seeds, key=lambda k: (k[0], k[1], k[2], k[4], k[3])):
        part, gripper, dset, s, th = k
        es = [energy[k + (seed,)] for seed in seeds[k]]
        ratios = []
        for seed, e in zip(seeds[k], es):
            ref = energy.get((part, gripper, dset, largest, th, seed))
            if e is not None and ref is not None and math.isfinite(e) and math.isfinite(ref) and ref > 0:
                ratios.append(e / ref)
        row = {"part": part, "gripper": gripper, "direction_set": dset, "samples": s, "threads": th,
               "seeds": len(es), "cells_with_cage": sum(1 for e in es if e is not None),
               "complete_cages": sum(1 for e in es if e is not None and math.isinf(e))}
        row["energy_mean"], row["energy_sd"] = mean_spread(es)
        row["energy_min"], row["energy_max"] = min_max(es)
        row["ratio_to_largest_mean"], row["ratio_to_largest_sd"] = mean_spread(ratios)
        row["ratio_to_largest_min"], row["ratio_to_largest_max"] = min_max(ratios)
        rows.append(row)
    return rows


def write_csv(path, rows):
    if not rows:
        return
    cols = list(rows[0].keys())
    with open(path, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(cols)
        for r in rows:
            w.writerow([fmt(r[c], 6) for c in cols])


def fmt(v, digits=3):
    if v is None:
        return ""
    if isinstance(v, (int, str)):
        return str(v)
    return f"{v:.{digits}g}"


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = sys.argv[1]
    rows = build_table(out)
    if not rows:
        sys.exit(f"{out}: no cells in aggregate.csv")
    write_csv(os.path.join(out, "scaling.csv"), rows)
    write_csv(os.path.join(out, "scaling-parts.csv"), build_part_table(out))
    shown = ["samples", "threads"] + [f"{s}_s" for s in stages_in(rows)] + \
        ["total_s", "peak_rss_mb", "energy_mean", "ratio_to_largest_mean", "ratio_to_largest_sd",
         "cells_with_cage"]
    print("| " + " | ".join(shown) + " |")
    print("|" + "---|" * len(shown))
    for r in rows:
        print("| " + " | ".join(fmt(r[c]) for c in shown) + " |")
    print(f"\nwritten: {os.path.join(out, 'scaling.csv')} and scaling-parts.csv (per part)")


if __name__ == "__main__":
    main()
