"""The pictures of a run: a cage, a persistence diagram, a theta slice of the configuration
space. Each is one self-contained SVG string."""
from __future__ import annotations

import math

import ebcs

from . import figures
from .geometry import bounds, place, union_bounds
from .run import energy_text
from .svg import Svg

# How the pictures name and label each pair status of a cages file. The codes and the C++
# names are the library's (ebcs.PAIR_STATUS, common/cages/cages.h); a status the C++ adds
# without a look here fails at import (and the Python tests), never drawn as another.
_STATUS_LOOK = {
    "cage": ("cage", "kept cage"),
    "no-free-candidate": ("nofree", "no collision-free pose"),
    "below-min-energy": ("below", "below u_t"),
    "unreachable": ("blocked", "unreachable"),
    "duplicate-pose": ("dup", "duplicate pose"),
    "same-escape": ("same", "same escape as a listed cage"),
}
# Zero-persistence pairs are only counted in cages files, never rows (docs/formats.md).
STATUS = {code: (_STATUS_LOOK[name][0], "diag-" + _STATUS_LOOK[name][0], _STATUS_LOOK[name][1])
          for code, name in sorted(ebcs.PAIR_STATUS.items()) if name != "zero-persistence"}


def pose_of(cage):
    return (float(cage["x"]), float(cage["y"]), math.radians(float(cage["theta_deg"])))


def _arrow(svg, start, direction_deg, length, label, kind):
    a = math.radians(direction_deg)
    end = (start[0] + length * math.cos(a), start[1] + length * math.sin(a))
    svg.line(start, end, "force", ident="force-arrow", data_direction_deg=f"{direction_deg:.6g}",
             data_kind=kind)
    # Arrow head: a small triangle at the end, in world coordinates.
    h = 0.22 * length
    left = (end[0] - h * math.cos(a - 0.4), end[1] - h * math.sin(a - 0.4))
    right = (end[0] - h * math.cos(a + 0.4), end[1] - h * math.sin(a + 0.4))
    svg.polygons([[[end, left, right]]], "force-head")
    sx, sy = svg.to_screen(start)
    svg.text(sx, sy + 14 if math.sin(a) > 0 else sy - 6, label, "small")


def cage_svg(run, direction, cage, index):
    """The gripper, the part at the cage pose, the force (gravity) or push arrow, the escape
    energy and reachability; for pushing, the corridor along which the part arrives."""
    pose = pose_of(cage)
    part = place(run.part, pose)
    box = union_bounds(bounds(run.gripper), bounds(part))
    push = run.mode == "push"
    angle = direction.angle_deg
    d = (math.cos(math.radians(angle)), math.sin(math.radians(angle)))
    span = max(box[2] - box[0], box[3] - box[1])
    if push:
        # The corridor q + t d, t >= 0: the part comes from far along d to its pose.
        far = 0.6 * span
        box = union_bounds(box, bounds(place(run.part, (pose[0] + far * d[0], pose[1] + far * d[1], pose[2]))))
    svg = Svg(box, title=f"cage {index} at {angle:g} deg")
    if push:
        steps = 6
        for k in range(steps, 0, -1):
            t = far * k / steps
            svg.polygons(place(run.part, (pose[0] + t * d[0], pose[1] + t * d[1], pose[2])), "corridor")
        svg.line((pose[0], pose[1]), (pose[0] + far * d[0], pose[1] + far * d[1]), "corridor",
                 ident="corridor-axis")
    svg.polygons(run.gripper, "gripper", ident="gripper")
    svg.polygons(part, "part", ident="part", data_pose=f"{pose[0]:.9g} {pose[1]:.9g} {pose[2]:.9g}")
    svg.marker((pose[0], pose[1]), "pose", ident="pose")
    length = 0.14 * span
    start = (svg.box[0] + 0.1 * (svg.box[2] - svg.box[0]), svg.box[3] - 0.2 * (svg.box[3] - svg.box[1]))
    if push:
        _arrow(svg, start, angle, length, f"push {angle:g}\u00b0", "push")
    else:
        _arrow(svg, start, angle + 180, length, "gravity", "gravity")
    reach = "reachable" if cage.get("reachable", True) else "NOT reachable"
    svg.text(6, 16, f"#{index}  {energy_text(cage['escape_energy'])}", "label")
    svg.text(6, 30, f"direction {angle:g}\u00b0, {reach}" if push else f"direction {angle:g}\u00b0",
             "small")
    return svg.render()


# How the diagram draws each status (by its STATUS name): colour, marker size (pt), drawing order
# (the numerous classes first, kept cages on top).
DIAGRAM_LOOK = {
    "nofree": ("#ef4444", 2.6, 1),
    "below": ("#9ca3af", 2.6, 2),
    "blocked": ("#f97316", 3.0, 3),
    "dup": ("#a855f7", 3.6, 4),
    "same": ("#0ea5e9", 3.6, 5),
    "cage": ("#16a34a", 6.0, 6),
}


