// covered_triangle_bound and covered_edge_bound (common/persistence/cover_bounds.h) and the
// kCovered rule: never above a free point (dense sampling plus the candidate minimisers of a
// linear function over the free region: where two ball circles cross, the lowest point of
// each circle, where the edges enter and leave the balls), close to the true minimum, exact
// on the fully covered and ball-free cases, scale invariant; in make_filtration never below
// kBallAware, often above it, and never above a point that is outside every ball of a
// periodic complex (all copies), for one and two threads alike.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "common/persistence/filtration.h"
#include "common/persistence/cover_bounds.h"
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

// A triangle, its vertices' balls and possibly more balls (extra).
struct Triangle {
  P3 v[3];
  double pot[3], rad[3];
  std::vector<std::pair<P3, double>> extra;
  CoverBalls balls() const {
    CoverBalls b;
    for (int k = 0; k < 3; ++k) b.add(v[k], rad[k]);
    for (const auto& [c, r] : extra) b.add(c, r);
    return b;
  }
  std::vector<std::pair<P3, double>> all_balls() const {
    std::vector<std::pair<P3, double>> b(extra);
    for (int k = 0; k < 3; ++k) b.push_back({v[k], rad[k]});
    return b;
  }
};

Triangle make_triangle(const P3& a, const P3& b, const P3& c, const std::array<double, 3>& r,
                       const std::array<double, 2>& g) {
  Triangle t{{a, b, c}, {}, {r[0], r[1], r[2]}, {}};
  for (int k = 0; k < 3; ++k) t.pot[k] = potential(g, t.v[k]);
  return t;
}

double bound_of(const Triangle& t, const std::array<double, 2>& g, double stop_at = kInf) {
  return covered_triangle_bound(t.v, t.pot, t.balls(), std::hypot(g[0], g[1]), stop_at);
}

bool outside_all(const std::vector<std::pair<P3, double>>& balls, const P3& q) {
  for (const auto& [c, r] : balls)
    if (dist(q, c) <= r) return false;
  return true;
}

