// make_filtration with FiltrationValues::kBallAware: soundness (sampled free points of every
// simplex are never below its value), monotonicity, never below the min-vertex rule and often
// above it, thread independence, exact agreement with kMinVertex without balls, the order,
// and input checks. ball_aware_simplex_bound is also checked directly on random and
// nearly degenerate simplices against dense sampling.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "common/persistence/filtration.h"
#include "support/filtration_reference.h"
#include "support/synthetic_complex.h"

namespace ebcs {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
using P3 = std::array<double, 3>;

double potential(const std::array<double, 2>& g, const P3& p) { return g[0] * p[0] + g[1] * p[1]; }
double dist(const P3& a, const P3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

template <size_t K>
std::array<P3, K> lifted_vertices(const Complex& c, const std::array<int32_t, K>& s,
                                  const std::array<int8_t, K>& sh) {
  std::array<P3, K> p;
  for (size_t k = 0; k < K; ++k) {
    p[k] = c.vertex_position[size_t(s[k])];
    p[k][2] += sh[k] * c.period;
  }
  return p;
}

double effective_radius(const Complex& c, int32_t v) {
  return c.vertex_sample[size_t(v)] < 0 ? 0.0 : c.vertex_radius[size_t(v)];
}

// Random points of the simplex `p` that lie outside every ball: uniform ones, ones just
// outside the ball of each vertex (along rays towards uniform points), and ones on the facets.
// Returns how many points were checked; fails on a point below `value`.
template <size_t K>
size_t check_simplex(const std::array<P3, K>& p, const std::array<double, K>& r,
                     const std::array<double, 2>& g, double value, std::mt19937_64& rng,
                     int samples) {
  std::exponential_distribution<double> ex(1.0);
  std::uniform_int_distribution<int> pick(0, int(K) - 1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  size_t checked = 0;
  auto check = [&](const P3& q) {
    for (size_t k = 0; k < K; ++k)
      if (dist(q, p[k]) < r[k]) return true;  // in a ball: not a free point
    ++checked;
    const double pq = potential(g, q);
    if (pq < value - 1e-12 * (1 + std::fabs(value))) {
      ADD_FAILURE() << "free point below the value: P = " << pq << " < " << value;
      return false;
    }
    return true;
  };
  for (int s = 0; s < samples; ++s) {
    std::array<double, K> w;
    double sum = 0;
    for (size_t k = 0; k < K; ++k) sum += (w[k] = ex(rng));
    const int mode = s % 3;
    if (mode == 2 && K > 1) {  // on the facet opposite a random vertex
      const size_t drop = size_t(pick(rng));
      sum -= w[drop];
      w[drop] = 0;
    }
    P3 q{0, 0, 0};
    for (size_t k = 0; k < K; ++k)
      for (int c = 0; c < 3; ++c) q[size_t(c)] += w[k] / sum * p[k][size_t(c)];
    if (mode == 1) {  // just outside the ball of a random vertex, on the segment to q
      const size_t a = size_t(pick(rng));
      const double d = dist(q, p[a]);
      const double t = r[a] * (1 + 1e-9 + 0.05 * u(rng) * u(rng));
      if (!(d > t)) continue;
      for (int c = 0; c < 3; ++c)
        q[size_t(c)] = p[a][size_t(c)] + (q[size_t(c)] - p[a][size_t(c)]) * (t / d);
    }
    if (!check(q)) return checked;
  }
  return checked;
}

template <size_t K>
size_t check_dimension(const Complex& c, const std::vector<std::array<int32_t, K>>& simplices,
                       const std::vector<std::array<int8_t, K>>& shifts,
                       const std::vector<uint8_t>& in_alpha, const std::vector<double>& value,
                       const std::array<double, 2>& g, std::mt19937_64& rng, int samples) {
  size_t checked = 0;
  for (size_t i = 0; i < simplices.size(); ++i) {
    if (in_alpha[i]) {
      EXPECT_EQ(value[i], kInf);
      continue;
    }
    const auto p = lifted_vertices(c, simplices[i], shifts[i]);
    std::array<double, K> r;
    for (size_t k = 0; k < K; ++k) r[k] = effective_radius(c, simplices[i][k]);
    checked += check_simplex(p, r, g, value[i], rng, samples);
    if (::testing::Test::HasFailure()) {
      ADD_FAILURE() << "dim " << K - 1 << " simplex " << i;
      return checked;
    }
  }
  return checked;
}

TEST(BallAwareFiltration, FreePointsAreNeverBelowTheValue) {
  std::mt19937_64 rng(99);
  size_t checked = 0;
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    const Complex c = test::shifted_complex(250, seed, seed == 3 ? 0.3 : 0.08);
    size_t shifted = 0;
    for (const auto& s : c.tetrahedron_shift) shifted += s[1] != 0 || s[2] != 0 || s[3] != 0;
    ASSERT_GT(shifted, 50u);  // the shifts matter
    for (const double angle : {90.0, 17.0, 200.0, 301.5}) {
      // Free here means outside the simplex's own vertex balls, which is what kBallAware
      // uses (kCovered uses more balls: test_cover_bounds checks it against all of them).
      const Filtration f = make_filtration(c, angle, 1.3, FiltrationValues::kBallAware);
      const auto g = potential_gradient(angle, 1.3);
      checked += check_dimension(c, c.edges, c.edge_shift, c.edge_in_alpha, f.value[1], g, rng, 24);
      checked += check_dimension(c, c.triangles, c.triangle_shift, c.triangle_in_alpha, f.value[2],
                                 g, rng, 24);
      checked += check_dimension(c, c.tetrahedra, c.tetrahedron_shift, c.tetrahedron_in_alpha,
                                 f.value[3], g, rng, 24);
      ASSERT_FALSE(HasFailure()) << "seed " << seed << " angle " << angle;
    }
  }
  EXPECT_GT(checked, 200000u);
}

TEST(BallAwareFiltration, FacesNeverBelowCofacesAndOrderIsTheDefinition) {
  for (uint64_t seed = 4; seed <= 6; ++seed) {
    const Complex c = test::shifted_complex(400, seed, 0.1);
    for (const double angle : {0.0, 90.0, 135.0, 333.0}) {
      const Filtration f = make_filtration(c, angle, 1.0);
      for (size_t e = 0; e < c.num_edges(); ++e)
        for (const int32_t v : c.edges[e]) ASSERT_GE(f.value[0][size_t(v)], f.value[1][e]);
      for (size_t t = 0; t < c.num_triangles(); ++t)
        for (const int32_t e : c.triangle_edges[t]) ASSERT_GE(f.value[1][size_t(e)], f.value[2][t]);
      for (size_t t = 0; t < c.num_tetrahedra(); ++t)
        for (const int32_t tr : c.tetrahedron_triangles[t])
          ASSERT_GE(f.value[2][size_t(tr)], f.value[3][t]);
      ASSERT_EQ(f.order, test::reference_order(f)) << "seed " << seed << " angle " << angle;
      const FiltrationPositions pos = filtration_positions(f);
      for (size_t t = 0; t < c.num_tetrahedra(); ++t)
        for (const int32_t tr : c.tetrahedron_triangles[t])
          ASSERT_LT(pos[2][size_t(tr)], pos[3][t]);
    }
  }
}

TEST(BallAwareFiltration, NeverBelowMinVertexAndOftenAbove) {
  size_t finite = 0, above = 0;
  for (uint64_t seed = 7; seed <= 9; ++seed) {
    const Complex c = test::shifted_complex(400, seed, 0.12, 0.9);
    for (const double angle : {90.0, 45.0, 250.0}) {
      const Filtration ball = make_filtration(c, angle, 2.0);
      const Filtration plain = make_filtration(c, angle, 2.0, FiltrationValues::kMinVertex);
      ASSERT_EQ(ball.value[0], plain.value[0]);
      for (int d = 1; d < 4; ++d) {
        ASSERT_EQ(ball.value[d].size(), plain.value[d].size());
        for (size_t i = 0; i < ball.value[d].size(); ++i) {
          ASSERT_GE(ball.value[d][i], plain.value[d][i]) << d << " " << i;
          if (plain.value[d][i] == kInf) {
            ASSERT_EQ(ball.value[d][i], kInf);
            continue;
          }
          ++finite;
          above += ball.value[d][i] > plain.value[d][i];
        }
      }
    }
  }
  EXPECT_GT(above, finite / 5) << above << " of " << finite;
}

TEST(BallAwareFiltration, IdenticalForOneAndTwoThreads) {
  const Complex c = test::shifted_complex(3000, 21, 0.05);
  Filtration one, two, again;
  {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 1);
    one = make_filtration(c, 123.0, 0.7);
  }
  {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 2);
    two = make_filtration(c, 123.0, 0.7);
    again = make_filtration(c, 123.0, 0.7);
  }
  for (const Filtration* f : {&two, &again}) {
    EXPECT_EQ(f->order, one.order);
    for (int d = 0; d < 4; ++d) EXPECT_EQ(f->value[d], one.value[d]);
  }
  EXPECT_EQ(one.order, test::reference_order(one));
}

