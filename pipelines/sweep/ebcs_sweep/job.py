"""One job of the sweep under the failure guard (failures.py): runs the command with its
output in the job's log and, if it fails, records which cells it leaves without a result.

    python -m ebcs_sweep.job --record failures/<job>.json --log LOG [--cell DIR ...] -- CMD...
"""
from __future__ import annotations

import argparse
import os
import sys

from .failures import guarded_run


def main(argv=None):
    ap = argparse.ArgumentParser(description="Run one sweep job, recording a failure")
    ap.add_argument("--record", required=True)
    ap.add_argument("--log", required=True)
    ap.add_argument("--cell", action="append", default=[])
    ap.add_argument("cmd", nargs=argparse.REMAINDER)
    a = ap.parse_args(argv)
    cmd = a.cmd[1:] if a.cmd[:1] == ["--"] else a.cmd
    if not cmd:
        ap.error("no command")
    os.makedirs(os.path.dirname(a.log) or ".", exist_ok=True)
    with open(a.log, "w") as log:
        return guarded_run(cmd, a.record, a.cell, a.log, stdout=log)


if __name__ == "__main__":
    sys.exit(main())
