// covered_triangle_bound (common/persistence/triangle_cover.h) and the kCoveredTriangles rule:
// never above a free point of the triangle (dense sampling plus the candidate minimisers of a
// linear function over the free region: where two vertex circles cross, the lowest point of
// each circle, where the edges leave the balls), close to the true minimum, exact on the
// fully covered and ball-free cases, scale invariant, and in make_filtration never below
// kBallAware, often above it, sound on every simplex of random complexes.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "common/persistence/filtration.h"
#include "common/persistence/triangle_cover.h"
#include "support/synthetic_complex.h"

namespace ebcs {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
using P3 = std::array<double, 3>;

double potential(const std::array<double, 2>& g, const P3& p) { return g[0] * p[0] + g[1] * p[1]; }
P3 sub(const P3& a, const P3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const P3& a, const P3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const P3& a) { return std::sqrt(dot(a, a)); }
double dist(const P3& a, const P3& b) { return norm(sub(a, b)); }
P3 axpy(const P3& a, double t, const P3& d) {
  return {a[0] + t * d[0], a[1] + t * d[1], a[2] + t * d[2]};
}

struct Triangle {
  P3 v[3];
  double pot[3], rad[3];
};

Triangle make_triangle(const P3& a, const P3& b, const P3& c, const std::array<double, 3>& r,
                       const std::array<double, 2>& g) {
  Triangle t{{a, b, c}, {}, {r[0], r[1], r[2]}};
  for (int k = 0; k < 3; ++k) t.pot[k] = potential(g, t.v[k]);
  return t;
}

double bound_of(const Triangle& t, const std::array<double, 2>& g, double stop_at = kInf) {
  return covered_triangle_bound(t.v, t.pot, t.rad, std::hypot(g[0], g[1]), stop_at);
}

// The lowest potential among free points of the triangle that a dense search finds: uniform
// barycentric samples, points along the edges, and the candidates where a linear function
// takes its minimum over the free region: the points where two vertex circles cross, the
// lowest point of each circle, the points where an edge leaves a ball (each pushed off the
// balls by a relative 1e-9 so that it is free, and kept when in the triangle and free). +inf
// when no free point is found.
double sampled_free_minimum(const Triangle& t, const std::array<double, 2>& g,
                            std::mt19937_64& rng, int samples) {
  // An orthonormal frame (u, w) of the triangle's plane at v0; 2-D coordinates of the vertices.
  const P3 e1 = sub(t.v[1], t.v[0]), e2 = sub(t.v[2], t.v[0]);
  const P3 u = axpy({0, 0, 0}, 1 / norm(e1), e1);
  const P3 w0 = axpy(e2, -dot(e2, u), u);
  const P3 w = axpy({0, 0, 0}, 1 / norm(w0), w0);
  auto to3 = [&](double a, double b) { return axpy(axpy(t.v[0], a, u), b, w); };
  double c2[3][2];
  for (int k = 0; k < 3; ++k) {
    const P3 d = sub(t.v[k], t.v[0]);
    c2[k][0] = dot(d, u), c2[k][1] = dot(d, w);
  }
  auto inside = [&](double a, double b) {  // barycentric in the 2-D triangle, small slack
    const double den = (c2[1][0] - c2[0][0]) * (c2[2][1] - c2[0][1]) -
                       (c2[2][0] - c2[0][0]) * (c2[1][1] - c2[0][1]);
    const double l1 = ((a - c2[0][0]) * (c2[2][1] - c2[0][1]) -
                       (c2[2][0] - c2[0][0]) * (b - c2[0][1])) / den;
    const double l2 = ((c2[1][0] - c2[0][0]) * (b - c2[0][1]) -
                       (a - c2[0][0]) * (c2[1][1] - c2[0][1])) / den;
    return l1 >= -1e-12 && l2 >= -1e-12 && l1 + l2 <= 1 + 1e-12;
  };
  double lowest = kInf;
  auto consider = [&](const P3& q) {
    for (int k = 0; k < 3; ++k)
      if (dist(q, t.v[k]) <= t.rad[k]) return;
    lowest = std::min(lowest, potential(g, q));
  };
  auto consider2 = [&](double a, double b) {
    if (inside(a, b)) consider(to3(a, b));
  };
  std::exponential_distribution<double> ex(1.0);
  for (int s = 0; s < samples; ++s) {
    double x[3], sum = 0;
    for (double& y : x) sum += (y = ex(rng));
    consider(axpy(axpy(t.v[0], x[1] / sum, e1), x[2] / sum, e2));
  }
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    for (int s = 0; s <= 2000; ++s) consider(axpy(t.v[i], s / 2000.0, sub(t.v[j], t.v[i])));
  }
  // The gradient of P within the plane.
  const P3 g3{g[0], g[1], 0};
  const double gu = dot(g3, u), gw = dot(g3, w), gp = std::hypot(gu, gw);
  for (int i = 0; i < 3; ++i) {
    const double ri = t.rad[i] * (1 + 1e-9);
    if (gp > 0) consider2(c2[i][0] - ri * gu / gp, c2[i][1] - ri * gw / gp);
    for (int j = 0; j < 3; ++j) {  // where the edges from v_i leave ball i, and cross ball j
      if (j == i) continue;
      const P3 d = sub(t.v[j], t.v[i]);
      const double len = norm(d);
      if (ri < len) consider(axpy(t.v[i], ri / len, d));
      for (int k = 0; k < 3; ++k) {  // edge (i, j) against the circle of vertex k
        const P3 f = sub(t.v[i], t.v[k]);
        const double A = len * len, B = 2 * dot(f, d), C = dot(f, f) - std::pow(t.rad[k] * (1 + 1e-9), 2);
        const double disc = B * B - 4 * A * C;
        if (disc < 0) continue;
        for (const double sgn : {-1.0, 1.0}) {
          const double s = (-B + sgn * std::sqrt(disc)) / (2 * A);
          if (s >= 0 && s <= 1) consider(axpy(t.v[i], s, d));
        }
      }
    }
    for (int j = i + 1; j < 3; ++j) {  // where circles i and j cross
      const double dx = c2[j][0] - c2[i][0], dy = c2[j][1] - c2[i][1], d = std::hypot(dx, dy);
      const double rj = t.rad[j] * (1 + 1e-9);
      if (!(d > 0) || d > ri + rj || d < std::fabs(ri - rj)) continue;
      const double a = (ri * ri - rj * rj + d * d) / (2 * d), h2 = ri * ri - a * a;
      const double h = std::sqrt(std::max(0.0, h2));
      for (const double sgn : {-1.0, 1.0}) {
        double px = c2[i][0] + a * dx / d - sgn * h * dy / d;
        double py = c2[i][1] + a * dy / d + sgn * h * dx / d;
        // Off both circles, outward from both centres.
        const double ox = (px - c2[i][0]) / ri + (px - c2[j][0]) / rj;
        const double oy = (py - c2[i][1]) / ri + (py - c2[j][1]) / rj;
        const double on = std::hypot(ox, oy);
        if (on > 0) px += 1e-9 * (ri + rj) * ox / on, py += 1e-9 * (ri + rj) * oy / on;
        consider2(px, py);
      }
    }
  }
  return lowest;
}