@figures.styled
def diagram_svg(direction, u_t, max_points=1500):
    """H2 persistence diagram (matplotlib): each pair with birth != death as a dot at (death,
    birth), coloured by its status, so the pairs lie above the diagonal; births at +inf (inside
    A) sit in a marked band at the top; the line birth - death = u_t. Pairs of zero
    persistence are only counted. Returns (svg, counts per status code, zero-persistence
    pairs).

    In the SVG each status with pairs is a group <g id="diag-r<rank>-<name>"
    data-status="<name>" data-count="<pairs>" data-drawn="<dots>" data-infinite="<dots in the
    band>">, one <use> per dot; the band is <g id="diag-r<rank>-inf-band">, the diagonal and
    the u_t line <g id="diag-r<rank>-diagonal"> and <g id="diag-r<rank>-u_t">."""
    import numpy as np
    birth, death, status, zero = direction.diagram()
    tag = f"diag-r{direction.rank}"
    finite = np.concatenate([birth[np.isfinite(birth)], death[np.isfinite(death)]])
    lo, hi = figures.span(finite.tolist()) or (0.0, 1.0)
    has_inf = bool(np.isposinf(birth).any() or np.isposinf(death).any())
    # A fixed layout (inches): no layout pass, a cell's report is drawn in a sweep's jobs.
    w, h = 5.0, 6.6
    fig = figures.figure(w, h, layout=None)
    ax = fig.add_axes([0.72 / w, 1.95 / h, 4.1 / w, 4.3 / h])
    band_y = (figures.inf_band(ax, lo, hi, "+inf", gid=f"{tag}-inf-band") if has_inf else None)
    if band_y is None:
        ax.set_ylim(lo, hi)
    ax.set_xlim(lo, hi)
    figures.linear_axis(ax, "x", lo, hi)
    figures.linear_axis(ax, "y", lo, hi)
    ax.set_aspect("auto")
    ax.plot([lo, hi], [lo, hi], color="#6b7280", lw=0.8, gid=f"{tag}-diagonal", zorder=2)
    if u_t is not None and float(u_t) < hi - lo:
        ut = float(u_t)
        ax.plot([lo, hi - ut], [lo + ut, hi], color="#111827", lw=0.8, ls="--", zorder=2,
                gid=f"{tag}-u_t", label=f"birth \u2212 death = u_t = {ut:g}")

    def at(v, band):
        return np.where(np.isposinf(v), band if band is not None else hi,
                        np.where(np.isneginf(v), lo, v))
    xs = at(death, hi)
    ys = at(birth, band_y)
    counts, groups = {}, {}
    order = sorted(STATUS.items(), key=lambda kv: DIAGRAM_LOOK.get(kv[1][0], ("", 0, 0))[2])
    for code, (name, cls, label) in order:
        idx = np.flatnonzero(status == code)
        counts[code] = int(idx.size)
        if not idx.size:
            continue
        if idx.size > max_points and code != 0:
            # The most persistent pairs of a crowded class; the rest are only counted.
            pers = np.abs(np.where(np.isfinite(birth[idx]), birth[idx], hi + (hi - lo)) - death[idx])
            idx = np.sort(idx[np.argsort(-pers, kind="stable")[:max_points]])
        colour, size, z = DIAGRAM_LOOK.get(name, ("#6b7280", 3.0, 0))
        more = f" ({idx.size} most persistent drawn)" if idx.size < counts[code] else ""
        gid = f"{tag}-{name}"
        ax.plot(xs[idx], ys[idx], ls="none", marker="o", ms=size, mfc=colour,
                mec="#052e16" if code == 0 else "none", mew=0.5, zorder=3 + z, gid=gid,
                label=f"{label}: {counts[code]}{more}")
        groups[gid] = {"class": cls, "data-status": name, "data-count": counts[code],
                       "data-drawn": int(idx.size),
                       "data-infinite": int(np.isposinf(birth[idx]).sum())}
    ax.set_xlabel("death level (potential energy)")
    ax.set_ylabel("birth level (potential energy)")
    ax.set_title(f"H2 persistence diagram, direction {direction.angle_deg:g}\u00b0")
    handles, labels = ax.get_legend_handles_labels()
    # The zero-persistence pairs and u_t as legend lines without a mark.
    from matplotlib.lines import Line2D
    handles.append(Line2D([], [], ls="none"))
    labels.append(f"zero-persistence pairs (not drawn): {zero}")
    fig.legend(handles, labels, loc="upper left", bbox_to_anchor=(0.72 / w, 1.45 / h), ncol=1,
               frameon=False, fontsize=8, markerscale=1.4, handlelength=1.6, borderaxespad=0)
    svg = figures.svg_text(fig, title=f"H2 persistence diagram, direction {direction.angle_deg:g}",
                           groups=groups, attrs={"data-figure": "diagram",
                                                 "data-direction-deg": f"{direction.angle_deg:g}"})
    return svg, counts, zero


