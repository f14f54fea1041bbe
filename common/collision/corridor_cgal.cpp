// The swept-corridor test for pushing reachability (CollisionChecker::corridor_free).
#include "common/geometry/cgal_kernel.h"
#include <CGAL/convex_hull_2.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/collision/collision_checker.h"

namespace ebcs {

namespace {
using K = ebcs::cgal::Epick;
}

// A piece P swept along d for t in [0, T] covers exactly the convex hull of P and P + T d
// (the Minkowski sum of a convex polygon and a segment). Beyond T the piece lies wholly
// ahead of the gripper's box along d, so no longer sweep can add an overlap. The hull is
// built with exact orientation predicates; its vertices are input points (P's vertices and
// their translates), so the only rounding is that of P + T d itself, a translate along d:
// it moves points along the corridor's own direction, never across it.
bool CollisionChecker::corridor_free(const Pose& q, Vec2 d) const {
  const double len = std::hypot(d.x, d.y);
  if (!(len > 0)) return !in_collision(q);
  d = (1.0 / len) * d;
  std::vector<ConvexPiece> placed = place_pieces(part_, q);
  const BBox& g = gripper_box_;
  double ahead = -INFINITY;  // the gripper's furthest extent along d
  for (double x : {g.xmin, g.xmax})
    for (double y : {g.ymin, g.ymax}) ahead = std::max(ahead, d.x * x + d.y * y);
  std::vector<K::Point_2> pts, hull;
  for (const ConvexPiece& p : placed) {
    double behind = INFINITY;
    for (const Vec2& v : p.vertices) behind = std::min(behind, d.x * v.x + d.y * v.y);
    const double T = std::max(0.0, ahead - behind) + 1.0;
    pts.clear();
    hull.clear();
    for (const Vec2& v : p.vertices) {
      pts.emplace_back(v.x, v.y);
      pts.emplace_back(v.x + T * d.x, v.y + T * d.y);
    }
    CGAL::convex_hull_2(pts.begin(), pts.end(), std::back_inserter(hull));
    ConvexPiece swept;
    for (const auto& h : hull) swept.vertices.push_back({h.x(), h.y()});
    swept.box = bounding_box(swept.vertices);
    for (const ConvexPiece& gp : gripper_)
      if (swept.box.overlaps(gp.box) && convex_interiors_overlap(swept, gp)) return false;
  }
  return true;
}

}  // namespace ebcs
