// Exact interior-overlap test of two convex polygons, on CGAL's exact (filtered) orientation
// predicate over the given double coordinates. The only file in common/collision that includes
// CGAL.
//
// Separating-axis theorem for convex polygons with non-empty interiors: the interiors are
// disjoint iff some edge of one polygon has every vertex of the other on the closed outer side
// of its supporting line (the Minkowski difference's edges are parallel to the polygons' edges,
// so a weakly separating line, if one exists, can be taken through an edge). Touching along an
// edge or at a vertex is therefore not overlap.
//
// Degenerate input: zero-length edges (repeated vertices) are skipped, since their "line" would
// put everything on its outer side; collinear vertices are harmless (their edges lie on the
// same line); a polygon with fewer than three vertices or with all vertices collinear has an
// empty interior and overlaps nothing.
#include "common/geometry/cgal_kernel.h"

#include "common/collision/collision_checker.h"

namespace ebcs {
namespace {

using K = ebcs::cgal::Epick;
using P2 = K::Point_2;

inline bool left_turn(const Vec2& a, const Vec2& b, const Vec2& c) {
  return CGAL::orientation(P2(a.x, a.y), P2(b.x, b.y), P2(c.x, c.y)) == CGAL::LEFT_TURN;
}

// True if some non-degenerate edge of p has all vertices of q on its closed outer (right) side.
// The scan of q starts at the vertex that was inside the previous edge: consecutive edges have
// close normals, so it usually is inside this one too, and two large polygons cost about
// O(|p| + |q|) predicates instead of O(|p| |q|). The order of the scan does not change the
// answer.
bool has_separating_edge(const std::vector<Vec2>& p, const std::vector<Vec2>& q) {
  const size_t n = p.size(), m = q.size();
  size_t hint = 0;
  for (size_t i = 0; i < n; ++i) {
    const Vec2& a = p[i];
    const Vec2& b = p[i + 1 == n ? 0 : i + 1];
    if (a.x == b.x && a.y == b.y) continue;  // repeated vertex: not an edge
    bool all_outside = true;
    for (size_t k = 0, j = hint; k < m; ++k, j = j + 1 == m ? 0 : j + 1) {
      if (left_turn(a, b, q[j])) {  // strictly on the inner side
        all_outside = false;
        hint = j;
        break;
      }
    }
    if (all_outside) return true;
  }
  return false;
}

// A CCW convex ring has a non-empty interior iff some triple of consecutive vertices makes a
// strict left turn (with repeated vertices skipped by the triple being collinear).
bool has_interior(const std::vector<Vec2>& p) {
  const size_t n = p.size();
  if (n < 3) return false;
  for (size_t i = 0; i < n; ++i) {
    if (left_turn(p[i], p[(i + 1) % n], p[(i + 2) % n])) return true;
  }
  // Repeated vertices can hide the turn from consecutive triples (a, a, b, c); fall back to
  // a fan from the first vertex, which sees any non-collinear triple of a convex ring.
  for (size_t i = 1; i + 1 < n; ++i) {
    if (CGAL::orientation(P2(p[0].x, p[0].y), P2(p[i].x, p[i].y), P2(p[i + 1].x, p[i + 1].y)) !=
        CGAL::COLLINEAR)
      return true;
  }
  return false;
}

}  // namespace

bool convex_interiors_overlap(const ConvexPiece& a, const ConvexPiece& b) {
  const auto& va = a.vertices;
  const auto& vb = b.vertices;
  if (va.size() < 3 || vb.size() < 3) return false;
  if (has_separating_edge(va, vb) || has_separating_edge(vb, va)) return false;
  // No separating edge: the interiors overlap unless one polygon has no interior at all.
  return has_interior(va) && has_interior(vb);
}

}  // namespace ebcs
