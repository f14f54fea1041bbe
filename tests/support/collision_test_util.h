#pragma once
// Random convex polygons and small helpers shared by the collision tests.
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "common/geometry/shape.h"

namespace ebcs::test {

inline BBox box_of_points(const std::vector<Vec2>& v) {
  BBox b{v[0].x, v[0].y, v[0].x, v[0].y};
  for (const Vec2& p : v) {
    b.xmin = std::min(b.xmin, p.x);
    b.xmax = std::max(b.xmax, p.x);
    b.ymin = std::min(b.ymin, p.y);
    b.ymax = std::max(b.ymax, p.y);
  }
  return b;
}

inline ConvexPiece make_piece(std::vector<Vec2> v) {
  ConvexPiece p;
  p.vertices = std::move(v);
  p.box = box_of_points(p.vertices);
  return p;
}

inline ConvexPiece rect(double x0, double y0, double x1, double y1) {
  return make_piece({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}});
}

// A strictly convex CCW polygon: 3..max_n points on a rotated ellipse with random angular gaps
// (each gap at least 0.05 rad, so rounding cannot make it reflex), centred at `centre`.
inline ConvexPiece random_convex(std::mt19937_64& rng, Vec2 centre, double scale, int max_n = 12) {
  std::uniform_int_distribution<int> nd(3, max_n);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = nd(rng);
  std::vector<double> gaps(n);
  double total = 0;
  for (double& g : gaps) total += (g = 0.05 + u(rng));
  const double a = scale * (0.2 + u(rng)), b = scale * (0.2 + u(rng));
  const double rot = 2 * M_PI * u(rng), start = 2 * M_PI * u(rng);
  const double cr = std::cos(rot), sr = std::sin(rot);
  std::vector<Vec2> v;
  double t = start;
  for (int i = 0; i < n; ++i) {
    const double ex = a * std::cos(t), ey = b * std::sin(t);
    v.push_back({centre.x + cr * ex - sr * ey, centre.y + sr * ex + cr * ey});
    t += 2 * M_PI * gaps[i] / total;
  }
  return make_piece(std::move(v));
}

inline ConvexPiece translated(const ConvexPiece& p, Vec2 d) {
  std::vector<Vec2> v = p.vertices;
  for (Vec2& q : v) q = q + d;
  return make_piece(std::move(v));
}

// Support-function overlap of a and b along the unit direction u: max_A u - min_B u (the
// distance b must move along +u to clear a).
inline double overlap_along(const ConvexPiece& a, const ConvexPiece& b, Vec2 u) {
  double ma = -INFINITY, mb = INFINITY;
  for (const Vec2& p : a.vertices) ma = std::max(ma, dot(u, p));
  for (const Vec2& p : b.vertices) mb = std::min(mb, dot(u, p));
  return ma - mb;
}

// Strict point-in-convex-polygon with a float margin (true only if clearly inside).
inline bool clearly_inside(const ConvexPiece& p, Vec2 x, double margin) {
  const size_t n = p.vertices.size();
  for (size_t i = 0; i < n; ++i) {
    const Vec2 a = p.vertices[i], b = p.vertices[(i + 1) % n];
    const Vec2 e = b - a;
    const double len = std::sqrt(dot(e, e));
    if (cross(e, x - a) / len <= margin) return false;
  }
  return true;
}

}  // namespace ebcs::test
