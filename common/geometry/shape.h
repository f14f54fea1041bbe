#pragma once
// Plain polygon types shared by every stage. Coordinates are doubles in the part's or gripper's
// frame (cm-like units). Robust predicates live in the .cpp files that need them (CGAL's Epick).
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace ebcs {

struct Vec2 {
  double x = 0, y = 0;
};
inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
inline Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
inline double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
inline double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }

struct BBox {
  double xmin = 0, ymin = 0, xmax = 0, ymax = 0;
  bool overlaps(const BBox& o) const {
    return xmin < o.xmax && o.xmin < xmax && ymin < o.ymax && o.ymin < ymax;
  }
};

using Ring = std::vector<Vec2>;  // closed implicitly: the last vertex is not repeated

struct Polygon {
  Ring outer;               // counter-clockwise after validation
  std::vector<Ring> holes;  // clockwise after validation
};

// A planar region: the union of its polygons (a gripper's pieces may overlap).
struct Shape {
  std::vector<Polygon> polygons;
};

// A convex polygon, counter-clockwise, no repeated vertices; the pieces of a shape's convex
// decomposition. Their union is the shape; their interiors may overlap (gripper pieces do).
struct ConvexPiece {
  std::vector<Vec2> vertices;
  BBox box;
};

// The smallest and largest of d . v over points v (for a unit d: where they project on it).
struct Projection {
  double lo = 0, hi = 0;
};
inline Projection projection(const std::vector<Vec2>& points, Vec2 d) {
  Projection p{INFINITY, -INFINITY};
  for (const Vec2& v : points) {
    const double t = dot(d, v);
    p.lo = std::min(p.lo, t), p.hi = std::max(p.hi, t);
  }
  return p;
}

// One side of a convex polygon: its edge's unit outward normal n, with the polygon's
// projection on n (hi: the edge's own value, n . its first vertex).
struct ConvexSide {
  Vec2 n;
  double lo = 0, hi = 0;
};
// The sides of a counter-clockwise convex polygon, one per edge of positive length, in order.
inline std::vector<ConvexSide> convex_sides(const std::vector<Vec2>& ccw) {
  std::vector<ConvexSide> out;
  const size_t m = ccw.size();
  for (size_t k = 0; k < m; ++k) {
    const Vec2 a = ccw[k], e = ccw[(k + 1) % m] - a;
    const double len = std::hypot(e.x, e.y);
    if (!(len > 0)) continue;
    const Vec2 n{e.y / len, -e.x / len};  // the interior is on the left
    out.push_back({n, projection(ccw, n).lo, dot(n, a)});
  }
  return out;
}

// A shape read, validated and decomposed once; what collision checking works on.
struct PreparedShape {
  Shape shape;
  std::vector<ConvexPiece> pieces;
  BBox box;
  std::string wkt;  // canonical WKT text of `shape` (what is embedded in files and hashed)
};

// Pose of the part in the gripper frame: part point p goes to R(theta) p + (x, y).
struct Pose {
  double x = 0, y = 0, theta = 0;
};

BBox bounding_box(const std::vector<Vec2>& pts);
// The box of the union of the pieces' boxes (ConvexPiece::box must be set); pieces without
// vertices are skipped, no piece gives an empty (all-zero) box.
BBox union_box(const std::vector<ConvexPiece>& pieces);
double signed_area(const Ring& ring);

}  // namespace ebcs
