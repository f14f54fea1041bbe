// Exact interior overlap of convex polygons: touching is not overlap, tiny overlaps are,
// degenerate input is handled, and random pairs agree with independent float checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "common/collision/collision_checker.h"
#include "common/collision/depth_backends.h"
#include "support/collision_test_util.h"

namespace ebcs {
namespace {

using test::make_piece;
using test::rect;

bool overlap_both_ways(const ConvexPiece& a, const ConvexPiece& b) {
  const bool ab = convex_interiors_overlap(a, b);
  EXPECT_EQ(ab, convex_interiors_overlap(b, a)) << "asymmetric answer";
  return ab;
}

TEST(Overlap, TouchingIsNotOverlap) {
  const ConvexPiece sq = rect(0, 0, 1, 1);
  EXPECT_FALSE(overlap_both_ways(sq, rect(1, 0, 2, 1)));      // shared edge
  EXPECT_FALSE(overlap_both_ways(sq, rect(1, 0.5, 2, 1.5)));  // partly shared edge
  EXPECT_FALSE(overlap_both_ways(sq, rect(1, 1, 2, 2)));      // shared vertex
  EXPECT_FALSE(overlap_both_ways(sq, rect(0, 1, 1, 2)));      // shared top edge
  EXPECT_FALSE(overlap_both_ways(sq, rect(2, 2, 3, 3)));      // apart
  // A triangle whose vertex touches the square's edge from outside.
  EXPECT_FALSE(overlap_both_ways(sq, make_piece({{0.5, 1}, {1, 2}, {0, 2}})));
  // Diamond touching the square's corner with its own corner.
  EXPECT_FALSE(overlap_both_ways(sq, make_piece({{2, 1}, {3, 2}, {2, 3}, {1, 2}})));
}

TEST(Overlap, OverlappingAndNested) {
  const ConvexPiece sq = rect(0, 0, 1, 1);
  EXPECT_TRUE(overlap_both_ways(sq, rect(0.5, 0.5, 1.5, 1.5)));
  EXPECT_TRUE(overlap_both_ways(sq, rect(0.25, 0.25, 0.75, 0.75)));  // nested
  EXPECT_TRUE(overlap_both_ways(sq, rect(-1, -1, 2, 2)));            // contains
  EXPECT_TRUE(overlap_both_ways(sq, sq));                            // identical
  EXPECT_TRUE(overlap_both_ways(sq, rect(-5, 0.4, 5, 0.6)));  // crossing bar, no vertex inside
  // Vertex touching from inside the other polygon's edge line but entering it.
  EXPECT_TRUE(overlap_both_ways(sq, make_piece({{0.5, 0.9}, {1, 2}, {0, 2}})));
}

TEST(Overlap, TinyOverlaps) {
  const ConvexPiece sq = rect(0, 0, 1, 1);
  const double e = 1e-12;
  EXPECT_TRUE(overlap_both_ways(sq, rect(1 - e, 0, 2, 1)));
  EXPECT_FALSE(overlap_both_ways(sq, rect(1 + e, 0, 2, 1)));
  EXPECT_TRUE(overlap_both_ways(sq, rect(1 - e, 1 - e, 2, 2)));  // corner by 1e-12 both ways
  EXPECT_FALSE(overlap_both_ways(sq, rect(1 - e, 1, 2, 2)));     // overlap in x only
  // The smallest possible: one ulp below 1.
  const double below = std::nextafter(1.0, 0.0);
  EXPECT_TRUE(overlap_both_ways(sq, rect(below, 0, 2, 1)));
  // A triangle tip entering the square's top edge by 1e-15 at x = 1/3.
  EXPECT_TRUE(overlap_both_ways(sq, make_piece({{0, 2}, {1.0 / 3, 1 - 1e-15}, {1, 2}})));
  EXPECT_FALSE(overlap_both_ways(sq, make_piece({{0, 2}, {1.0 / 3, 1}, {1, 2}})));
}

TEST(Overlap, DegenerateInput) {
  const ConvexPiece sq = rect(0, 0, 1, 1);
  // Repeated vertices: the zero-length edge must not count as a separating edge.
  const ConvexPiece dup = make_piece({{0.5, 0.5}, {0.5, 0.5}, {2, 0.5}, {2, 2}, {0.5, 2}});
  EXPECT_TRUE(overlap_both_ways(sq, dup));
  const ConvexPiece dup_all =
      make_piece({{0.5, 0.5}, {0.5, 0.5}, {2, 0.5}, {2, 0.5}, {2, 2}, {2, 2}, {0.5, 2}, {0.5, 2}});
  EXPECT_TRUE(overlap_both_ways(sq, dup_all));
  EXPECT_FALSE(overlap_both_ways(rect(1, 0, 2, 1), make_piece({{0, 0}, {1, 0}, {1, 0}, {1, 1}})));
  // Collinear vertices on the edges.
  const ConvexPiece col = make_piece({{1, 0}, {1.5, 0}, {2, 0}, {2, 1}, {1.5, 1}, {1, 1}});
  EXPECT_FALSE(overlap_both_ways(sq, col));
  EXPECT_TRUE(overlap_both_ways(sq, test::translated(col, {-0.1, 0})));
  // Zero-area "polygons" (segments, points, fewer than 3 vertices) overlap nothing.
  EXPECT_FALSE(overlap_both_ways(sq, make_piece({{-1, 0.5}, {0.5, 0.5}, {2, 0.5}})));
  EXPECT_FALSE(overlap_both_ways(sq, make_piece({{-1, -1}, {2, 2}, {0.5, 0.5}, {-1, -1}})));
  EXPECT_FALSE(overlap_both_ways(sq, make_piece({{0.5, 0.5}, {0.5, 0.5}, {0.5, 0.5}})));
  EXPECT_FALSE(overlap_both_ways(sq, make_piece({{0, 0}, {1, 1}})));
  EXPECT_FALSE(overlap_both_ways(sq, ConvexPiece{}));
  // Near-degenerate slivers: a needle 1e-13 thick through the square overlaps it; the same
  // needle lying on the square's edge line from outside does not.
  EXPECT_TRUE(overlap_both_ways(sq, make_piece({{-1, 0.5}, {2, 0.5}, {2, 0.5 + 1e-13}})));
  EXPECT_FALSE(overlap_both_ways(sq, make_piece({{-1, 1}, {2, 1}, {2, 1 + 1e-13}})));
  EXPECT_TRUE(overlap_both_ways(sq, make_piece({{-1, 1 - 1e-13}, {2, 1 - 1e-13}, {2, 1}})));
  // Two slivers crossing each other, and two parallel ones sharing a line.
  const ConvexPiece s1 = make_piece({{0, 0}, {10, 1e-9}, {10, 2e-9}});
  const ConvexPiece s2 = make_piece({{5, -1}, {5 + 1e-9, -1}, {5, 1}});
  EXPECT_TRUE(overlap_both_ways(s1, s2));
  EXPECT_FALSE(overlap_both_ways(make_piece({{0, 0}, {10, 0}, {10, 1e-9}}),
                                 make_piece({{0, 0}, {10, -1e-9}, {10, 0}})));
}

// Random pairs: the exact answer must agree with clear-cut float evidence either way.
TEST(Overlap, RandomPairsAgreeWithSamplingAndSeparation) {
  std::mt19937_64 rng(31337);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int overlapping = 0, separated = 0, witnessed = 0;
  for (int i = 0; i < 20000; ++i) {
    const double scale = std::pow(10.0, -1.0 + 2.0 * u(rng));
    const Vec2 c{10 * (u(rng) - 0.5), 10 * (u(rng) - 0.5)};
    const ConvexPiece a = test::random_convex(rng, c, scale);
    const ConvexPiece b =
        test::random_convex(rng, c + Vec2{3 * scale * (u(rng) - 0.5), 3 * scale * (u(rng) - 0.5)},
                            scale * (0.2 + u(rng)));
    const bool ov = overlap_both_ways(a, b);
    (ov ? overlapping : separated)++;
    const double margin = 1e-9 * scale;
    // Float SAT: a clearly positive minimum overlap means overlap; a clearly separating axis
    // means none.
    double min_ov = INFINITY;
    for (const ConvexPiece* p : {&a, &b}) {
      const size_t n = p->vertices.size();
      for (size_t k = 0; k < n; ++k) {
        const Vec2 e = p->vertices[(k + 1) % n] - p->vertices[k];
        const double len = std::sqrt(dot(e, e));
        const Vec2 nrm{e.y / len, -e.x / len};
        min_ov = std::min({min_ov, test::overlap_along(a, b, nrm), test::overlap_along(b, a, nrm)});
      }
    }
    if (min_ov > margin) {
      EXPECT_TRUE(ov) << "pair " << i << " min overlap " << min_ov;
    }
    if (min_ov < -margin) {
      EXPECT_FALSE(ov) << "pair " << i << " min overlap " << min_ov;
    }
    // Sampling: a point clearly inside both proves overlap.
    bool found = false;
    const BBox bb = a.box;
    for (int k = 0; k < 200 && !found; ++k) {
      const Vec2 x{bb.xmin + u(rng) * (bb.xmax - bb.xmin), bb.ymin + u(rng) * (bb.ymax - bb.ymin)};
      found = test::clearly_inside(a, x, margin) && test::clearly_inside(b, x, margin);
    }
    if (found) {
      ++witnessed;
      EXPECT_TRUE(ov) << "pair " << i << ": a sample point lies inside both";
    }
    // Exact depth is positive exactly on the overlapping pairs (away from rounding level).
    const double d = exact_penetration_depth(a, b);
    if (!ov) {
      EXPECT_EQ(d, 0.0) << "pair " << i;
    }
    if (ov && min_ov > margin) {
      EXPECT_GT(d, 0.0) << "pair " << i;
    }
  }
  EXPECT_GT(overlapping, 2000);
  EXPECT_GT(separated, 2000);
  EXPECT_GT(witnessed, 1000);
}

// Touching pairs built exactly: b is a copy of a's edge reflected outward (shares the edge).
TEST(Overlap, RandomSharedEdgesTouchOnly) {
  std::mt19937_64 rng(5);
  for (int i = 0; i < 5000; ++i) {
    const ConvexPiece a = test::random_convex(rng, {0, 0}, 1.0);
    const size_t n = a.vertices.size();
    const size_t k = i % n;
    const Vec2 p = a.vertices[k], q = a.vertices[(k + 1) % n];
    // A triangle on the outer side of edge pq sharing it (reversed, to stay CCW), with its apex
    // displaced by an outward normal built from the same doubles.
    const Vec2 apex{0.5 * (p.x + q.x) + (q.y - p.y), 0.5 * (p.y + q.y) - (q.x - p.x)};
    const ConvexPiece b = make_piece({q, p, apex});
    EXPECT_FALSE(overlap_both_ways(a, b)) << "pair " << i;
    // Pushing the shared edge in by a hair makes them overlap.
    const Vec2 in{-(q.y - p.y) * 1e-9, (q.x - p.x) * 1e-9};
    EXPECT_TRUE(overlap_both_ways(a, test::translated(b, in))) << "pair " << i;
  }
}

// The checker lets a depth settle overlap without the exact test (depth_settles_overlap):
// only on pairs whose interiors overlap. Random pairs near and far from the origin, pairs
// sharing an edge (their float depth can come out a few ulps above 0), and the same pushed
// in by a hair; deep overlaps are settled.
TEST(Overlap, DepthSettlesOnlyOverlappingPairs) {
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int settled = 0, touching_positive = 0;
  double worst = 0;  // the largest float depth of a touching pair, over the coordinates' size
  auto check = [&](const ConvexPiece& a, const ConvexPiece& b) {
    const double d = exact_penetration_depth(a, b);
    if (!CollisionChecker::depth_settles_overlap(d, a, b)) return false;
    EXPECT_TRUE(overlap_both_ways(a, b))
        << "depth " << d << " settled a pair that does not overlap";
    ++settled;
    return true;
  };
  for (int i = 0; i < 20000; ++i) {
    const double far = std::pow(10.0, 6 * u(rng));  // coordinates up to 1e6
    const double scale = std::pow(10.0, -1.0 + 2.0 * u(rng));
    const Vec2 c{far * (u(rng) - 0.5), far * (u(rng) - 0.5)};
    const ConvexPiece a = test::random_convex(rng, c, scale);
    const ConvexPiece b =
        test::random_convex(rng, c + Vec2{3 * scale * (u(rng) - 0.5), 3 * scale * (u(rng) - 0.5)},
                            scale * (0.2 + u(rng)));
    check(a, b);
    // b sharing one of a's edges, outside it: touching, never settled.
    const size_t n = a.vertices.size(), k = size_t(i) % n;
    const Vec2 p = a.vertices[k], q = a.vertices[(k + 1) % n];
    const Vec2 apex{0.5 * (p.x + q.x) + (q.y - p.y), 0.5 * (p.y + q.y) - (q.x - p.x)};
    const ConvexPiece t = make_piece({q, p, apex});
    const double dt = exact_penetration_depth(a, t);
    touching_positive += dt > 0;
    const BBox& ab = a.box;
    const BBox& tb = t.box;
    worst =
        std::max(worst, dt / std::max({std::fabs(ab.xmin), std::fabs(ab.xmax), std::fabs(ab.ymin),
                                       std::fabs(ab.ymax), std::fabs(tb.xmin), std::fabs(tb.xmax),
                                       std::fabs(tb.ymin), std::fabs(tb.ymax)}));
    EXPECT_FALSE(check(a, t)) << "pair " << i << ": a touching pair was settled";
    check(a, test::translated(t, {-(q.y - p.y) * 1e-9, (q.x - p.x) * 1e-9}));
  }
  EXPECT_GT(settled, 5000);
  // Deep overlaps are settled, wherever they are.
  for (double at : {0.0, 1e3, 1e6}) {
    const ConvexPiece sq = rect(at, at, at + 1, at + 1);
    EXPECT_TRUE(check(sq, rect(at + 0.5, at + 0.5, at + 1.5, at + 1.5))) << at;
  }
  // A pair 1e-13 deep is left to the exact test.
  const ConvexPiece sq = rect(0, 0, 1, 1);
  EXPECT_FALSE(CollisionChecker::depth_settles_overlap(
      exact_penetration_depth(sq, rect(1 - 1e-13, 0, 2, 1)), sq, rect(1 - 1e-13, 0, 2, 1)));
  // Touching pairs do come out with a positive float depth, of a few ulps of the coordinates:
  // the margin is far above them.
  EXPECT_GT(touching_positive, 1000);
  EXPECT_LT(worst, 1e-3 * CollisionChecker::kOverlapSettledBy);
}

// The boxes bound the exact depth from above (what penetration_depth and depth_and_clearance
// skip a pair by): random pairs near and far from the origin, and pairs where one contains
// the other, whose depth exceeds the boxes' common part (a bound by that part fails here).
TEST(Overlap, BoxesBoundTheDepth) {
  std::mt19937_64 rng(78);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int overlapping = 0, beyond_common_part = 0;
  for (int i = 0; i < 20000; ++i) {
    const double far = std::pow(10.0, 6 * u(rng));
    const double scale = std::pow(10.0, -1.0 + 2.0 * u(rng));
    const Vec2 c{far * (u(rng) - 0.5), far * (u(rng) - 0.5)};
    const ConvexPiece a = test::random_convex(rng, c, scale);
    const double s = i % 2 ? 0.1 + 0.3 * u(rng) : 0.2 + u(rng);  // odd: b small, often inside
    const ConvexPiece b = test::random_convex(
        rng, c + Vec2{scale * (u(rng) - 0.5), scale * (u(rng) - 0.5)}, scale * s);
    if (!a.box.overlaps(b.box)) continue;
    const double d = exact_penetration_depth(a, b);
    overlapping += d > 0;
    ASSERT_LE(d, CollisionChecker::depth_upper_bound(a, b)) << "pair " << i;
    const double common =
        std::min(std::min(a.box.xmax, b.box.xmax) - std::max(a.box.xmin, b.box.xmin),
                 std::min(a.box.ymax, b.box.ymax) - std::max(a.box.ymin, b.box.ymin));
    beyond_common_part += d > common;
  }
  EXPECT_GT(overlapping, 5000);
  EXPECT_GT(beyond_common_part, 100);
}

// The maxima skip pairs by that bound and stay those of every pair's depth (pair_depths
// skips none): several part pieces, large ones among them (stand-ins), in a gripper of several.
TEST(Overlap, MaximaOfTheDepthSkipNoPairThatRaisesThem) {
  std::vector<ConvexPiece> part, gripper;
  std::vector<Vec2> ring;
  for (int k = 0; k < 300; ++k)
    ring.push_back({0.8 * std::cos(2 * M_PI * k / 300), 0.5 * std::sin(2 * M_PI * k / 300)});
  part.push_back(make_piece(ring));
  part.push_back(rect(0.5, -0.2, 1.6, 0.2));
  part.push_back(rect(-1.4, -0.1, -0.6, 0.6));
  gripper = {rect(1, -1, 3, 1), rect(-3, -1, -1, 1), rect(-3, 1.2, 3, 1.6)};
  const CollisionChecker cc(part, gripper);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> ux(-2.5, 2.5), uy(-1.5, 2.5), ut(0, 2 * M_PI);
  int several = 0;
  std::vector<CollisionChecker::PairDepth> pairs;
  for (int i = 0; i < 20000; ++i) {
    const Pose q{ux(rng), uy(rng), ut(rng)};
    cc.pair_depths(q, pairs);
    double expected = 0;
    for (const auto& p : pairs) expected = std::max(expected, p.depth);
    several += pairs.size() > 1;
    ASSERT_EQ(cc.penetration_depth(q), expected) << i;
    ASSERT_EQ(cc.depth_and_clearance(q, 1.5, 1e-9, false).depth, expected) << i;
    // The clearance with each piece's own rotation bound: a pair of lower depth can give the
    // larger one, and must not be skipped then.
    const double s = 1.5, eps = 1e-3;
    double clearance = 0;
    for (const auto& p : pairs) {
      const double lam = cc.rotation_lipschitz()[size_t(p.part)];
      if (p.depth - eps > 0)
        clearance = std::max(
            clearance, (p.depth - eps) * (1.0 / std::sqrt(1.0 + lam * lam * (1.0 / (s * s)))));
    }
    const auto dc = cc.depth_and_clearance(q, s, eps, true);
    ASSERT_EQ(dc.depth, expected) << i;
    ASSERT_EQ(dc.clearance, clearance) << i;
  }
  EXPECT_GT(several, 1000);
}

}  // namespace
}  // namespace ebcs
