"""What a run folder of ebcs-synthesize holds, read for pictures: summary.json, the shapes
embedded in the stage files (re-centred part, gripper), each direction's cages file and, for
theta slices, the complex's weighted vertices."""
from __future__ import annotations

import glob
import json
import math
import os
import re

from .geometry import parse_wkt


class RunError(Exception):
    pass


def _text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


class Direction:
    def __init__(self, summary_entry, cages_file):
        self.angle_deg = float(summary_entry["angle_deg"])
        self.rank = summary_entry["rank"]
        self.cages = summary_entry["cages"]
        self.best = summary_entry["best"]
        self.cages_file = cages_file
        self._diagram = None

    def cage_rows(self):
        """Per listed cage (in rank order, as in summary.json), what the cages file adds:
        the pose's tetrahedron and the escape event (cages.h5 version 2)."""
        if not self.cages_file:
            return [{} for _ in self.cages]
        import h5py
        with h5py.File(self.cages_file, "r") as h:
            g = h["directions/0/cages"]
            tet = g["tetrahedron"][()] if "tetrahedron" in g else None
            ev = g["escape_event"][()] if "escape_event" in g else None
        n = len(self.cages)
        if tet is None or len(tet) != n:
            return [{} for _ in self.cages]
        return [{"tetrahedron": int(tet[i]),
                 "escape_event": int(ev[i]) if ev is not None else None} for i in range(n)]

    def diagram(self):
        """(birth, death, status) arrays of the pairs with birth != death, and the number of
        zero-persistence pairs (stored as a count, or counted from the rows)."""
        if self._diagram is None:
            import h5py
            import numpy as np
            if not self.cages_file:
                self._diagram = (np.zeros(0), np.zeros(0), np.zeros(0, dtype=np.uint8), 0)
                return self._diagram
            with h5py.File(self.cages_file, "r") as h:
                g = h["directions/0/diagram"]
                birth, death = g["birth"][()], g["death"][()]
                status = g["status"][()]
                zero = int(g.attrs.get("zero_persistence_pairs", 0))
                # Older layout: zero-persistence pairs as rows (status 1).
                keep = status != 1
                zero += int((~keep).sum())
                self._diagram = (birth[keep], death[keep], status[keep], zero)
        return self._diagram


class Run:
    def __init__(self, folder):
        self.folder = folder
        path = os.path.join(folder, "summary.json")
        if not os.path.exists(path):
            raise RunError(f"{folder}: no summary.json (not an ebcs-synthesize run folder)")
        with open(path) as f:
            self.summary = json.load(f)
        self.params = self.summary["parameters"]
        self.mode = self.params.get("mode", "gravity")
        geometry_file = self._first(["complex.h5", "samples.h5"])
        import h5py
        with h5py.File(geometry_file, "r") as h:
            self.part = parse_wkt(_text(h["geometry/part_wkt"][()]))
            self.gripper = parse_wkt(_text(h["geometry/gripper_wkt"][()]))
        by_angle = {}
        for f in sorted(glob.glob(os.path.join(folder, "cages-*.h5")),
                        key=lambda p: int(re.findall(r"(\d+)", os.path.basename(p))[-1])):
            with h5py.File(f, "r") as h:
                by_angle.setdefault(float(h["directions/0"].attrs["angle_deg"]), f)
        self.directions = [Direction(d, by_angle.get(float(d["angle_deg"])))
                           for d in self.summary["directions"]]
        self._vertices = None

    def _first(self, names):
        for n in names:
            p = os.path.join(self.folder, n)
            if os.path.exists(p):
                return p
        raise RunError(f"{self.folder}: none of {', '.join(names)} (the stage files are needed "
                       "for pictures; rerun ebcs-synthesize into this folder)")

    def lifted_vertices(self):
        """(position N x 3 with z = s * theta, radius N, period) of the complex's vertices."""
        if self._vertices is None:
            import h5py
            path = self._first(["complex.h5"])
            with h5py.File(path, "r") as h:
                self._vertices = (h["vertices/position"][()], h["vertices/radius"][()],
                                  float(h.attrs["period"]), float(h.attrs["theta_scale"]))
        return self._vertices

    def complex_arrays(self):
        """The complex's simplices, for voids and passages (read once)."""
        if getattr(self, "_complex", None) is None:
            import h5py
            with h5py.File(self._first(["complex.h5"]), "r") as h:
                self._complex = {k: h[k][()] for k in (
                    "tetrahedra/vertices", "tetrahedra/shift", "tetrahedra/triangles",
                    "triangles/vertices", "triangles/shift", "triangles/cofaces")}
        return self._complex

    def filtration_position(self, direction):
        """pos[dim][index]: where each simplex stands in the direction's filtration order
        (decreasing value), from the direction's filtration file; None if there is none."""
        import glob as _glob
        import h5py
        import numpy as np
        for f in sorted(_glob.glob(os.path.join(self.folder, "filtration-*.h5"))):
            with h5py.File(f, "r") as h:
                g = h["directions/0"]
                if float(g.attrs["angle_deg"]) != direction.angle_deg:
                    continue
                order = g["order"][()]
                sizes = [len(g[n]) for n in ("vertex_value", "edge_value", "triangle_value",
                                             "tetrahedron_value")]
            pos = [np.empty(n, dtype=np.int64) for n in sizes]
            dim, idx = order >> 40, order & ((1 << 40) - 1)
            at = np.arange(order.size, dtype=np.int64)
            for d in range(4):
                sel = dim == d
                pos[d][idx[sel]] = at[sel]
            return pos
        return None

    def has_complex(self):
        return os.path.exists(os.path.join(self.folder, "complex.h5"))


def energy_text(e):
    if e in ("inf", math.inf) or (isinstance(e, float) and math.isinf(e)):
        return "complete cage"
    return f"escape energy {float(e):.4g}"