// The lowest potential among free points of the triangle (outside every ball of `balls`) that
// a dense search finds: uniform barycentric samples, points along the edges, and the
// candidates where a linear function takes its minimum over the free region: where two ball
// circles (in the triangle's plane) cross, the lowest point of each circle, where an edge
// crosses a circle (each pushed off the balls by a relative 1e-9 so that it is free, and kept
// when in the triangle and free). +inf when no free point is found.
double sampled_free_minimum(const Triangle& t, const std::vector<std::pair<P3, double>>& balls,
                            const std::array<double, 2>& g, std::mt19937_64& rng, int samples) {
  // An orthonormal frame (u, w) of the triangle's plane at v0, and the normal nrm.
  const P3 e1 = sub(t.v[1], t.v[0]), e2 = sub(t.v[2], t.v[0]);
  const P3 u = axpy({0, 0, 0}, 1 / norm(e1), e1);
  const P3 w0 = axpy(e2, -dot(e2, u), u);
  const P3 w = axpy({0, 0, 0}, 1 / norm(w0), w0);
  const P3 nrm{u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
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
    if (outside_all(balls, q)) lowest = std::min(lowest, potential(g, q));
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
  // Each ball's circle in the plane (2-D centre, radius grown by 1e-9 so its points are free).
  struct Circle { double x, y, r; };
  std::vector<Circle> circles;
  for (const auto& [c, r] : balls) {
    const P3 d = sub(c, t.v[0]);
    const double h = dot(d, nrm);
    if (std::fabs(h) >= r) continue;
    circles.push_back({dot(d, u), dot(d, w), std::sqrt(r * r - h * h) * (1 + 1e-9) + 1e-12 * r});
  }
  const P3 g3{g[0], g[1], 0};
  const double gu = dot(g3, u), gw = dot(g3, w), gp = std::hypot(gu, gw);
  for (size_t i = 0; i < circles.size(); ++i) {
    const Circle& ci = circles[i];
    if (gp > 0) consider2(ci.x - ci.r * gu / gp, ci.y - ci.r * gw / gp);
    for (int a = 0; a < 3; ++a) {  // the edges (a, a + 1) across the circle
      const int b = (a + 1) % 3;
      const double dx = c2[b][0] - c2[a][0], dy = c2[b][1] - c2[a][1];
      const double fx = c2[a][0] - ci.x, fy = c2[a][1] - ci.y;
      const double A = dx * dx + dy * dy, B = 2 * (fx * dx + fy * dy), C = fx * fx + fy * fy - ci.r * ci.r;
      const double disc = B * B - 4 * A * C;
      if (disc < 0) continue;
      for (const double sgn : {-1.0, 1.0}) {
        const double s = (-B + sgn * std::sqrt(disc)) / (2 * A);
        if (s >= 0 && s <= 1) consider(axpy(t.v[a], s, sub(t.v[b], t.v[a])));
      }
    }
    for (size_t j = i + 1; j < circles.size(); ++j) {  // where circles i and j cross
      const Circle& cj = circles[j];
      const double dx = cj.x - ci.x, dy = cj.y - ci.y, d = std::hypot(dx, dy);
      if (!(d > 0) || d > ci.r + cj.r || d < std::fabs(ci.r - cj.r)) continue;
      const double a = (ci.r * ci.r - cj.r * cj.r + d * d) / (2 * d);
      const double h = std::sqrt(std::max(0.0, ci.r * ci.r - a * a));
      for (const double sgn : {-1.0, 1.0}) {
        double px = ci.x + a * dx / d - sgn * h * dy / d;
        double py = ci.y + a * dy / d + sgn * h * dx / d;
        const double ox = (px - ci.x) / ci.r + (px - cj.x) / cj.r;  // off both circles
        const double oy = (py - ci.y) / ci.r + (py - cj.y) / cj.r;
        const double on = std::hypot(ox, oy);
        if (on > 0) px += 1e-9 * (ci.r + cj.r) * ox / on, py += 1e-9 * (ci.r + cj.r) * oy / on;
        consider2(px, py);
      }
    }
  }
  return lowest;
}

double sampled_free_minimum(const Triangle& t, const std::array<double, 2>& g,
                            std::mt19937_64& rng, int samples) {
  return sampled_free_minimum(t, t.all_balls(), g, rng, samples);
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
  Triangle t = make_triangle(p[0], p[1], p[2], r, g);
  if (kind == 4) {  // 1 to 4 more balls about the triangle, a little off its plane
    const int extra = 1 + int(rng() % 4);
    for (int e = 0; e < extra; ++e) {
      double x[3], sum = 0;
      for (double& y : x) sum += (y = -std::log(1 - u(rng)));
      P3 c{0, 0, 0};
      for (int k = 0; k < 3; ++k)
        for (int d = 0; d < 3; ++d) c[size_t(d)] += x[k] / sum * p[k][size_t(d)];
      const double rr = longest * (0.1 + 0.3 * u(rng));
      for (int d = 0; d < 3; ++d) c[size_t(d)] += 0.5 * rr * n(rng);
      t.extra.push_back({c, rr});
    }
  }
  return t;
}

TEST(CoveredTriangleBound, NeverAboveAFreePointAndCloseToTheMinimum) {
  std::mt19937_64 rng(4242);
  size_t cases = 0, close = 0, raised = 0, covered = 0, certified_covered = 0;
  for (int kind = 0; kind <= 4; ++kind)
    for (int trial = 0; trial < 300; ++trial) {
      std::array<double, 2> g;
      const Triangle t = random_triangle(rng, kind, g);
      const double b = bound_of(t, g);
      const double lowest = sampled_free_minimum(t, g, rng, 3000);
      const double pmin = std::min({t.pot[0], t.pot[1], t.pot[2]});
      const double pmax = std::max({t.pot[0], t.pot[1], t.pot[2]});
      const double span = pmax - pmin;
      ASSERT_GE(b, pmin - 1e-9 * (1 + std::fabs(pmin))) << kind << " " << trial;
      // Either a value of the triangle or kFullyCovered, and that only with no free point.
      if (b == kFullyCovered) {
        ASSERT_EQ(lowest, kInf) << "covered whole, but a free point: kind " << kind << " trial "
                                << trial;
        ++certified_covered;
      } else {
        ASSERT_LE(b, pmax) << kind << " " << trial;
      }
      if (lowest == kInf) {
        ++covered;
        continue;
      }
      ASSERT_LE(b, lowest + 1e-12 * (1 + std::fabs(lowest)))
          << "bound above a free point: kind " << kind << " trial " << trial;
      if (kind != 0 && kind != 4) continue;
      ++cases;
      close += lowest - b <= 0.02 * span;
      raised += b > pmin + 0.05 * span;
    }
  // The sampled minimum is an upper estimate of the true one, so "close" undercounts.
  EXPECT_GT(close, cases * 9 / 10) << close << " of " << cases;
  EXPECT_GT(raised, cases / 4) << raised << " of " << cases;
  EXPECT_GT(covered, 0u);
  // Most triangles without a sampled free point are proved covered (the rest stop at the
  // depth limit on a sliver left between balls).
  EXPECT_GT(certified_covered, covered / 2) << certified_covered << " of " << covered;
}

// With a bound already known, the search is skipped only where it could not end above it:
// max(known, bound) is the same, bit for bit, as with the whole search, for known values below,
// at and above the triangle's potentials and at the ball-aware bound make_filtration passes.
TEST(CoveredTriangleBound, AKnownBoundSkipsOnlySearchesThatCannotExceedIt) {
  std::mt19937_64 rng(2929);
  size_t cases = 0, skipped = 0, raised = 0;
  for (int kind = 0; kind <= 4; ++kind)
    for (int trial = 0; trial < 300; ++trial) {
      std::array<double, 2> g;
      const Triangle t = random_triangle(rng, kind, g);
      const CoverBalls balls = t.balls();
      const double gn = std::hypot(g[0], g[1]);
      const double pmin = std::min({t.pot[0], t.pot[1], t.pot[2]});
      const double pmax = std::max({t.pot[0], t.pot[1], t.pot[2]});
      const double whole = covered_triangle_bound(t.v, t.pot, balls, gn, kInf);
      const double cone = ball_aware_simplex_bound(t.v, t.pot, t.rad, 3, g);
      for (const double known : {pmin - 1, pmin, cone, 0.5 * (pmin + pmax), pmax, whole,
                                 std::nextafter(whole, -kInf)}) {
        const double with =
            covered_triangle_bound(t.v, t.pot, balls, gn, kInf, {}, nullptr, nullptr, known);
        ASSERT_EQ(std::max(known, with), std::max(known, whole))
            << "kind " << kind << " trial " << trial << " known " << known;
        ++cases;
        skipped += with != whole;
        raised += whole > known;
      }
    }
  // Not vacuous: many searches skipped, many that raise the value kept.
  EXPECT_GT(skipped, 100u) << skipped << " of " << cases;
  EXPECT_GT(raised, cases / 10) << raised << " of " << cases;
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
  // Radii above the circumradius cover the triangle: no free pose, +inf (kFullyCovered), also
  // with a stop_at below the highest vertex (nothing is left to stop at).
  const Triangle full = make_triangle(t.v[0], t.v[1], t.v[2], {1.2, 1.2, 1.2}, g);
  EXPECT_EQ(bound_of(full, g), kFullyCovered);
  EXPECT_EQ(bound_of(full, g, 1.0), kFullyCovered);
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
      if (b == kFullyCovered)
        EXPECT_EQ(bound_of(s, g), kFullyCovered) << trial << " k " << k;
      else
        EXPECT_NEAR(bound_of(s, g) / k, b, 1e-9 * (std::fabs(b) + 1)) << trial << " k " << k;
    }
  }
}

