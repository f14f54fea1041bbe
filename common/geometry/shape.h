#pragma once
// Plain polygon types shared by every stage. Coordinates are doubles in the part's or gripper's
// frame (cm-like units). Robust predicates live in the .cpp files that need them (CGAL's Epick).
#include <array>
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
