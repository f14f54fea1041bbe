#!/usr/bin/python3
"""The table behind the paper's Fig. 7 from a finished scaling sweep: OUT/scaling.csv and a
Markdown table on stdout (pipelines/sweep/ebcs_sweep/scaling.py does the work).

Usage: /usr/bin/python3 scripts/sweep-scaling-table.py OUT
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "pipelines", "sweep"))
from ebcs_sweep.scaling import main  # noqa: E402

if __name__ == "__main__":
    main()
