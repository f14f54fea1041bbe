#!/usr/bin/python3
# Snakemake --cluster-status for Slurm without accounting: prints running, success or
# failed for one job id. squeue knows live jobs; scontrol keeps ended ones for MinJobAge
# seconds; sacct answers where accounting exists. A job no tool knows any more is failed
# (Snakemake then reruns it or reports it; it never counts as success by accident).
import os
import shutil
import subprocess
import sys

# Where a failed job's Slurm state goes (ebcs_sweep/failures.py reads it: TIMEOUT, CANCELLED,
# NODE_FAIL, OUT_OF_MEMORY make a failed cell's status precise). Snakemake runs this script
# in the sweep's folder.
FAILED_LOG = os.path.join("logs", "slurm", "failed-jobs.tsv")

RUNNING = {"PENDING", "RUNNING", "CONFIGURING", "COMPLETING", "SUSPENDED", "REQUEUED",
           "RESIZING", "STAGE_OUT", "SIGNALING"}


def run(cmd):
    try:
        return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                              text=True, timeout=30).stdout
    except (OSError, subprocess.TimeoutExpired):
        return ""


def state_of(job):
    st = run(["squeue", "-h", "-j", job, "-o", "%T"]).strip().split("\n")[0].strip()
    if st:
        return st
    out = run(["scontrol", "show", "job", job])
    for word in out.split():
        if word.startswith("JobState="):
            return word.split("=", 1)[1]
    if shutil.which("sacct"):
        out = run(["sacct", "-n", "-X", "-P", "-j", job, "-o", "State"]).strip()
        if out:
            return out.split("\n")[0].split()[0]
    return ""


def main():
    job = sys.argv[1].split(";")[0]  # --parsable may append ";cluster"
    st = state_of(job)
    if st in RUNNING:
        print("running")
    elif st == "COMPLETED":
        print("success")
    else:
        print("failed")
        try:
            with open(FAILED_LOG, "a") as f:
                f.write(f"{job}\t{st or 'UNKNOWN'}\n")
        except OSError:
            pass


if __name__ == "__main__":
    main()