TEST(BallAwareFiltration, ZeroRadiiGiveTheMinVertexRuleExactly) {
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    Complex c = test::shifted_complex(300, seed, 0.0);
    for (const bool quantize : {false, true}) {
      if (quantize) test::quantize_xy(c, 4);
      for (const double angle : {0.0, 90.0, 77.7}) {
        const Filtration a = make_filtration(c, angle, 1.0);
        const Filtration b = make_filtration(c, angle, 1.0, FiltrationValues::kMinVertex);
        for (int d = 0; d < 4; ++d) ASSERT_EQ(a.value[d], b.value[d]);
        ASSERT_EQ(a.order, b.order);
      }
    }
  }
  // Frame vertices are free: a radius stored on one is ignored.
  Complex c = test::shifted_complex(300, 5, 0.0);
  Complex framed = c;
  for (size_t v = 0; v < c.num_vertices(); ++v)
    if (c.vertex_sample[v] < 0) framed.vertex_radius[v] = 0.5;
  const Filtration a = make_filtration(c, 90, 1.0), b = make_filtration(framed, 90, 1.0);
  for (int d = 0; d < 4; ++d) EXPECT_EQ(a.value[d], b.value[d]);
}

TEST(BallAwareFiltration, SignedZeroTiesAndMassiveTies) {
  // Quantized to {-1, -0.5, 0, 0.5, 1}: at angle 180 vertices with x = 0 get P = -0 or +0,
  // which the order must treat as equal.
  Complex c = test::complex_from_points(test::random_points(500, 31, 2.0));
  for (auto& p : c.vertex_position) p[0] -= 1.0, p[1] -= 1.0;
  test::quantize_xy(c, 5, -1.0, 1.0);
  for (double& r : c.vertex_radius) r = 0.2;
  test::set_alpha_random_closure(c, 32, {0.5, 0.05, 0.05, 0.05});
  for (const double angle : {180.0, 90.0}) {
    for (const auto rule : {FiltrationValues::kBallAware, FiltrationValues::kMinVertex}) {
      const Filtration f = make_filtration(c, angle, 1.0, rule);
      ASSERT_EQ(f.order, test::reference_order(f)) << angle;
    }
  }
  size_t negative_zero = 0;
  const auto g = potential_gradient(180, 1.0);
  for (const auto& p : c.vertex_position)
    negative_zero += std::signbit(potential(g, p)) && potential(g, p) == 0;
  EXPECT_GT(negative_zero, 0u);
}