// A random triangle whose three balls overlap pairwise but may leave a gap: radii between 0.35
// and 0.75 of the longest edge, or near-degenerate shapes (kind 1: a needle, kind 2: almost
// flat in (x, y) so P is nearly constant along one edge, kind 3: tilted out of the xy plane).
Triangle random_triangle(std::mt19937_64& rng, int kind, std::array<double, 2>& g) {
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  P3 p[3];
  for (auto& q : p) q = {n(rng), n(rng), n(rng)};
  if (kind == 1)
    for (int c = 0; c < 3; ++c) p[2][size_t(c)] = p[0][size_t(c)] + 0.6 * (p[1][size_t(c)] - p[0][size_t(c)]) + 1e-3 * n(rng);
  if (kind == 2) p[1][1] = p[0][1] + 1e-9 * n(rng), p[1][0] = p[0][0] + 1e-9 * n(rng);
  if (kind == 3)
    for (auto& q : p) q[2] *= 20;
  double longest = 0;
  for (int i = 0; i < 3; ++i) longest = std::max(longest, dist(p[i], p[(i + 1) % 3]));
  std::array<double, 3> r;
  for (double& x : r) x = longest * (0.35 + 0.4 * u(rng));
  if (u(rng) < 0.1) r[size_t(rng() % 3)] = 0;  // a frame vertex
  g = potential_gradient(360 * u(rng), 0.5 + u(rng));
  return make_triangle(p[0], p[1], p[2], r, g);
}

