"""The parametric grippers of ebcs-gripper, as ebcs.Shape: the same polygons it writes."""
from __future__ import annotations

from . import _ebcs
from .shapes import Shape


def parallel_jaw(jaw_width: float, jaw_height: float, opening: float) -> Shape:
    """Two rectangular jaws, each jaw_width (x) by jaw_height (y), centred on y = 0, their inner
    faces at x = -opening/2 and +opening/2 (ebcs-gripper parallel-jaw)."""
    return Shape(_ebcs.parallel_jaw(jaw_width, jaw_height, opening), "parallel_jaw")


def disc_fingers(radius: float, centres=None, *, ring: int | None = None,
                 ring_radius: float | None = None, phase: float = 0.0,
                 segments: int = _ebcs.DEFAULT_DISC_SEGMENTS) -> Shape:
    """Disc fingers of `radius` (inscribed regular polygons, a subset of the true discs) at
    `centres` [(x, y), ...], or `ring` of them evenly on a circle of `ring_radius`, the first
    at `phase` degrees (ebcs-gripper discs)."""
    if (centres is None) == (ring is None):
        raise _ebcs.UsageError("give either centres or ring (with ring_radius)")
    if ring is not None:
        if ring_radius is None:
            raise _ebcs.UsageError("ring needs ring_radius")
        centres = _ebcs.ring_centres(ring, ring_radius, phase)
    return Shape(_ebcs.disc_fingers(radius, [tuple(map(float, c)) for c in centres], segments),
                 "disc_fingers")
