// Penetration depth of convex pairs: the "exact" backend against a brute-force direction sweep
// and a separation property; the "libccd" backend never above "exact" and rarely 0.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

#include "common/collision/collision_checker.h"
#include "common/collision/depth_backends.h"
#include "support/collision_test_util.h"

namespace ebcs {
namespace {

using test::overlap_along;
using test::random_convex;
using test::rect;
using test::translated;

// A random pair of convex polygons that overlap (rejection sampling), at a random scale and
// position (coordinates up to ~20, like placed parts).
std::pair<ConvexPiece, ConvexPiece> random_overlapping_pair(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (;;) {
    const double scale = std::pow(10.0, -1.0 + 2.0 * u(rng));
    const Vec2 c{20 * (u(rng) - 0.5), 20 * (u(rng) - 0.5)};
    const double sb = scale * (0.2 + 2 * u(rng));
    ConvexPiece a = random_convex(rng, c, scale);
    const Vec2 off{1.5 * scale * (u(rng) - 0.5), 1.5 * scale * (u(rng) - 0.5)};
    ConvexPiece b = random_convex(rng, c + off, sb);
    if (convex_interiors_overlap(a, b)) return {a, b};
  }
}

double max_abs_coord(const ConvexPiece& a, const ConvexPiece& b) {
  double m = 0;
  for (const auto* p : {&a, &b})
    for (const Vec2& v : p->vertices) m = std::max({m, std::fabs(v.x), std::fabs(v.y)});
  return m;
}

TEST(PenetrationDepth, BackendFactory) {
  EXPECT_EQ(depth_backend_names(), (std::vector<std::string>{"exact", "libccd"}));
  EXPECT_STREQ(make_depth_backend("exact")->name(), "exact");
  EXPECT_STREQ(make_depth_backend("libccd")->name(), "libccd");
  try {
    make_depth_backend("mpr");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("mpr"), std::string::npos) << msg;
    EXPECT_NE(msg.find("exact"), std::string::npos) << msg;
    EXPECT_NE(msg.find("libccd"), std::string::npos) << msg;
  }
  EXPECT_STREQ(make_depth_backend(kDefaultDepthBackend)->name(), kDefaultDepthBackend);
}

TEST(PenetrationDepth, KnownCases) {
  for (const std::string& name : depth_backend_names()) {
    SCOPED_TRACE(name);
    const auto be = make_depth_backend(name);
    const double tol = name == "exact" ? 1e-15 : 1e-9;
    const ConvexPiece sq = rect(0, 0, 1, 1);
    // Shifted by 0.3 in x: depth 0.7 (push it right), not 1 (up/down).
    EXPECT_NEAR(be->depth(sq, rect(0.3, 0, 1.3, 1)), 0.7, tol);
    EXPECT_LE(be->depth(sq, rect(0.3, 0, 1.3, 1)), 0.7 + 1e-15);
    // Shifted diagonally by (0.8, 0.9): depth min(0.2, 0.1) = 0.1.
    EXPECT_NEAR(be->depth(sq, rect(0.8, 0.9, 1.8, 1.9)), 0.1, tol);
    // Nested: unit square in the middle of a 3x3 square must travel 2 to get out.
    EXPECT_NEAR(be->depth(rect(-1, -1, 2, 2), sq), 2.0, tol);
    EXPECT_NEAR(be->depth(sq, rect(-1, -1, 2, 2)), 2.0, tol);
    // Thin bar across a square: depth is the bar's thickness 0.1 (push it up or down) only if
    // the square is the bar... here the bar (10 long, 0.1 thick) crosses the square's middle.
    EXPECT_NEAR(be->depth(sq, rect(-5, 0.45, 5, 0.55)), 0.55, tol);
    // Triangle poking into a square by 0.25 from below: its tip enters, depth 0.25.
    const ConvexPiece tri = test::make_piece({{0.2, -1}, {0.8, -1}, {0.5, 0.25}});
    EXPECT_NEAR(be->depth(sq, tri), 0.25, tol);
    // Touching and separated pairs: 0.
    EXPECT_EQ(be->depth(sq, rect(1, 0, 2, 1)), 0.0);
    EXPECT_EQ(be->depth(sq, rect(1, 1, 2, 2)), 0.0);
    EXPECT_EQ(be->depth(sq, rect(3, 0, 4, 1)), 0.0);
  }
}

// (1) libccd never above exact; rarely 0 on overlapping pairs.
TEST(PenetrationDepth, LibccdNeverExceedsExact) {
  std::mt19937_64 rng(12345);
  const auto exact = make_depth_backend("exact");
  const auto ccd = make_depth_backend("libccd");
  const int kPairs = 100000;
  int zeros = 0, worse_than_1e6 = 0;
  double max_excess = -INFINITY, sum_rel_err = 0, max_rel_err = 0;
  for (int i = 0; i < kPairs; ++i) {
    const auto [a, b] = random_overlapping_pair(rng);
    const double e = exact->depth(a, b);
    const double c = ccd->depth(a, b);
    ASSERT_GT(e, 0.0);
    ASSERT_LE(c, e * (1 + 1e-9)) << "pair " << i << ": libccd " << c << " > exact " << e;
    max_excess = std::max(max_excess, (c - e) / e);
    if (c == 0) ++zeros;
    const double rel = (e - c) / e;
    sum_rel_err += rel;
    max_rel_err = std::max(max_rel_err, rel);
    if (rel > 1e-6) ++worse_than_1e6;
  }
  std::printf(
      "libccd vs exact on %d overlapping pairs: zeros %d (%.3f%%), max (c-e)/e %.3g, "
      "mean (e-c)/e %.3g, max (e-c)/e %.3g, pairs with (e-c)/e > 1e-6: %d\n",
      kPairs, zeros, 100.0 * zeros / kPairs, max_excess, sum_rel_err / kPairs, max_rel_err,
      worse_than_1e6);
  EXPECT_LT(zeros, kPairs / 100);
}

// Symmetric, axis-aligned and grid-aligned pairs (ties in every support query, the origin on
// symmetry planes of the Minkowski difference): libccd stays sound and rarely reports 0.
TEST(PenetrationDepth, LibccdOnStructuredPairs) {
  std::mt19937_64 rng(2024);
  std::uniform_int_distribution<int> g(-8, 8);
  std::uniform_int_distribution<int> turn(0, 7);
  const auto exact = make_depth_backend("exact");
  const auto ccd = make_depth_backend("libccd");
  int pairs = 0, zeros = 0;
  while (pairs < 20000) {
    int x0 = g(rng), x1 = g(rng), y0 = g(rng), y1 = g(rng);
    int u0 = g(rng), u1 = g(rng), v0 = g(rng), v1 = g(rng);
    if (x0 == x1 || y0 == y1 || u0 == u1 || v0 == v1) continue;
    ConvexPiece a = rect(0.25 * std::min(x0, x1), 0.25 * std::min(y0, y1), 0.25 * std::max(x0, x1),
                         0.25 * std::max(y0, y1));
    ConvexPiece b = rect(0.25 * std::min(u0, u1), 0.25 * std::min(v0, v1), 0.25 * std::max(u0, u1),
                         0.25 * std::max(v0, v1));
    // Half the pairs: b turned by a multiple of 45 degrees about the origin.
    if (pairs % 2) {
      const double t = turn(rng) * M_PI / 4, c = std::cos(t), s = std::sin(t);
      std::vector<Vec2> v;
      for (const Vec2& p : b.vertices) v.push_back({c * p.x - s * p.y, s * p.x + c * p.y});
      b = test::make_piece(v);
    }
    if (!convex_interiors_overlap(a, b)) continue;
    ++pairs;
    const double e = exact->depth(a, b), c = ccd->depth(a, b);
    ASSERT_LE(c, e * (1 + 1e-9)) << "pair " << pairs;
    // Pairs whose interiors overlap only at rounding level (45-degree turns) have depth ~0.
    if (c == 0 && e > 1e-9) ++zeros;
  }
  std::printf("libccd on %d structured overlapping pairs: zeros where exact > 1e-9: %d (%.3f%%)\n",
              pairs, zeros, 100.0 * zeros / pairs);
  EXPECT_LT(zeros, pairs / 100);
}

// The brute-force depth: min over directions of the support overlap, sampled on a fine circle
// and refined by ternary search around every sampled local minimum. An upper bound converging
// from above.
double brute_force_depth(const ConvexPiece& a, const ConvexPiece& b, int directions) {
  auto h = [&](double t) { return overlap_along(a, b, {std::cos(t), std::sin(t)}); };
  const double step = 2 * M_PI / directions;
  std::vector<double> vals(directions);
  for (int i = 0; i < directions; ++i) vals[i] = h(i * step);
  double best = INFINITY;
  for (int i = 0; i < directions; ++i) {
    const double prev = vals[(i + directions - 1) % directions];
    const double next = vals[(i + 1) % directions];
    best = std::min(best, vals[i]);
    if (vals[i] > prev || vals[i] > next) continue;  // not a sampled local minimum
    double lo = (i - 1) * step, hi = (i + 1) * step;
    for (int it = 0; it < 200 && hi - lo > 1e-16; ++it) {
      const double m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3;
      if (h(m1) < h(m2))
        hi = m2;
      else
        lo = m1;
    }
    best = std::min(best, h(0.5 * (lo + hi)));
  }
  return best;
}

// (2) exact matches the brute-force sweep.
TEST(PenetrationDepth, ExactMatchesBruteForceSweep) {
  std::mt19937_64 rng(777);
  const int kPairs = 300;
  double max_gap = 0;
  for (int i = 0; i < kPairs; ++i) {
    const auto [a, b] = random_overlapping_pair(rng);
    const double e = exact_penetration_depth(a, b);
    const double bf = brute_force_depth(a, b, 20000);
    const double scale = max_abs_coord(a, b);
    ASSERT_LE(e, bf + 1e-12 * scale) << "pair " << i;
    EXPECT_LE(bf - e, 1e-10 * scale) << "pair " << i << " exact " << e << " brute " << bf;
    max_gap = std::max(max_gap, (bf - e) / scale);
  }
  std::printf("exact vs brute-force sweep on %d pairs: max (brute - exact)/scale %.3g\n", kPairs,
              max_gap);
}

// (3) Moving b by the depth along the returned direction makes the pair touch (and a hair more
// separates them); moving it by 0.999 * depth in any direction leaves them overlapping.
TEST(PenetrationDepth, DepthIsTheMinimalSeparatingTranslation) {
  std::mt19937_64 rng(4242);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int kPairs = 2000, kDirs = 64;
  for (int i = 0; i < kPairs; ++i) {
    const auto [a, b] = random_overlapping_pair(rng);
    Vec2 dir;
    const double d = exact_penetration_depth(a, b, &dir);
    ASSERT_GT(d, 0.0);
    ASSERT_NEAR(dot(dir, dir), 1.0, 1e-12);
    const double scale = max_abs_coord(a, b);
    const ConvexPiece moved = translated(b, d * dir);
    EXPECT_LE(exact_penetration_depth(a, moved), 1e-12 * scale) << "pair " << i;
    EXPECT_FALSE(convex_interiors_overlap(a, translated(b, (d * (1 + 1e-9) + 1e-12 * scale) * dir)))
        << "pair " << i;
    EXPECT_TRUE(convex_interiors_overlap(a, translated(b, 0.999 * d * dir))) << "pair " << i;
    for (int k = 0; k < kDirs; ++k) {
      const double t = 2 * M_PI * u(rng);
      const Vec2 w{std::cos(t), std::sin(t)};
      ASSERT_TRUE(convex_interiors_overlap(a, translated(b, 0.999 * d * w)))
          << "pair " << i << " direction " << t;
    }
  }
}

// Depth is translation invariant and symmetric.
TEST(PenetrationDepth, SymmetricAndTranslationInvariant) {
  std::mt19937_64 rng(99);
  for (int i = 0; i < 2000; ++i) {
    const auto [a, b] = random_overlapping_pair(rng);
    const double e = exact_penetration_depth(a, b);
    const double scale = max_abs_coord(a, b);
    EXPECT_NEAR(exact_penetration_depth(b, a), e, 1e-13 * scale);
    const Vec2 t{3.25, -1.5};
    EXPECT_NEAR(exact_penetration_depth(translated(a, t), translated(b, t)), e,
                1e-13 * (scale + 4));
  }
}

}  // namespace
}  // namespace ebcs