TEST(CoveredTriangleBound, NeverAboveAFreePointAndCloseToTheMinimum) {
  std::mt19937_64 rng(4242);
  size_t cases = 0, close = 0, raised = 0, covered = 0;
  for (int kind = 0; kind <= 3; ++kind)
    for (int trial = 0; trial < 300; ++trial) {
      std::array<double, 2> g;
      const Triangle t = random_triangle(rng, kind, g);
      const double b = bound_of(t, g);
      const double lowest = sampled_free_minimum(t, g, rng, 3000);
      const double pmin = std::min({t.pot[0], t.pot[1], t.pot[2]});
      const double pmax = std::max({t.pot[0], t.pot[1], t.pot[2]});
      const double span = pmax - pmin;
      ASSERT_GE(b, pmin - 1e-9 * (1 + std::fabs(pmin))) << kind << " " << trial;
      ASSERT_LE(b, pmax) << kind << " " << trial;
      if (lowest == kInf) {
        ++covered;
        continue;
      }
      ASSERT_LE(b, lowest + 1e-12 * (1 + std::fabs(lowest)))
          << "bound above a free point: kind " << kind << " trial " << trial;
      if (kind != 0) continue;
      ++cases;
      close += lowest - b <= 0.02 * span;
      raised += b > pmin + 0.05 * span;
    }
  // The sampled minimum is an upper estimate of the true one, so "close" undercounts.
  EXPECT_GT(close, cases * 9 / 10) << close << " of " << cases;
  EXPECT_GT(raised, cases / 4) << raised << " of " << cases;
  EXPECT_GT(covered, 0u);
}

TEST(CoveredTriangleBound, TheGapOfAnEquilateralTriangle) {
  // Vertices (-1, 0), (1, 0), (0, sqrt 3) in the plane z = 0, P = y, radii 1.1 (under the
  // circumradius 2 / sqrt 3): the free gap's lowest point is where the two lower circles
  // cross, (0, sqrt(1.1^2 - 1)) = (0, 0.458...). kBallAware's cone bound gives 0 here.
  const std::array<double, 2> g{0, 1};
  const Triangle t = make_triangle({-1, 0, 0}, {1, 0, 0}, {0, std::sqrt(3.0), 0}, {1.1, 1.1, 1.1}, g);
  const double truth = std::sqrt(1.1 * 1.1 - 1);
  const double b = bound_of(t, g);
  EXPECT_LE(b, truth);
  EXPECT_GT(b, truth - 0.03);  // a piece 1/128 of the edge is about 0.014 high
  EXPECT_EQ(ball_aware_simplex_bound(t.v, t.pot, t.rad, 3, g), 0.0);
  // stop_at: no work above it, and the result is at least stop_at when the truth is.
  EXPECT_GE(bound_of(t, g, 0.2), 0.2);
  EXPECT_LE(bound_of(t, g, 0.2), truth);
  // Radii above the circumradius cover the triangle: the highest vertex potential.
  const Triangle full = make_triangle(t.v[0], t.v[1], t.v[2], {1.2, 1.2, 1.2}, g);
  EXPECT_NEAR(bound_of(full, g), std::sqrt(3.0), 1e-9);
  EXPECT_LE(bound_of(full, g), std::sqrt(3.0));
  // No balls: the lowest vertex.
  const Triangle bare = make_triangle(t.v[0], t.v[1], t.v[2], {0, 0, 0}, g);
  EXPECT_LE(bound_of(bare, g), 0.0);
  EXPECT_GT(bound_of(bare, g), -1e-11);
  // Just above the crossing's radius the gap closes from below: the bound rises with it.
  const Triangle wider = make_triangle(t.v[0], t.v[1], t.v[2], {1.15, 1.15, 1.15}, g);
  EXPECT_GT(bound_of(wider, g), b);
  EXPECT_LE(bound_of(wider, g), std::sqrt(1.15 * 1.15 - 1));
}

TEST(CoveredTriangleBound, ScaledTrianglesGiveScaledBounds) {
  std::mt19937_64 rng(77);
  for (int trial = 0; trial < 100; ++trial) {
    std::array<double, 2> g;
    const Triangle t = random_triangle(rng, 0, g);
    const double b = bound_of(t, g);
    for (const double k : {1e-9, 1e9}) {
      Triangle s = t;
      for (int i = 0; i < 3; ++i) {
        for (double& c : s.v[i]) c *= k;
        s.pot[i] *= k;
        s.rad[i] *= k;
      }
      EXPECT_NEAR(bound_of(s, g) / k, b, 1e-9 * (std::fabs(b) + 1)) << trial << " k " << k;
    }
  }
}

