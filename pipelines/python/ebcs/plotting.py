"""A result's picture with matplotlib: the gripper, the part at a cage's pose and the force
(gravity) or push direction; as an axis (Result.plot) or an SVG (a notebook's _repr_svg_)."""
from __future__ import annotations

import io
import math

import numpy as np

GRIPPER = {"facecolor": "#9ca3af", "edgecolor": "#374151"}
PART = {"facecolor": "#60a5fa", "edgecolor": "#1d4ed8", "alpha": 0.85}


def _placed(result, cage):
    """The part's polygons at the cage pose: rotated by theta about the rotation centre, then
    the rotation centre moved to (x, y)."""
    cx, cy = _rotation_center(result)
    a = math.radians(cage.theta_deg)
    rot = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
    out = []
    for ext, holes in result.part.polygons:
        rings = [ext] + list(holes)
        out.append([(np.asarray(r) - (cx, cy)) @ rot.T + (cage.x, cage.y) for r in rings])
    return out


def _rotation_center(result):
    # summary.json records the rotation centre the run used (in the part file's coordinates).
    x, y = result.summary["parameters"]["rotation_center"]
    return float(x), float(y)


def _patch(rings, **style):
    from matplotlib.patches import PathPatch
    from matplotlib.path import Path
    verts, codes = [], []
    for r in rings:
        r = np.asarray(r)
        verts += list(r) + [r[0]]
        codes += [Path.MOVETO] + [Path.LINETO] * (len(r) - 1) + [Path.CLOSEPOLY]
    return PathPatch(Path(np.array(verts), codes), **style)


def plot_cage(result, ax=None, cage=None, **style):
    import matplotlib.pyplot as plt
    if ax is None:
        _, ax = plt.subplots(figsize=(4.5, 4.5))
    cage = cage or result.best
    for ext, holes in result.gripper.polygons:
        ax.add_patch(_patch([ext] + list(holes), **GRIPPER, gid="gripper"))
    boxes = [np.vstack([ext for ext, _ in result.gripper.polygons])]
    title = "no cage"
    if cage is not None:
        for rings in _placed(result, cage):
            ax.add_patch(_patch(rings, **{**PART, **style}, gid="part"))
            boxes.append(np.vstack(rings))
        pts = np.vstack(boxes)
        span = float(max(np.ptp(pts[:, 0]), np.ptp(pts[:, 1])))
        a = math.radians(cage.angle_deg)
        # The arrow points where the part is driven: downhill (-d) under gravity and pushing.
        length = 0.18 * span
        from matplotlib.patches import FancyArrowPatch
        ax.add_patch(FancyArrowPatch((cage.x, cage.y), (cage.x - length * math.cos(a),
                                                         cage.y - length * math.sin(a)),
                                     arrowstyle="-|>", mutation_scale=12, color="#dc2626",
                                     lw=1.5, gid="force-arrow"))
        energy = "inf" if math.isinf(cage.escape_energy) else f"{cage.escape_energy:.4g}"
        title = (f"escape energy >= {energy}  (direction {cage.angle_deg:g} deg, "
                 f"theta {cage.theta_deg:.3g} deg)")
    pts = np.vstack(boxes)
    pad = 0.05 * float(max(np.ptp(pts[:, 0]), np.ptp(pts[:, 1])) or 1.0)
    ax.set_xlim(pts[:, 0].min() - pad, pts[:, 0].max() + pad)
    ax.set_ylim(pts[:, 1].min() - pad, pts[:, 1].max() + pad)
    ax.set_aspect("equal")
    ax.set_title(title, fontsize=9)
    return ax


def cage_svg(result) -> str:
    import matplotlib
    from matplotlib.figure import Figure
    fig = Figure(figsize=(4.5, 4.5))
    ax = fig.add_subplot()
    plot_cage(result, ax=ax)
    buf = io.StringIO()
    with matplotlib.rc_context({"svg.fonttype": "none", "svg.hashsalt": "ebcs"}):
        fig.savefig(buf, format="svg", bbox_inches="tight", metadata={"Date": None})
    return buf.getvalue()