// ---- covered_edge_bound ---------------------------------------------------------------

// The lowest potential of a free point of the segment a -> b (outside every ball) that a dense
// search finds: `samples` even samples and the points where the segment crosses a sphere, pushed
// off it by 1e-9 (relative). +inf when none.
double sampled_free_minimum(const P3& a, const P3& b, const std::vector<std::pair<P3, double>>& balls,
                            const std::array<double, 2>& g, int samples = 20000) {
  const P3 d = sub(b, a);
  double lowest = kInf;
  auto consider = [&](double s) {
    if (s < 0 || s > 1) return;
    const P3 q = axpy(a, s, d);
    if (outside_all(balls, q)) lowest = std::min(lowest, potential(g, q));
  };
  for (int i = 0; i <= samples; ++i) consider(double(i) / samples);
  const double A = dot(d, d);
  for (const auto& [c, r] : balls) {
    const P3 f = sub(a, c);
    const double rr = r * (1 + 1e-9), B = 2 * dot(f, d), C = dot(f, f) - rr * rr;
    const double disc = B * B - 4 * A * C;
    if (disc < 0) continue;
    for (const double sgn : {-1.0, 1.0}) consider((-B + sgn * std::sqrt(disc)) / (2 * A));
  }
  return lowest;
}

double edge_bound_of(const P3& a, const P3& b, const std::vector<std::pair<P3, double>>& balls,
                     const std::array<double, 2>& g) {
  const P3 v[2] = {a, b};
  const double pot[2] = {potential(g, a), potential(g, b)};
  CoverBalls cb;
  for (const auto& [c, r] : balls) cb.add(c, r);
  return covered_edge_bound(v, pot, cb, std::hypot(g[0], g[1]));
}