TEST(CoveredTriangleFiltration, NeverBelowBallAwareOftenAboveAndSound) {
  size_t finite = 0, above = 0;
  std::mt19937_64 rng(5);
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    Complex c = test::complex_from_points(test::random_points(400, seed));
    // Radii about half the typical edge, so that balls overlap and leave gaps. A as the
    // alpha complex has it where it matters: every vertex, and the edges whose balls overlap
    // (so a triangle's value is not capped by its edges'); no triangle or tetrahedron.
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (double& r : c.vertex_radius) r = 0.05 + 0.05 * u(rng);
    test::set_alpha_random_closure(c, seed + 11, {1.0, 0.0, 0.0, 0.0});
    for (size_t e = 0; e < c.num_edges(); ++e) {
      const size_t a = size_t(c.edges[e][0]), b = size_t(c.edges[e][1]);
      c.edge_in_alpha[e] =
          dist(c.vertex_position[a], c.vertex_position[b]) < c.vertex_radius[a] + c.vertex_radius[b];
    }
    for (const double angle : {90.0, 30.0, 250.0}) {
      const Filtration tri = make_filtration(c, angle, 1.0);
      const Filtration ball = make_filtration(c, angle, 1.0, FiltrationValues::kBallAware);
      const auto g = potential_gradient(angle, 1.0);
      ASSERT_EQ(tri.value[0], ball.value[0]);
      ASSERT_EQ(tri.value[1], ball.value[1]);  // edges keep their values
      for (int d = 2; d < 4; ++d)
        for (size_t i = 0; i < tri.value[d].size(); ++i) {
          ASSERT_GE(tri.value[d][i], ball.value[d][i]) << d << " " << i;
          if (ball.value[d][i] == kInf) continue;
          if (d == 2) ++finite, above += tri.value[d][i] > ball.value[d][i];
        }
      // Every free point found in a triangle is at or above the triangle's value.
      for (size_t i = 0; i < c.num_triangles(); ++i) {
        if (tri.value[2][i] == kInf) continue;
        Triangle t;
        for (int k = 0; k < 3; ++k) {
          const size_t v = size_t(c.triangles[i][size_t(k)]);
          t.v[k] = c.vertex_position[v];
          t.pot[k] = potential(g, t.v[k]);
          t.rad[k] = c.vertex_sample[v] < 0 ? 0 : c.vertex_radius[v];
        }
        const double lowest = sampled_free_minimum(t, g, rng, 200);
        ASSERT_LE(tri.value[2][i], lowest + 1e-12 * (1 + std::fabs(lowest))) << "triangle " << i;
      }
    }
  }
  EXPECT_GT(above, finite / 10) << above << " of " << finite;
}

TEST(CoveredTriangleFiltration, IdenticalForOneAndTwoThreads) {
  Complex c = test::complex_from_points(test::random_points(3000, 9));
  for (double& r : c.vertex_radius) r = 0.03;
  test::set_alpha_random_closure(c, 3, {1.0, 0.0, 0.0, 0.0});
  size_t raised = 0;
  for (size_t e = 0; e < c.num_edges(); ++e) {
    const size_t a = size_t(c.edges[e][0]), b = size_t(c.edges[e][1]);
    c.edge_in_alpha[e] = dist(c.vertex_position[a], c.vertex_position[b]) < 0.06;
  }
  Filtration one, two;
  {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 1);
    one = make_filtration(c, 61.0, 1.0);
  }
  {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 2);
    two = make_filtration(c, 61.0, 1.0);
  }
  for (int d = 0; d < 4; ++d) EXPECT_EQ(one.value[d], two.value[d]);
  EXPECT_EQ(one.order, two.order);
  const Filtration plain = make_filtration(c, 61.0, 1.0, FiltrationValues::kBallAware);
  for (size_t i = 0; i < c.num_triangles(); ++i) raised += one.value[2][i] > plain.value[2][i];
  EXPECT_GT(raised, 100u);  // the raised triangles are what must not depend on threads
}

}  // namespace
}  // namespace ebcs
