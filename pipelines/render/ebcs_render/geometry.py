"""Polygons for pictures: WKT as ebcs writes it (POLYGON / MULTIPOLYGON, holes allowed) and
the pose convention of docs/formats.md: a part point p goes to R(theta) p + (x, y), in the
frame of the re-centred part stored in the stage files (origin at the rotation centre)."""
from __future__ import annotations

import math
import re

_NUM = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"


def parse_wkt(text: str):
    """A list of polygons, each a list of rings (outer first), each a list of (x, y)."""
    t = text.strip()
    kind = t.split("(", 1)[0].strip().upper()
    if kind not in ("POLYGON", "MULTIPOLYGON"):
        raise ValueError(f"not a POLYGON or MULTIPOLYGON: {t[:40]!r}")
    body = t[len(kind):].strip()
    polygons, depth, ring_start, rings = [], 0, None, []
    level_ring = 2 if kind == "POLYGON" else 3
    for i, ch in enumerate(body):
        if ch == "(":
            depth += 1
            if depth == level_ring:
                ring_start = i + 1
        elif ch == ")":
            if depth == level_ring:
                nums = [float(v) for v in re.findall(_NUM, body[ring_start:i])]
                rings.append(list(zip(nums[0::2], nums[1::2])))
            if depth == level_ring - 1:
                polygons.append(rings)
                rings = []
            depth -= 1
    return polygons


def place(polygons, pose):
    """The polygons moved by pose (x, y, theta): p -> R(theta) p + (x, y)."""
    x, y, th = pose
    c, s = math.cos(th), math.sin(th)
    return [[[(c * px - s * py + x, s * px + c * py + y) for (px, py) in ring] for ring in poly]
            for poly in polygons]


def bounds(polygons):
    xs = [p[0] for poly in polygons for ring in poly for p in ring]
    ys = [p[1] for poly in polygons for ring in poly for p in ring]
    return min(xs), min(ys), max(xs), max(ys)


def union_bounds(*boxes):
    return (min(b[0] for b in boxes), min(b[1] for b in boxes),
            max(b[2] for b in boxes), max(b[3] for b in boxes))


def point_in_polygons(point, polygons) -> bool:
    """Even-odd rule over every ring (holes subtract), so a point in a hole is outside."""
    px, py = point
    inside = False
    for poly in polygons:
        for ring in poly:
            n = len(ring)
            for i in range(n):
                (x1, y1), (x2, y2) = ring[i], ring[(i + 1) % n]
                if (y1 > py) != (y2 > py):
                    if px < x1 + (py - y1) * (x2 - x1) / (y2 - y1):
                        inside = not inside
    return inside
