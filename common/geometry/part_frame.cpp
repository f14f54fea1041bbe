#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/geometry/shape_io.h"

namespace ebcs {
namespace {

// Area and first moment of a ring about `o`, sign forced to `sign`.
void accumulate(const Ring& r, Vec2 o, double sign, double& area, double& mx, double& my) {
  const size_t n = r.size();
  double a2 = 0, cx = 0, cy = 0;
  for (size_t i = 0; i < n; ++i) {
    Vec2 p = r[i] - o, q = r[(i + 1) % n] - o;
    double c = cross(p, q);
    a2 += c;
    cx += (p.x + q.x) * c;
    cy += (p.y + q.y) * c;
  }
  double s = (a2 < 0 ? -1.0 : 1.0) * sign;  // orientation-independent
  area += s * a2 / 2;
  mx += s * cx / 6;
  my += s * cy / 6;
}

}  // namespace

Vec2 area_centroid(const Shape& shape) {
  if (shape.polygons.empty() || shape.polygons[0].outer.empty())
    throw std::invalid_argument("area_centroid: empty shape");
  const Vec2 o = shape.polygons[0].outer[0];
  double area = 0, mx = 0, my = 0;
  for (const Polygon& p : shape.polygons) {
    accumulate(p.outer, o, +1.0, area, mx, my);
    for (const Ring& h : p.holes) accumulate(h, o, -1.0, area, mx, my);
  }
  if (!(std::abs(area) > 0)) throw std::invalid_argument("area_centroid: shape has zero area");
  return {o.x + mx / area, o.y + my / area};
}

PartFrame make_part_frame(const Shape& part, std::optional<Vec2> rotation_center) {
  PartFrame frame;
  frame.rotation_center = rotation_center ? *rotation_center : area_centroid(part);
  const Vec2 c = frame.rotation_center;
  Shape moved = part;
  double rho2 = 0;
  auto shift = [&](Ring& r) {
    for (Vec2& v : r) {
      v = v - c;
      rho2 = std::max(rho2, dot(v, v));
    }
  };
  for (Polygon& p : moved.polygons) {
    shift(p.outer);
    for (Ring& h : p.holes) shift(h);
  }
  frame.rho = std::sqrt(rho2);
  frame.shape = prepare_shape(std::move(moved));
  return frame;
}

}  // namespace ebcs
