"""What a run folder of ebcs-synthesize holds, read for pictures: summary.json, the shapes
embedded in the stage files (re-centred part, gripper), each direction's cages file and, for
theta slices, the complex's weighted vertices. Every stage file is read by the C++ readers of
the Python package (ebcs.read_cages, ...), which check its format, version, checksums and
completeness: a damaged or unfinished file is a RunError naming it, never half-drawn."""
from __future__ import annotations

import glob
import json
import math
import os
import re

import ebcs

from .geometry import parse_wkt


class RunError(Exception):
    pass


class Direction:
    def __init__(self, summary_entry, cages_file):
        self.angle_deg = float(summary_entry["angle_deg"])
        self.rank = summary_entry["rank"]
        self.cages = summary_entry["cages"]
        self.best = summary_entry["best"]
        self.cages_file = cages_file
        self._diagram = None
        self._file = None

    def _cages(self):
        if self._file is None:
            self._file = _read(ebcs.read_cages, self.cages_file)["directions"][0]
        return self._file

    def cage_rows(self):
        """Per listed cage (in rank order, as in summary.json), what the cages file adds:
        the pose's tetrahedron and the escape event."""
        if not self.cages_file:
            return [{} for _ in self.cages]
        rows = self._cages()["cages"]
        if len(rows) != len(self.cages):
            return [{} for _ in self.cages]
        return [{"tetrahedron": int(r["tetrahedron"]), "escape_event": int(r["escape_event"])}
                for r in rows]

    def diagram(self):
        """(birth, death, status) arrays of the pairs with birth != death, and the number of
        zero-persistence pairs (stored as a count)."""
        if self._diagram is None:
            import numpy as np
            if not self.cages_file:
                self._diagram = (np.zeros(0), np.zeros(0), np.zeros(0, dtype=np.uint8), 0)
                return self._diagram
            d = self._cages()
            self._diagram = (d["birth"], d["death"], d["status"], int(d["zero_persistence_pairs"]))
        return self._diagram


def _read(reader, path):
    try:
        return reader(path)
    except ebcs.InputError as e:
        raise RunError(str(e)) from None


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
        self._complex = None
        if self.has_complex():
            g = self._complex_file()["geometry"]
        else:
            g = _read(ebcs.read_samples, self._first(["complex.h5", "samples.h5"]))["geometry"]
        self.part = parse_wkt(g["part_wkt"])
        self.gripper = parse_wkt(g["gripper_wkt"])
        by_angle = {}
        for f in sorted(glob.glob(os.path.join(folder, "cages-*.h5")),
                        key=lambda p: int(re.findall(r"(\d+)", os.path.basename(p))[-1])):
            by_angle.setdefault(float(_read(ebcs.read_cages, f)["directions"][0]["angle_deg"]), f)
        self.directions = [Direction(d, by_angle.get(float(d["angle_deg"])))
                           for d in self.summary["directions"]]

    def _first(self, names):
        for n in names:
            p = os.path.join(self.folder, n)
            if os.path.exists(p):
                return p
        raise RunError(f"{self.folder}: none of {', '.join(names)} (the stage files are needed "
                       "for pictures; rerun ebcs-synthesize into this folder)")

    def _complex_file(self):
        if self._complex is None:
            self._complex = _read(ebcs.read_complex, self._first(["complex.h5"]))
        return self._complex

    def lifted_vertices(self):
        """(position N x 3 with z = s * theta, radius N, period, theta scale) of the complex's
        vertices."""
        c = self._complex_file()
        return c["vertex_position"], c["vertex_radius"], float(c["period"]), float(c["theta_scale"])

    def complex_arrays(self):
        """The complex's simplices, for voids and passages (read once)."""
        c = self._complex_file()
        return {"tetrahedra/vertices": c["tetrahedra"], "tetrahedra/shift": c["tetrahedron_shift"],
                "tetrahedra/triangles": c["tetrahedron_triangles"],
                "triangles/vertices": c["triangles"], "triangles/shift": c["triangle_shift"],
                "triangles/cofaces": c["triangle_cofaces"]}

    def filtration_position(self, direction):
        """pos[dim][index]: where each simplex stands in the direction's filtration order
        (decreasing value), from the direction's filtration file; None if there is none."""
        import numpy as np
        for f in sorted(glob.glob(os.path.join(self.folder, "filtration-*.h5"))):
            d = _read(ebcs.read_filtration, f)["directions"][0]
            if float(d["angle_deg"]) != direction.angle_deg:
                continue
            order = d["order"]
            sizes = [len(v) for v in d["value"]]
            pos = [np.empty(n, dtype=np.int64) for n in sizes]
            dim, idx = order >> 40, order & ((1 << 40) - 1)
            at = np.arange(order.size, dtype=np.int64)
            for k in range(4):
                sel = dim == k
                pos[k][idx[sel]] = at[sel]
            return pos
        return None

    def has_complex(self):
        return os.path.exists(os.path.join(self.folder, "complex.h5"))


def energy_text(e):
    if e in ("inf", math.inf) or (isinstance(e, float) and math.isinf(e)):
        return "complete cage"
    return f"escape energy {float(e):.4g}"
