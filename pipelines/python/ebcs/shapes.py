"""Parts and grippers: ebcs.Shape from WKT text, a shape file, numpy arrays or anything with
``__geo_interface__`` (shapely's Polygon and MultiPolygon), validated exactly as the executables
validate their input files, with the same messages (a bad shape raises ebcs.InputError, a
ValueError)."""
from __future__ import annotations

import os
import re

import numpy as np

from . import _ebcs

_WKT_START = re.compile(r"\s*(MULTI)?POLYGON\b", re.IGNORECASE)


class Shape:
    """A validated polygonal shape: one or more polygons with holes, outer rings
    counter-clockwise and holes clockwise (as ebcs orients them).

    Build one with ``Shape.from_wkt(text)``, ``Shape.from_file(path)``,
    ``Shape.from_arrays(exterior, holes)``, ``Shape.from_geo(obj)`` or ``ebcs.shape(anything)``.
    Two shapes with the same vertices are equal whatever they were made from: ``wkt`` is the
    canonical text a run embeds and ``sha256`` its hash (the input file hash of a run made
    from this shape)."""

    __slots__ = ("_data", "source", "path")

    def __init__(self, data, source: str, path: str | None = None):
        self._data = data
        self.source = source  # how the shape was given, for messages
        self.path = path      # the file it was read from (used as is by a run), or None

    @classmethod
    def from_wkt(cls, text: str, source: str = "WKT text") -> "Shape":
        return cls(_ebcs.parse_wkt(text, source), source)

    @classmethod
    def from_file(cls, path, kind: str = "shape file") -> "Shape":
        path = os.fspath(path)
        return cls(_ebcs.read_shape_file(path, kind), path, path)

    @classmethod
    def from_arrays(cls, exterior, holes=(), source: str = "numpy arrays") -> "Shape":
        """One polygon: `exterior` an (n, 2) array of vertices (closed or not), `holes` a list
        of such arrays."""
        return cls.from_polygons([(exterior, list(holes))], source)

    @classmethod
    def from_polygons(cls, polygons, source: str = "numpy arrays") -> "Shape":
        """Several polygons: [(exterior, [hole, ...]), ...]."""
        rings = [(np.asarray(ext, dtype=float), [np.asarray(h, dtype=float) for h in holes])
                 for ext, holes in polygons]
        return cls(_ebcs.shape_from_rings(rings, source), source)

    @classmethod
    def from_geo(cls, obj, source: str | None = None) -> "Shape":
        """Anything with ``__geo_interface__`` (GeoJSON-like): a Polygon or MultiPolygon."""
        geo = obj.__geo_interface__ if hasattr(obj, "__geo_interface__") else obj
        kind = geo.get("type") if isinstance(geo, dict) else None
        source = source or f"{type(obj).__name__} ({kind})"
        if kind == "Polygon":
            polys = [geo["coordinates"]]
        elif kind == "MultiPolygon":
            polys = list(geo["coordinates"])
        else:
            raise _ebcs.InputError(f"{source}: a part or gripper must be a Polygon or "
                                   f"MultiPolygon, not {kind!r}")
        rings = []
        for p in polys:
            if len(p) == 0:
                raise _ebcs.InputError(f"{source}: a polygon without an exterior ring")
            rings.append((p[0], list(p[1:])))
        return cls.from_polygons(rings, source)

    # --- what a shape is --------------------------------------------------------------------
    @property
    def wkt(self) -> str:
        """Canonical WKT (17 significant digits: reading it back gives the same doubles)."""
        return self._data.wkt

    @property
    def sha256(self) -> str:
        """SHA-256 of ``wkt``: equal shapes have equal hashes."""
        return self._data.sha256

    @property
    def polygons(self) -> list:
        """[(exterior (n, 2) array, [hole arrays]), ...], rings not closed."""
        return self._data.polygons

    @property
    def bounds(self) -> tuple:
        pts = np.vstack([ext for ext, _ in self.polygons])
        return (float(pts[:, 0].min()), float(pts[:, 1].min()),
                float(pts[:, 0].max()), float(pts[:, 1].max()))

    @property
    def __geo_interface__(self) -> dict:
        def ring(r):
            return tuple(map(tuple, np.vstack([r, r[:1]])))
        polys = [tuple([ring(ext)] + [ring(h) for h in holes]) for ext, holes in self.polygons]
        if len(polys) == 1:
            return {"type": "Polygon", "coordinates": polys[0]}
        return {"type": "MultiPolygon", "coordinates": tuple(polys)}

    def __eq__(self, other):
        return isinstance(other, Shape) and self.wkt == other.wkt

    def __hash__(self):
        return hash(self.wkt)

    def __repr__(self):
        n = len(self.polygons)
        return f"<ebcs.Shape {n} polygon{'s' if n != 1 else ''} from {self.source}>"


def shape(obj, kind: str = "shape file") -> Shape:
    """Any accepted form as a Shape: a Shape, WKT text, a path (str or os.PathLike) to a .wkt
    or mesh file, an (n, 2) array (one polygon without holes), a tuple (exterior, holes), or
    an object with ``__geo_interface__``."""
    if isinstance(obj, Shape):
        return obj
    if isinstance(obj, os.PathLike):
        return Shape.from_file(obj, kind)
    if isinstance(obj, str):
        if _WKT_START.match(obj):
            return Shape.from_wkt(obj)
        return Shape.from_file(obj, kind)
    if hasattr(obj, "__geo_interface__") or (isinstance(obj, dict) and "type" in obj):
        return Shape.from_geo(obj)
    if isinstance(obj, tuple) and len(obj) == 2 and not np.isscalar(obj[0]) and \
            np.asarray(obj[0], dtype=float).ndim == 2:
        return Shape.from_arrays(obj[0], obj[1])
    arr = np.asarray(obj, dtype=float)
    if arr.ndim == 2:
        return Shape.from_arrays(arr)
    raise TypeError(f"cannot make a shape of a {type(obj).__name__}: give WKT text, a file, "
                    "an (n, 2) array, (exterior, holes) or a shapely geometry")
