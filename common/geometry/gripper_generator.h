#pragma once
// Parametric grippers (what ebcs-gripper writes). Invalid parameters throw
// std::invalid_argument with a message naming the parameter.
#include <string>
#include <vector>

#include "common/geometry/shape.h"

namespace ebcs {

// Two axis-aligned rectangular jaws, each jaw_width wide (x) and jaw_height tall (y), centred
// on y = 0, with their inner faces at x = -opening/2 and x = +opening/2. Polygon 0 is the
// left jaw, polygon 1 the right one; both counter-clockwise.
Shape parallel_jaw(double jaw_width, double jaw_height, double opening);

// One regular `segments`-gon per centre approximating a disc finger of `radius`. The vertices
// lie ON the circle (the polygon is inscribed in the disc), so the polygon is a subset of the
// true finger: a pose that collides with the polygon also collides with the disc, and a
// penetration depth measured against the polygon never exceeds the true one. The polygon
// misses a sliver of at most radius * (1 - cos(pi / segments)) at each edge
// (0.12% of the radius for the default 64). Vertex k is at angle 360 k / segments degrees.
// Discs may overlap (the gripper is the union of its polygons).
constexpr int kDefaultDiscSegments = 64;
Shape disc_fingers(double radius, const std::vector<Vec2>& centres,
                   int segments = kDefaultDiscSegments);

// n points evenly spaced on a circle of ring_radius about the origin, the first at phase_deg
// degrees counter-clockwise from +x.
std::vector<Vec2> ring_centres(int n, double ring_radius, double phase_deg = 0.0);

// Parses "x1,y1;x2,y2;..." (whitespace allowed, a trailing ';' ignored).
std::vector<Vec2> parse_centres(const std::string& text);

}  // namespace ebcs