TEST(BallAwareFiltration, RejectsBadInput) {
  const Complex c = test::shifted_complex(100, 3, 0.05);
  Complex bad = c;
  bad.vertex_radius[4] = -1;
  EXPECT_THROW(make_filtration(bad, 0, 1), std::invalid_argument);
  bad.vertex_radius[4] = std::nan("");
  EXPECT_THROW(make_filtration(bad, 0, 1), std::invalid_argument);
  bad = c;
  bad.vertex_radius.pop_back();
  EXPECT_THROW(make_filtration(bad, 0, 1), std::invalid_argument);
  EXPECT_NO_THROW(make_filtration(bad, 0, 1, FiltrationValues::kMinVertex));  // needs no radii
  bad = c;
  bad.triangle_shift.pop_back();
  EXPECT_THROW(make_filtration(bad, 0, 1), std::invalid_argument);
  bad = c;
  bad.tetrahedron_triangles[0][2] = int32_t(c.num_triangles());
  EXPECT_THROW(make_filtration(bad, 0, 1), std::invalid_argument);
  bad = c;
  bad.period = kInf;
  EXPECT_THROW(make_filtration(bad, 0, 1), std::invalid_argument);
}

// ---- ball_aware_simplex_bound on single simplices ---------------------------------------

// A random simplex of K vertices: generic, or nearly degenerate (a sliver tetrahedron, a
// needle triangle, two nearly parallel edges at the lowest vertex).
template <size_t K>
std::array<P3, K> random_simplex(std::mt19937_64& rng, int kind) {
  std::normal_distribution<double> n(0.0, 1.0);
  std::array<P3, K> p;
  for (auto& q : p) q = {n(rng), n(rng), n(rng)};
  if (kind == 1 && K >= 3) {  // squash towards the plane of the first three vertices
    for (auto& q : p) q[2] *= 1e-7;
  } else if (kind == 2 && K >= 3) {  // vertex 2 close to the line of vertices 0 and 1
    for (int c = 0; c < 3; ++c)
      p[2][size_t(c)] = p[0][size_t(c)] + 0.7 * (p[1][size_t(c)] - p[0][size_t(c)]) + 1e-8 * n(rng);
  } else if (kind == 3 && K == 4) {  // v0 nearly in the plane of the opposite face, inside it
    P3 m{0, 0, 0};
    for (size_t k = 1; k < 4; ++k)
      for (int c = 0; c < 3; ++c) m[size_t(c)] += p[k][size_t(c)] / 3;
    p[0] = {m[0], m[1], m[2] + 1e-6};
  }
  return p;
}

