#include "common/geometry/shape.h"

#include <algorithm>

namespace ebcs {

BBox bounding_box(const std::vector<Vec2>& pts) {
  BBox b;
  if (pts.empty()) return b;
  b.xmin = b.xmax = pts[0].x;
  b.ymin = b.ymax = pts[0].y;
  for (const Vec2& p : pts) {
    b.xmin = std::min(b.xmin, p.x);
    b.xmax = std::max(b.xmax, p.x);
    b.ymin = std::min(b.ymin, p.y);
    b.ymax = std::max(b.ymax, p.y);
  }
  return b;
}

BBox union_box(const std::vector<ConvexPiece>& pieces) {
  BBox b{};
  bool first = true;
  for (const ConvexPiece& p : pieces) {
    if (p.vertices.empty()) continue;
    if (first) {
      b = p.box;
      first = false;
    } else {
      b.xmin = std::min(b.xmin, p.box.xmin);
      b.ymin = std::min(b.ymin, p.box.ymin);
      b.xmax = std::max(b.xmax, p.box.xmax);
      b.ymax = std::max(b.ymax, p.box.ymax);
    }
  }
  return b;
}

double signed_area(const Ring& ring) {
  const size_t n = ring.size();
  if (n < 3) return 0.0;
  // Shoelace formula relative to the first vertex (less cancellation far from the origin).
  const Vec2 o = ring[0];
  double twice = 0.0;
  for (size_t i = 1; i + 1 < n; ++i) twice += cross(ring[i] - o, ring[i + 1] - o);
  return 0.5 * twice;
}

}  // namespace ebcs
