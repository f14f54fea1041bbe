// Large convex pieces (issue 14): the rotating-calipers depth against the quadratic reference,
// the inscribed stand-in's depth never above the piece's, the circumscribed ring containing
// the piece, and the checker on a fine circle: exact collisions, depths never above the exact
// pieces', and a rotation bound valid for the stand-in the depth is computed on.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "common/collision/collision_checker.h"
#include "common/collision/depth_backends.h"
#include "common/geometry/shape_io.h"
#include "common/sampling/sampling.h"
#include "support/test_support.h"
#include "support/collision_test_util.h"

namespace ebcs {
namespace {

using test::make_piece;
using test::random_convex;
using test::rect;

double max_abs_coord(const ConvexPiece& a, const ConvexPiece& b) {
  double m = 0;
  for (const auto* p : {&a, &b})
    for (const Vec2& v : p->vertices) m = std::max({m, std::fabs(v.x), std::fabs(v.y)});
  return m;
}

// A pair of overlapping convex polygons with up to max_n vertices each.
std::pair<ConvexPiece, ConvexPiece> overlapping_pair(std::mt19937_64& rng, int max_n) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (;;) {
    const double scale = std::pow(10.0, -1.0 + 2.0 * u(rng));
    const Vec2 c{20 * (u(rng) - 0.5), 20 * (u(rng) - 0.5)};
    ConvexPiece a = random_convex(rng, c, scale, max_n);
    const Vec2 off{1.5 * scale * (u(rng) - 0.5), 1.5 * scale * (u(rng) - 0.5)};
    ConvexPiece b = random_convex(rng, c + off, scale * (0.2 + 2 * u(rng)), max_n);
    if (convex_interiors_overlap(a, b)) return {a, b};
  }
}

ConvexPiece circle(double r, int n, Vec2 c = {0, 0}) {
  std::vector<Vec2> v(n);
  for (int k = 0; k < n; ++k)
    v[k] = {c.x + r * std::cos(2 * M_PI * k / n), c.y + r * std::sin(2 * M_PI * k / n)};
  return make_piece(std::move(v));
}

ConvexPiece stand_in(const ConvexPiece& p, size_t k = CollisionChecker::kMaxDepthVertices) {
  std::vector<Vec2> v;
  for (size_t i : inscribed_vertex_subset(p.vertices, k)) v.push_back(p.vertices[i]);
  return make_piece(std::move(v));
}

// The depth takes the quadratic reference for pairs of at most 16 vertices together (the
// paper's parts and grippers: their samples stay bit-for-bit), the calipers above (a 64-vertex
// stand-in against a 4-vertex finger was 5-6x slower the quadratic way).
TEST(DepthStandIns, SmallPairsTakeTheReferenceLargeOnesTheCalipers) {
  std::mt19937_64 rng(29);
  int small = 0, large = 0;
  for (int i = 0; i < 300; ++i) {
    const auto [a, b] = overlapping_pair(rng, i % 3 == 0 ? 64 : 9);
    const Vec2* va = a.vertices.data();
    const Vec2* vb = b.vertices.data();
    const size_t na = a.vertices.size(), nb = b.vertices.size();
    const double d = exact_penetration_depth(va, na, vb, nb);
    if (na + nb <= 16) {
      EXPECT_EQ(d, exact_penetration_depth_quadratic(va, na, vb, nb)) << na << " + " << nb;
      ++small;
    } else {
      EXPECT_EQ(d, exact_penetration_depth_linear(va, na, vb, nb)) << na << " + " << nb;
      ++large;
    }
  }
  EXPECT_GT(small, 50);
  EXPECT_GT(large, 50);
}

TEST(DepthStandIns, CalipersMatchQuadratic) {
  std::mt19937_64 rng(14);
  double worst = 0;
  for (int i = 0; i < 400; ++i) {
    const auto [a, b] = overlapping_pair(rng, i % 2 ? 400 : 12);
    const double q = exact_penetration_depth_quadratic(a.vertices.data(), a.vertices.size(),
                                                       b.vertices.data(), b.vertices.size());
    const double l = exact_penetration_depth_linear(a.vertices.data(), a.vertices.size(),
                                                    b.vertices.data(), b.vertices.size());
    const double scale = max_abs_coord(a, b);
    ASSERT_NEAR(l, q, 1e-12 * scale)
        << "pair " << i << " sizes " << a.vertices.size() << ", " << b.vertices.size();
    worst = std::max(worst, std::fabs(l - q) / scale);
    // Separated pairs: both 0.
    const ConvexPiece far = test::translated(b, {4 * scale + 50, 0});
    EXPECT_EQ(exact_penetration_depth_linear(a.vertices.data(), a.vertices.size(),
                                             far.vertices.data(), far.vertices.size()),
              0.0);
  }
  std::printf("calipers vs quadratic: max |difference| / scale %.3g\n", worst);
  // Squares with parallel edges (ties everywhere) and a nested pair.
  const ConvexPiece sq = rect(0, 0, 1, 1);
  EXPECT_NEAR(exact_penetration_depth_linear(sq.vertices.data(), 4,
                                             rect(0.3, 0, 1.3, 1).vertices.data(), 4),
              0.7, 1e-15);
  EXPECT_NEAR(
      exact_penetration_depth_linear(rect(-1, -1, 2, 2).vertices.data(), 4, sq.vertices.data(), 4),
      2.0, 1e-15);
}

TEST(DepthStandIns, InscribedDepthNeverAboveExact) {
  std::mt19937_64 rng(1414);
  int positive = 0;
  for (int i = 0; i < 300; ++i) {
    const auto [a, b] = overlapping_pair(rng, 3000);
    const ConvexPiece ia = stand_in(a), ib = stand_in(b);
    ASSERT_LE(ia.vertices.size(), CollisionChecker::kMaxDepthVertices);
    const double exact = exact_penetration_depth(a, b);
    const double inner = exact_penetration_depth(ia, ib);
    const double scale = max_abs_coord(a, b);
    ASSERT_LE(inner, exact + 1e-12 * scale) << "pair " << i;
    ASSERT_LE(exact_penetration_depth(ia, b), exact + 1e-12 * scale) << "pair " << i;
    positive += inner > 0;
  }
  EXPECT_GT(positive, 200);  // the stand-ins are not trivially small
}

TEST(DepthStandIns, SubsetKeepsAreaAndCircumscribedContains) {
  std::mt19937_64 rng(7);
  const auto area = [](const std::vector<Vec2>& v) {
    double s = 0;
    for (size_t i = 0; i < v.size(); ++i) s += cross(v[i], v[(i + 1) % v.size()]);
    return 0.5 * s;
  };
  for (int i = 0; i < 60; ++i) {
    const ConvexPiece p = i == 0 ? circle(3, 20000) : random_convex(rng, {5, -2}, 2, 5000);
    const std::vector<size_t> sub = inscribed_vertex_subset(p.vertices, 64);
    ASSERT_GE(sub.size(), 3u);
    ASSERT_LE(sub.size(), 64u);
    for (size_t k = 1; k < sub.size(); ++k) ASSERT_LT(sub[k - 1], sub[k]);
    const ConvexPiece in = stand_in(p);
    if (p.vertices.size() > 64) {
      EXPECT_GT(area(in.vertices), 0.99 * area(p.vertices)) << i;
    }
    const double margin = 1e-9;
    const ConvexPiece out = make_piece(circumscribed_polygon(p.vertices, sub, margin));
    ASSERT_EQ(out.vertices.size(), sub.size()) << i;
    for (const Vec2& v : p.vertices) ASSERT_TRUE(test::clearly_inside(out, v, 0.25 * margin));
    EXPECT_LT(area(out.vertices), 1.01 * area(p.vertices)) << i;
  }
  // Few vertices: all of them.
  const ConvexPiece sq = rect(0, 0, 1, 1);
  EXPECT_EQ(inscribed_vertex_subset(sq.vertices, 64).size(), 4u);
}

// Support-function derivative of a piece under rotation about the origin, by a dense scan.
double brute_rotation_bound(const std::vector<Vec2>& v) {
  double brute = 0;
  const int m = 20000;
  for (int k = 0; k < m; ++k) {
    const double phi = 2 * M_PI * k / m, ux = std::cos(phi), uy = std::sin(phi);
    size_t best = 0;
    for (size_t j = 1; j < v.size(); ++j)
      if (v[j].x * ux + v[j].y * uy > v[best].x * ux + v[best].y * uy) best = j;
    brute = std::max(brute, std::fabs(-v[best].y * ux + v[best].x * uy));
  }
  return brute;
}

TEST(DepthStandIns, CheckerOnAFineCircle) {
  // A 2,000-vertex circle (off-centre, so its own rotation bound is not ~0) in two jaws and
  // against a fine round gripper piece.
  const ConvexPiece part = circle(1.0, 2000, {0.3, 0.1});
  const std::vector<ConvexPiece> gripper = {rect(1, -1, 3, 1), rect(-3, -1, -1, 1),
                                            circle(0.7, 500, {0, 2.2})};
  const CollisionChecker cc({part}, gripper);
  ASSERT_EQ(cc.depth_part_pieces()[0].vertices.size(), 64u);
  ASSERT_EQ(cc.depth_gripper_pieces()[2].vertices.size(), 64u);
  ASSERT_EQ(cc.depth_gripper_pieces()[0].vertices.size(), 4u);
  // The rotation bound used for the radius holds for the stand-in (whose normal cones are
  // wider than the circle's).
  EXPECT_GE(cc.rotation_lipschitz()[0],
            brute_rotation_bound(cc.depth_part_pieces()[0].vertices) * (1 - 1e-9));
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ux(-4.5, 4.5), uy(-2.5, 4.5), ut(0, 2 * M_PI);
  int hits = 0, near = 0;
  for (int i = 0; i < 6000; ++i) {
    Pose q{ux(rng), uy(rng), ut(rng)};
    if (i % 2) {  // the circle just into the right jaw's face, by up to 3e-3
      const double cx = std::cos(q.theta) * 0.3 - std::sin(q.theta) * 0.1;
      q.x = 3e-3 * (ux(rng) + 4.5) / 9 - cx;
      q.y = (uy(rng) - 1) / 7;
    }
    bool hit = false;
    double depth = 0;
    for (const ConvexPiece& p : place_pieces({part}, q))
      for (const ConvexPiece& g : gripper)
        if (convex_interiors_overlap(p, g)) {
          hit = true;
          depth = std::max(depth, exact_penetration_depth(p, g));
        }
    ASSERT_EQ(cc.in_collision(q), hit) << q.x << " " << q.y << " " << q.theta;
    const double d = cc.penetration_depth(q);
    ASSERT_LE(d, depth + 1e-12) << q.x << " " << q.y << " " << q.theta;
    if (hit) ++hits;
    if (hit && d == 0) ++near;
    const auto dc = cc.depth_and_clearance(q, 1.5, 1e-6, true);
    ASSERT_EQ(dc.depth, d);
  }
  EXPECT_GT(hits, 600);
  EXPECT_GT(near, 100);  // poses between the stand-ins, decided by the exact pieces
}

// The whole chain on a 20,000-vertex circle in the parallel jaw: every sampled ball (depth on
// the stand-in, the stand-in's rotation bound) holds only colliding poses by the exact test.
TEST(DepthStandIns, FineCircleBallsAreInCollision) {
  Shape circle;
  circle.polygons.resize(1);
  const int n = 20000;
  for (int k = 0; k < n; ++k)
    circle.polygons[0].outer.push_back(
        {5 * std::cos(2 * M_PI * k / n), 5 * std::sin(2 * M_PI * k / n)});
  const std::string gripper_file = test::data_path("grippers/parallel_jaw_fig5.wkt");
  const PreparedShape gripper = prepare_shape(read_shape_file(gripper_file));
  for (const Vec2 centre : {Vec2{0, 0}, Vec2{2.5, 1}}) {  // about the centre, and off it
    SCOPED_TRACE(centre.x);
    const PartFrame part = make_part_frame(circle, centre);
    SamplingOptions o;
    o.samples = 1500;
    o.seed = 3;
    const SampleSet s = sample_poses(part, gripper, o);
    const CollisionChecker cc(part.shape.pieces, gripper.pieces);
    ASSERT_EQ(cc.depth_part_pieces()[0].vertices.size(), 64u);
    std::mt19937_64 rng(5);
    std::normal_distribution<double> g(0, 1);
    std::uniform_real_distribution<double> u(0, 1);
    const double ts = s.params.theta_scale;
    size_t free = 0, probes = 0;
    for (size_t i = 0; i < s.size(); ++i) {
      ASSERT_TRUE(cc.in_collision({s.x[i], s.y[i], s.theta[i]}));
      for (int k = 0; k < 16; ++k) {
        double d[3] = {g(rng), g(rng), g(rng)};
        const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        const double r = s.radius[i] * (k < 4 ? 1.0 : std::cbrt(u(rng))) / len;
        ++probes;
        free +=
            !cc.in_collision({s.x[i] + r * d[0], s.y[i] + r * d[1], s.theta[i] + r * d[2] / ts});
      }
    }
    EXPECT_EQ(free, 0u) << "of " << probes << " poses in " << s.size() << " balls";
  }
}

}  // namespace
}  // namespace ebcs