template <size_t K>
void check_bound_against_sampling(int kind, double& worst_gap, size_t& tight, size_t& cases) {
  std::mt19937_64 rng(1000 + K * 10 + size_t(kind));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::exponential_distribution<double> ex(1.0);
  for (int trial = 0; trial < 150; ++trial) {
    const auto p = random_simplex<K>(rng, kind);
    const auto g = potential_gradient(360 * u(rng), 0.5 + u(rng));
    std::array<double, K> pot, rad;
    for (size_t k = 0; k < K; ++k) {
      pot[k] = potential(g, p[k]);
      rad[k] = 0.3 + 0.5 * u(rng);
    }
    const double b = ball_aware_simplex_bound(p.data(), pot.data(), rad.data(), int(K), g);
    const size_t i0 = size_t(std::min_element(pot.begin(), pot.end()) - pot.begin());
    ASSERT_GE(b, pot[i0]);
    // Sample sigma minus the open ball of v0, densely on the sphere |q - v0| = r0.
    double lowest = kInf;
    for (int s = 0; s < 4000; ++s) {
      std::array<double, K> w;
      double sum = 0;
      for (size_t k = 0; k < K; ++k) sum += (w[k] = ex(rng));
      if (s % 2) sum -= w[i0], w[i0] = 0;  // odd samples: a ray towards the opposite face
      P3 q{0, 0, 0};
      for (size_t k = 0; k < K; ++k)
        for (int c = 0; c < 3; ++c) q[size_t(c)] += w[k] / sum * p[k][size_t(c)];
      const double d = dist(q, p[i0]);
      if (d < rad[i0]) continue;
      // q, and the point of the same ray at distance r0 (in sigma by convexity).
      P3 on{0, 0, 0};
      for (int c = 0; c < 3; ++c)
        on[size_t(c)] = p[i0][size_t(c)] + (q[size_t(c)] - p[i0][size_t(c)]) * (rad[i0] / d);
      for (const P3& x : {q, on}) {
        if (dist(x, p[i0]) < rad[i0]) continue;
        const double px = potential(g, x);
        ASSERT_GE(px, b - 1e-12 * (1 + std::fabs(b)))
            << "K " << K << " kind " << kind << " trial " << trial;
        lowest = std::min(lowest, px);
      }
    }
    if (lowest == kInf) continue;
    ++cases;
    const double scale = rad[i0] * std::hypot(g[0], g[1]);
    worst_gap = std::max(worst_gap, (lowest - b) / scale);
    tight += lowest - b <= 0.02 * scale;
  }
}

TEST(BallAwareBound, SoundAndTightAgainstDenseSampling) {
  double worst_gap = 0;
  size_t tight = 0, cases = 0;
  check_bound_against_sampling<2>(0, worst_gap, tight, cases);
  check_bound_against_sampling<3>(0, worst_gap, tight, cases);
  check_bound_against_sampling<4>(0, worst_gap, tight, cases);
  // Tightness on generic simplices: the sampled minimum is an upper estimate of the true one.
  EXPECT_GT(tight, cases * 8 / 10) << tight << " of " << cases << ", worst gap " << worst_gap;
  // Nearly degenerate simplices: soundness only.
  for (int kind = 1; kind <= 3; ++kind) {
    check_bound_against_sampling<3>(kind, worst_gap, tight, cases);
    check_bound_against_sampling<4>(kind, worst_gap, tight, cases);
  }
}