TEST(CoveredEdgeBound, NeverAboveAFreePointAndExact) {
  std::mt19937_64 rng(991);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  size_t cases = 0, exact = 0, raised = 0, covered = 0, covered_exact = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const P3 a{n(rng), n(rng), n(rng)}, b{n(rng), n(rng), n(rng)};
    const double len = dist(a, b);
    const auto g = potential_gradient(360 * u(rng), 0.5 + u(rng));
    // The end balls leave a stretch between them; up to 6 balls about the segment.
    std::vector<std::pair<P3, double>> balls = {{a, len * 0.45 * u(rng)}, {b, len * 0.45 * u(rng)}};
    const int extra = int(rng() % 7);
    for (int e = 0; e < extra; ++e) {
      const P3 c = axpy(a, u(rng), sub(b, a));
      const double r = len * (0.05 + 0.25 * u(rng));
      balls.push_back({{c[0] + 0.7 * r * n(rng), c[1] + 0.7 * r * n(rng), c[2] + 0.7 * r * n(rng)}, r});
    }
    const double bound = edge_bound_of(a, b, balls, g);
    const double lowest = sampled_free_minimum(a, b, balls, g);
    const double pa = potential(g, a), pb = potential(g, b);
    ASSERT_GE(bound, std::min(pa, pb) - 1e-9) << trial;
    if (bound == kFullyCovered)
      ASSERT_EQ(lowest, kInf) << "covered whole, but a free point: trial " << trial;
    else
      ASSERT_LE(bound, std::max(pa, pb)) << trial;
    if (lowest == kInf) {
      ++covered;
      covered_exact += bound == kFullyCovered;
      continue;
    }
    ASSERT_LE(bound, lowest + 1e-12 * (1 + std::fabs(lowest))) << "bound above a free point, trial " << trial;
    ++cases;
    exact += lowest - bound <= 1e-6 * (1 + std::fabs(pb - pa));
    raised += bound > std::min(pa, pb) + 1e-3 * std::fabs(pb - pa);
  }
  // The search finds the exact minimiser (a sphere crossing), so the bound is that up to rounding.
  EXPECT_GT(exact, cases * 99 / 100) << exact << " of " << cases;
  EXPECT_GT(raised, cases / 2);
  EXPECT_GT(covered, 10u);
  // Covered whole is exact too (the covered run reaches the far end): +inf.
  EXPECT_GT(covered_exact, covered * 99 / 100) << covered_exact << " of " << covered;
}

TEST(CoveredEdgeBound, ClosedFormCases) {
  const std::array<double, 2> g{0, 1};  // P = y
  const P3 a{0, 0, 0}, b{0, 2, 0};
  // Ball 0.5 at the lower end: the free part starts at y = 0.5.
  EXPECT_NEAR(edge_bound_of(a, b, {{a, 0.5}}, g), 0.5, 1e-9);
  EXPECT_LE(edge_bound_of(a, b, {{a, 0.5}}, g), 0.5);
  // A third ball covering [0.4, 1.2] joins the run: free from 1.2 on.
  EXPECT_NEAR(edge_bound_of(a, b, {{a, 0.5}, {b, 0.3}, {{0, 0.8, 0}, 0.4}}, g), 1.2, 1e-9);
  // ... but not when it leaves a gap at [0.5, 0.6].
  EXPECT_NEAR(edge_bound_of(a, b, {{a, 0.5}, {{0, 0.9, 0}, 0.3}}, g), 0.5, 1e-9);
  // Off the line by 0.3, radius 0.5: covers y in 0.8 +- 0.4.
  EXPECT_NEAR(edge_bound_of(a, b, {{a, 0.5}, {{0.3, 0.8, 0}, 0.5}}, g), 1.2, 1e-9);
  // Everything covered: no free pose, +inf (kFullyCovered); no ball: the lower end's.
  EXPECT_EQ(edge_bound_of(a, b, {{a, 1.1}, {b, 1.1}}, g), kFullyCovered);
  EXPECT_NEAR(edge_bound_of(a, b, {}, g), 0.0, 1e-11);
  // The walk starts at the lower end whichever way the edge points.
  EXPECT_NEAR(edge_bound_of(b, a, {{a, 0.5}}, g), 0.5, 1e-9);
  // Scaled by 1e-9 and 1e9.
  for (const double k : {1e-9, 1e9}) {
    const P3 ka{0, 0, 0}, kb{0, 2 * k, 0}, kc{0.3 * k, 0.8 * k, 0};
    EXPECT_NEAR(edge_bound_of(ka, kb, {{ka, 0.5 * k}, {kc, 0.5 * k}}, g) / k, 1.2, 1e-9);
  }
}

