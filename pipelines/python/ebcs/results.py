"""What a synthesis returns: the ranked directions and their cages (the cages.csv fields as
attributes), the summary as a dict equal to summary.json, and the run folder."""
from __future__ import annotations

import csv
import io
import json
import math
from dataclasses import dataclass, field, fields

import numpy as np

from . import _ebcs

# The columns of cages.csv, in its order (docs/formats.md), and their numpy types: the rank
# columns, then the cage's reported fields from the C++ field table (common/cages/cage_fields.h).
CAGE_FIELDS = (("direction_rank", "i8"), ("angle_deg", "f8"), ("cage_rank", "i8")) + \
    tuple(_ebcs.CAGE_COLUMNS)


@dataclass(frozen=True)
class Cage:
    """One ranked cage: a gripper-relative pose (x, y, theta_deg) of the part from which it
    cannot escape with less than ``escape_energy`` (a certified lower bound; inf: a complete
    cage) along its direction."""
    direction_rank: int
    angle_deg: float
    cage_rank: int
    x: float
    y: float
    theta_deg: float
    escape_energy: float
    paper_energy: float
    void_tetrahedra: int
    void_volume: float
    potential: float
    reachable: bool
    escape_level: float = math.nan
    escape_energy_upper: float | None = None  # after ebcs.verify: u+ (inf: no path found)

    @property
    def pose(self):
        return (self.x, self.y, math.radians(self.theta_deg))

    def as_dict(self) -> dict:
        return {f.name: getattr(self, f.name) for f in fields(self)}


@dataclass
class Direction:
    """One direction of a run: its angle, its rank among the run's directions (1 = best), its
    cages best first, and its persistence diagram (every H2 pair's birth, death and status,
    ebcs.PAIR_STATUS)."""
    angle_deg: float
    rank: int
    cages: list
    birth: np.ndarray
    death: np.ndarray
    status: np.ndarray
    zero_persistence_pairs: int = 0
    pruned_cages: int = 0
    best_pruned_energy: float = -math.inf

    @property
    def best(self):
        return self.cages[0] if self.cages else None


@dataclass
class Result:
    """A synthesis: ``directions`` best first, ``cages`` (every cage, as cages.csv lists them),
    ``best`` (the best cage or None), ``summary`` (summary.json as a dict), ``out`` (the run
    folder), ``warnings``. ``cages_array()`` is a numpy structured array and ``records()`` a list
    of dicts (``pandas.DataFrame(result.records())``). In a notebook it shows its best cage."""
    part: object
    gripper: object
    directions: list
    summary: dict
    csv: str
    out: str
    table: str
    warnings: list = field(default_factory=list)
    timings: dict = field(default_factory=dict)
    _folder: object = None  # the temporary folder of a run without out= (removed with it)

    @property
    def cages(self) -> list:
        return [c for d in self.directions for c in d.cages]

    @property
    def best(self):
        for d in self.directions:
            if d.cages:
                return d.cages[0]
        return None

    def records(self) -> list:
        return [c.as_dict() for c in self.cages]

    def cages_array(self) -> np.ndarray:
        rows = [tuple(getattr(c, name) for name, _ in CAGE_FIELDS) for c in self.cages]
        return np.array(rows, dtype=list(CAGE_FIELDS))

    def __repr__(self):
        b = self.best
        best = "no cage" if b is None else (
            f"best cage {_energy(b.escape_energy)} at ({b.x:.4g}, {b.y:.4g}, {b.theta_deg:.4g} deg)"
            f", direction {b.angle_deg:g}")
        return (f"<ebcs.Result {len(self.directions)} direction(s), {len(self.cages)} cage(s), "
                f"{best}; {self.out}>")

    def __str__(self):
        return self.table

    def plot(self, ax=None, cage=None, **style):
        """Draws the gripper and the part at a cage's pose (default: the best) with the force
        direction on a matplotlib axis (a new figure when ax is None); returns the axis."""
        from .plotting import plot_cage
        return plot_cage(self, ax=ax, cage=cage, **style)

    def _repr_svg_(self):
        from .plotting import cage_svg
        return cage_svg(self)


def _energy(e):
    return "inf (complete)" if math.isinf(e) else f"{e:.4g}"


def make_result(raw: dict, part, gripper, folder=None) -> Result:
    summary = json.loads(raw["summary_json"])
    rows = list(csv.DictReader(io.StringIO(raw["cages_csv"])))
    ranking = list(raw["ranking"])
    dirs = []
    k = 0
    for rank, index in enumerate(ranking, start=1):
        d = raw["directions"][index]
        cages = []
        for c in d["cages"]:
            row = rows[k]
            k += 1
            # The CSV's text is what the CLI prints; the C++ doubles behind it are exact.
            cages.append(Cage(direction_rank=int(row["direction_rank"]),
                              angle_deg=float(d["angle_deg"]), cage_rank=int(row["cage_rank"]),
                              escape_level=c["escape_level"],
                              **{name: c[name] for name, _ in _ebcs.CAGE_COLUMNS}))
        dirs.append(Direction(angle_deg=d["angle_deg"], rank=rank, cages=cages,
                              birth=d["birth"], death=d["death"], status=d["status"],
                              zero_persistence_pairs=d["zero_persistence_pairs"],
                              pruned_cages=d["pruned_cages"],
                              best_pruned_energy=d["best_pruned_energy"]))
    return Result(part=part, gripper=gripper, directions=dirs, summary=summary,
                  csv=raw["cages_csv"], out=raw["out_dir"], table=raw["table"],
                  warnings=list(raw["warnings"]), timings=dict(raw["timings"]), _folder=folder)