TEST(BallAwareBound, ClosedFormCases) {
  const std::array<double, 2> g{0, 1};  // P = y
  // Edge straight up from v0 with radius 0.25: P >= 0.25 beyond the ball; v1 at y = 1.
  {
    const P3 p[2] = {{0, 0, 0}, {0, 1, 0}};
    const double pot[2] = {0, 1}, rad[2] = {0.25, 0};
    EXPECT_NEAR(ball_aware_simplex_bound(p, pot, rad, 2, g), 0.25, 1e-9);
  }
  // Edge at 45 degrees: r0 * cos 45.
  {
    const P3 p[2] = {{0, 0, 0}, {1, 1, 0}};
    const double pot[2] = {0, 1}, rad[2] = {0.5, 0};
    EXPECT_NEAR(ball_aware_simplex_bound(p, pot, rad, 2, g), 0.5 * std::sqrt(0.5), 1e-9);
  }
  // A big ball: capped by the other vertex.
  {
    const P3 p[2] = {{0, 0, 0}, {0, 1, 0}};
    const double pot[2] = {0, 1}, rad[2] = {5, 0};
    EXPECT_EQ(ball_aware_simplex_bound(p, pot, rad, 2, g), 1.0);
  }
  // Triangle whose cone contains the horizontal direction: no gain (-proj inside the cone
  // would be downhill; here the cone spans from +x to +y, minimum at +x, value 0).
  {
    const P3 p[3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    const double pot[3] = {0, 0, 1}, rad[3] = {0.5, 0, 0};
    EXPECT_EQ(ball_aware_simplex_bound(p, pot, rad, 3, g), 0.0);
  }
  // Triangle in the plane x = 0 with rays (0, 1, 1) and (0, 1, -1): minimum 0.5 cos 45.
  {
    const P3 p[3] = {{0, 0, 0}, {0, 1, 1}, {0, 1, -1}};
    const double pot[3] = {0, 1, 1}, rad[3] = {0.5, 0, 0};
    EXPECT_NEAR(ball_aware_simplex_bound(p, pot, rad, 3, g), 0.5 * std::sqrt(0.5), 1e-9);
  }
  // Triangle whose plane is tilted so the in-plane steepest descent is inside the cone:
  // vertices below v0 are impossible (v0 lowest), so use g pointing into the plane instead.
  // g = (0, 1), plane spanned by (1, 1, 0) and (-1, 1, 0): minimum at the rays, 0.5 cos 45.
  {
    const P3 p[3] = {{0, 0, 0}, {1, 1, 0}, {-1, 1, 0}};
    const double pot[3] = {0, 1, 1}, rad[3] = {0.5, 0, 0};
    EXPECT_NEAR(ball_aware_simplex_bound(p, pot, rad, 3, g), 0.5 * std::sqrt(0.5), 1e-9);
  }
  // Tetrahedron with a straight-up cone around +y: minimum at the three rays.
  {
    const P3 p[4] = {{0, 0, 0}, {0.1, 1, 0}, {-0.05, 1, 0.09}, {-0.05, 1, -0.09}};
    const double pot[4] = {0, 1, 1, 1}, rad[4] = {0.5, 0, 0, 0};
    const double b = ball_aware_simplex_bound(p, pot, rad, 4, g);
    double expect = kInf;
    for (int k = 1; k < 4; ++k) expect = std::min(expect, 0.5 * p[k][1] / dist(p[k], p[0]));
    EXPECT_NEAR(b, expect, 1e-9);
    EXPECT_LE(b, expect);
  }
  // No radius: the min-vertex value, bit for bit.
  {
    const P3 p[4] = {{0, 0.3, 0}, {0.1, 1, 0}, {-0.05, 1, 0.09}, {-0.05, 1, -0.09}};
    const double pot[4] = {0.3, 1, 1, 1}, rad[4] = {0, 0.4, 0.4, 0.4};
    EXPECT_EQ(ball_aware_simplex_bound(p, pot, rad, 4, g), 0.3);
  }
}

}  // namespace
}  // namespace ebcs