// ---- the kCovered rule in make_filtration ------------------------------------------------

// Every ball of the periodic complex c (each vertex at every shift -2..2) whose centre is within
// `reach` of p.
std::vector<std::pair<P3, double>> balls_near(const Complex& c, const P3& p, double reach) {
  std::vector<std::pair<P3, double>> out;
  for (size_t v = 0; v < c.num_vertices(); ++v) {
    const double r = c.vertex_sample[v] < 0 ? 0.0 : c.vertex_radius[v];
    if (!(r > 0)) continue;
    for (int k = -2; k <= 2; ++k) {
      P3 q = c.vertex_position[v];
      q[2] += k * c.period;
      if (dist(q, p) <= reach + r) out.push_back({q, r});
    }
  }
  return out;
}

template <size_t K>
std::array<P3, K> placed(const Complex& c, const std::array<int32_t, K>& s, const std::array<int8_t, K>& sh) {
  std::array<P3, K> p;
  for (size_t k = 0; k < K; ++k) {
    p[k] = c.vertex_position[size_t(s[k])];
    p[k][2] += sh[k] * c.period;
  }
  return p;
}

TEST(CoveredFiltration, NeverAboveAPointOutsideEveryBallOfAPeriodicComplex) {
  std::mt19937_64 rng(5);
  size_t raised_edges = 0, raised_triangles = 0, finite_edges = 0, finite_triangles = 0;
  size_t covered_edges = 0, covered_triangles = 0;
  for (uint64_t seed = 1; seed <= 2; ++seed) {
    const double angle = seed == 1 ? 90.0 : 200.0;
    // Balls about half the typical edge (periodic shifts matter: see shifted_complex), and A
    // as the alpha complex has it where it matters: the edges whose balls overlap are in A
    // (so triangles are not capped by their edges).
    Complex c = test::shifted_complex(200, seed, 0.16, 1.0);
    for (size_t e = 0; e < c.num_edges(); ++e) {
      const auto p = placed(c, c.edges[e], c.edge_shift[e]);
      const size_t a = size_t(c.edges[e][0]), b = size_t(c.edges[e][1]);
      const double ra = c.vertex_sample[a] < 0 ? 0 : c.vertex_radius[a];
      const double rb = c.vertex_sample[b] < 0 ? 0 : c.vertex_radius[b];
      c.edge_in_alpha[e] = c.edge_in_alpha[e] || (dist(p[0], p[1]) < ra + rb && ra > 0 && rb > 0);
    }
    for (size_t v = 0; v < c.num_vertices(); ++v)
      if (c.vertex_sample[v] >= 0 && c.vertex_radius[v] > 0) c.vertex_in_alpha[v] = 1;
    ASSERT_TRUE(test::alpha_is_closed(c));
    {
      const auto g = potential_gradient(angle, 1.0);
      const Filtration cov = make_filtration(c, angle, 1.0);
      const Filtration ball = make_filtration(c, angle, 1.0, FiltrationValues::kBallAware);
      for (int d = 0; d < 4; ++d)
        for (size_t i = 0; i < cov.value[d].size(); ++i)
          ASSERT_GE(cov.value[d][i], ball.value[d][i]) << d << " " << i;
      // Outside A, +inf (covered whole) only where no free point is found either.
      for (size_t e = 0; e < c.num_edges(); ++e) {
        if (c.edge_in_alpha[e]) continue;
        const auto p = placed(c, c.edges[e], c.edge_shift[e]);
        const auto balls = balls_near(c, p[0], dist(p[0], p[1]));
        const double lowest = sampled_free_minimum(p[0], p[1], balls, g, 1000);
        ASSERT_LE(cov.value[1][e], lowest + 1e-12 * (1 + std::fabs(lowest))) << "edge " << e;
        if (cov.value[1][e] == kInf) {
          ++covered_edges;
          continue;
        }
        ++finite_edges;
        raised_edges += cov.value[1][e] > ball.value[1][e];
      }
      for (size_t t = 0; t < c.num_triangles(); ++t) {
        if (c.triangle_in_alpha[t]) continue;
        const auto p = placed(c, c.triangles[t], c.triangle_shift[t]);
        Triangle tri = make_triangle(p[0], p[1], p[2], {0, 0, 0}, g);
        const double reach = std::max(dist(p[0], p[1]), dist(p[0], p[2]));
        const double lowest = sampled_free_minimum(tri, balls_near(c, p[0], reach), g, rng, 100);
        ASSERT_LE(cov.value[2][t], lowest + 1e-12 * (1 + std::fabs(lowest))) << "triangle " << t;
        if (cov.value[2][t] == kInf) {
          ++covered_triangles;
          continue;
        }
        ++finite_triangles;
        raised_triangles += cov.value[2][t] > ball.value[2][t];
      }
    }
  }
  EXPECT_GT(raised_edges, finite_edges / 10) << raised_edges << " of " << finite_edges;
  EXPECT_GT(raised_triangles, finite_triangles / 10) << raised_triangles << " of " << finite_triangles;
  // Some simplices outside A are covered whole by their balls, and get +inf.
  EXPECT_GT(covered_edges, 0u);
  EXPECT_GT(covered_triangles, 0u);
}