def void_tetrahedra(run, direction, cage_row):
    """The void of a cage as the tetrahedra of its pose's component of the complement just
    before that component joins the outside (the escape event), by a walk from the pose's
    tetrahedron across the triangles that are already in the complement then. Needs the
    complex and the direction's filtration file; returns (tetrahedra, escape triangle)."""
    event = cage_row.get("escape_event")
    tet0 = cage_row.get("tetrahedron")
    if event is None or tet0 is None or event < 0:
        return None, None
    pos = run.filtration_position(direction)
    if pos is None:
        return None, None
    cx = run.complex_arrays()
    tri_of_tet, cof = cx["tetrahedra/triangles"], cx["triangles/cofaces"]
    limit = pos[2][event]
    seen, stack = {int(tet0)}, [int(tet0)]
    while stack and len(seen) < 200000:
        t = stack.pop()
        for tri in tri_of_tet[t]:
            if pos[2][tri] <= limit:
                continue  # not yet in the complement at the escape event
            for u in cof[tri]:
                u = int(u)
                if u >= 0 and u not in seen and pos[3][u] > limit:
                    seen.add(u)
                    stack.append(u)
    return sorted(seen), int(event)


def _cross_sections(points, z0, period):
    """Cuts of simplices (k x m x 3 lifted corners) with the planes z = z0 + j * period:
    a list of polygons [(x, y), ...]."""
    import itertools
    out = []
    for corners in points:
        zs = corners[:, 2]
        for j in range(int((zs.min() - z0) // period), int((zs.max() - z0) // period) + 1):
            z = z0 + j * period
            if not (zs.min() <= z <= zs.max()):
                continue
            pts = []
            for a, b in itertools.combinations(range(len(corners)), 2):
                za, zb = zs[a], zs[b]
                if (za - z) * (zb - z) <= 0 and za != zb:
                    t = (z - za) / (zb - za)
                    pts.append(tuple(corners[a, :2] + t * (corners[b, :2] - corners[a, :2])))
            if len(pts) >= 3:
                cxm = sum(p[0] for p in pts) / len(pts)
                cym = sum(p[1] for p in pts) / len(pts)
                pts.sort(key=lambda p: math.atan2(p[1] - cym, p[0] - cxm))
                out.append(pts)
    return out


def _corners(run, vertices, shifts):
    import numpy as np
    pos, _, period, _ = run.lifted_vertices()
    c = pos[vertices].astype(float)
    c[..., 2] += shifts * period
    return c


def slice_svg(run, direction, cage, index, max_discs=20000, cage_row=None):
    """The configuration space cut at the cage's theta: the union of the sample balls (the
    collision the complex certifies), the free space around the pose, and the pose."""
    import numpy as np
    pos, radius, period, s = run.lifted_vertices()
    pose = pose_of(cage)
    z0 = s * pose[2]
    dz = np.abs(((pos[:, 2] - z0) + period / 2) % period - period / 2)
    sel = (radius > dz)
    rr = np.sqrt(np.maximum(radius[sel] ** 2 - dz[sel] ** 2, 0))
    xs, ys = pos[sel, 0], pos[sel, 1]
    box = union_bounds(bounds(run.gripper), bounds(place(run.part, pose)))
    inside = (xs + rr > box[0]) & (xs - rr < box[2]) & (ys + rr > box[1]) & (ys - rr < box[3])
    xs, ys, rr = xs[inside], ys[inside], rr[inside]
    if len(rr) > max_discs:  # the largest discs carry the picture
        keep = np.argsort(-rr, kind="stable")[:max_discs]
        xs, ys, rr = xs[keep], ys[keep], rr[keep]
    svg = Svg(box, title=f"theta slice through cage {index}", header_px=50)
    svg.circles(zip(xs.tolist(), ys.tolist(), rr.tolist()), "balls")
    note = ""
    tets, event = void_tetrahedra(run, direction, cage_row or {})
    if tets:
        cx = run.complex_arrays()
        cuts = _cross_sections(_corners(run, cx["tetrahedra/vertices"][tets],
                                        cx["tetrahedra/shift"][tets]), z0, period)
        svg.polygons([[c] for c in cuts], "void", ident="void", data_tetrahedra=len(tets))
        tri = _corners(run, cx["triangles/vertices"][[event]], cx["triangles/shift"][[event]])[0]
        cut = _cross_sections([tri], z0, period)
        zs = tri[:, 2] / s
        deg = sorted(math.degrees(z) % 360 for z in zs)
        if cut:
            svg.polygons([[c] for c in cut], "passage", ident="passage")
            note = "orange: the escape passage, cut at this theta"
        else:  # the passage is at another theta: its outline, projected
            svg.polygons([[[tuple(p[:2]) for p in tri]]], "passage", ident="passage",
                         fill_opacity=0.5)
            note = f"orange: the escape passage (at theta {deg[0]:.1f}-{deg[-1]:.1f}\u00b0, projected)"
    elif str(cage.get("escape_energy")) == "inf":
        note = "complete cage: no escape passage"
    svg.marker((pose[0], pose[1]), "pose", ident="pose")
    svg.text(6, 16, f"#{index}: configuration space at theta = {math.degrees(pose[2]):.2f}\u00b0 "
                    f"({energy_text(cage['escape_energy'])})", "label")
    svg.text(6, 30, f"grey: certified collision (union of {len(rr)} ball cuts); green: the void",
             "small")
    svg.text(6, 42, note, "small")
    return svg.render()
