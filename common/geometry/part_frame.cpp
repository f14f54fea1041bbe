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

// The Lipschitz constant of phi -> h_P(n(phi)), P convex CCW, h its support function about
// the origin: on the normal cone of vertex v, h = v . n(phi) and dh/dphi = v . n'(phi)
// = |v| sin(alpha_v - phi). Its largest modulus on the cone is at an end of the cone, or |v|
// where alpha_v - phi crosses +-pi/2 inside it. A relative margin covers rounding.
double support_rotation_lipschitz(const std::vector<Vec2>& v) {
  const size_t n = v.size();
  if (n == 0) return 0;
  double rmax = 0, best = 0;
  for (const Vec2& p : v) rmax = std::max(rmax, std::hypot(p.x, p.y));
  if (n < 3) return rmax;
  auto normal_angle = [&](size_t a, size_t b) {  // outward normal of CCW edge a -> b
    const Vec2 e = v[b] - v[a];
    return std::atan2(-e.x, e.y);
  };
  for (size_t k = 0; k < n; ++k) {
    const double r = std::hypot(v[k].x, v[k].y);
    if (r == 0) continue;
    double lo = normal_angle((k + n - 1) % n, k), hi = normal_angle(k, (k + 1) % n);
    while (hi < lo) hi += 2 * M_PI;
    const double alpha = std::atan2(v[k].y, v[k].x);
    best =
        std::max({best, r * std::fabs(std::sin(alpha - lo)), r * std::fabs(std::sin(alpha - hi))});
    for (double crit : {alpha - M_PI / 2, alpha + M_PI / 2}) {
      double c = crit;
      while (c < lo) c += 2 * M_PI;
      while (c >= lo + 2 * M_PI) c -= 2 * M_PI;
      if (c <= hi) best = std::max(best, r);
    }
  }
  return std::min(rmax, best * (1 + 1e-9) + 1e-12 * rmax);
}

std::vector<double> rotation_lipschitz(const PreparedShape& part) {
  std::vector<double> out;
  out.reserve(part.pieces.size());
  for (const ConvexPiece& p : part.pieces) out.push_back(support_rotation_lipschitz(p.vertices));
  return out;
}

double max_rotation_lipschitz(const PreparedShape& part) {
  double m = 0;
  for (double l : rotation_lipschitz(part)) m = std::max(m, l);
  return m;
}

}  // namespace ebcs