TEST(CoveredFiltration, PeriodShiftsPlaceTheNearbyBalls) {
  // shifted_complex stores z modulo the period with per-simplex shifts; the same complex with
  // the z values unwrapped and every shift 0 is the same geometry, so every value must agree
  // (up to the rounding of z + shift * period): the balls of the vertices around an edge or
  // triangle are placed by the shifts of the simplices they come from.
  for (uint64_t seed = 3; seed <= 4; ++seed) {
    const Complex c = test::shifted_complex(400, seed, 0.12, 1.0);
    Complex flat = c;
    std::vector<test::Point3> pts = test::random_points(400, seed);
    for (size_t v = 0; v < c.num_vertices(); ++v) flat.vertex_position[v][2] = pts[v][2] * 3.0;
    for (auto& s : flat.edge_shift) s = {0, 0};
    for (auto& s : flat.triangle_shift) s = {0, 0, 0};
    for (auto& s : flat.tetrahedron_shift) s = {0, 0, 0, 0};
    const Filtration a = make_filtration(c, 75.0, 1.0), b = make_filtration(flat, 75.0, 1.0);
    size_t raised = 0;
    const Filtration plain = make_filtration(c, 75.0, 1.0, FiltrationValues::kBallAware);
    for (int d = 0; d < 4; ++d)
      for (size_t i = 0; i < a.value[d].size(); ++i) {
        if (a.value[d][i] == kInf || b.value[d][i] == kInf)
          ASSERT_EQ(a.value[d][i], b.value[d][i]) << d << " " << i;
        else
          ASSERT_NEAR(a.value[d][i], b.value[d][i], 1e-9) << d << " " << i;
        raised += a.value[d][i] > plain.value[d][i];
      }
    EXPECT_GT(raised, 100u);
  }
}

TEST(CoveredFiltration, IdenticalForOneAndTwoThreads) {
  Complex c = test::shifted_complex(3000, 9, 0.06, 1.0);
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
  size_t raised = 0;
  for (int d = 1; d <= 2; ++d)
    for (size_t i = 0; i < c.num_triangles() && i < one.value[d].size(); ++i)
      raised += one.value[d][i] > plain.value[d][i];
  EXPECT_GT(raised, 100u);  // the raised values are what must not depend on threads
}

}  // namespace
}  // namespace ebcs
