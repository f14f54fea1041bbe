#!/usr/bin/python3
"""A shapely part in a generated gripper: the best energy-bounded cage, printed and saved as a
picture. Run from the repository root after building (or with the package installed):

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python_cage.py [samples] [out.png]
"""
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
from shapely.geometry import Polygon

import ebcs

samples = int(sys.argv[1]) if len(sys.argv) > 1 else 50000
picture = sys.argv[2] if len(sys.argv) > 2 else "python_cage.png"

# A T-shaped part (units: any; the defaults follow the part's size) between two jaws.
part = Polygon([(-6, 4), (-6, 2), (-1, 2), (-1, -5), (1, -5), (1, 2), (6, 2), (6, 4)])
gripper = ebcs.grippers.parallel_jaw(jaw_width=3, jaw_height=12, opening=10)

result = ebcs.synthesize(part, gripper, samples=samples, seed=1)
best = result.best
if best is None:
    print("no cage found:", "; ".join(result.warnings))
else:
    energy = "inf (a complete cage)" if best.escape_energy == float("inf") else f"{best.escape_energy:.4g}"
    print(f"best cage: x {best.x:.4g}, y {best.y:.4g}, theta {best.theta_deg:.4g} deg, "
          f"escape energy >= {energy}")
fig, ax = plt.subplots(figsize=(5, 5))
result.plot(ax=ax)
fig.savefig(picture, dpi=100)
print(f"picture: {picture}")
