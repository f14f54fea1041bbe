// Checked motions, certified descent and the lattice planner (common/verify): the separation
// distance against a brute-force one, free balls and accepted segments against the exact
// overlap test, segments through the gripper rejected, descent to the cup's floor along
// checked segments, and lattice escape paths on the analytic scenes.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "common/geometry/shape_io.h"
#include "common/verify/checked_motion.h"
#include "common/verify/bounds.h"
#include "common/verify/descent.h"
#include "common/verify/lattice_planner.h"
#include "support/test_support.h"
#include "support/collision_test_util.h"

namespace ebcs {
namespace {

struct Scene {
  PartFrame part;
  PreparedShape gripper;
  std::unique_ptr<CollisionChecker> checker;
  BBox box;  // pose box: gripper box grown by rho (what sampling writes)
};

Scene load_scene(const std::string& name) {
  Scene s;
  s.part = make_part_frame(read_shape_file(test::data_path("scenes/" + name + "/part.wkt")),
                           std::nullopt);
  s.gripper = prepare_shape(read_shape_file(test::data_path("scenes/" + name + "/gripper.wkt")));
  s.checker = std::make_unique<CollisionChecker>(s.part.shape.pieces, s.gripper.pieces);
  const BBox& g = s.gripper.box;
  s.box = {g.xmin - s.part.rho, g.ymin - s.part.rho, g.xmax + s.part.rho, g.ymax + s.part.rho};
  return s;
}

double brute_distance(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  // Dense sampling of both boundaries: an upper bound that converges to the distance.
  double best = INFINITY;
  auto sample = [](const std::vector<Vec2>& p) {
    std::vector<Vec2> out;
    for (size_t i = 0; i < p.size(); ++i)
      for (int k = 0; k < 400; ++k)
        out.push_back(p[i] + (k / 400.0) * (p[(i + 1) % p.size()] - p[i]));
    return out;
  };
  const auto sa = sample(a), sb = sample(b);
  for (const Vec2& p : sa)
    for (const Vec2& q : sb) best = std::min(best, std::hypot(p.x - q.x, p.y - q.y));
  return best;
}

TEST(VerifySeparation, ConvexDistanceMatchesBruteForce) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-3, 3);
  int disjoint = 0;
  for (int trial = 0; trial < 60; ++trial) {
    ConvexPiece a = test::random_convex(rng, {0, 0}, 1.0);
    ConvexPiece b = test::random_convex(rng, {u(rng), u(rng)}, 1.0);
    const double d = convex_distance(a.vertices, b.vertices);
    const bool overlap = convex_interiors_overlap(a, b);
    if (overlap) {
      EXPECT_EQ(d, 0);
      continue;
    }
    ++disjoint;
    const double ref = brute_distance(a.vertices, b.vertices);
    EXPECT_LE(d, ref + 1e-12);
    EXPECT_GE(d, ref - 2e-2);  // the boundary sampling's resolution
  }
  EXPECT_GT(disjoint, 10);
  // Two unit squares 0.5 apart, and corner to corner.
  EXPECT_NEAR(convex_distance(test::rect(0, 0, 1, 1).vertices, test::rect(1.5, 0, 2.5, 1).vertices),
              0.5, 1e-15);
  EXPECT_NEAR(convex_distance(test::rect(0, 0, 1, 1).vertices, test::rect(2, 2, 3, 3).vertices),
              std::sqrt(2.0), 1e-15);
  EXPECT_EQ(convex_distance(test::rect(0, 0, 1, 1).vertices, test::rect(1, 0, 2, 1).vertices),
            0);  // touching
}

TEST(VerifySeparation, FreeBallsHoldOnlyFreePoses) {
  for (const char* name : {"cup", "ring-spinning"}) {
    Scene sc = load_scene(name);
    const double s = sc.part.rho * 1.2;
    SeparationQuery q(*sc.checker, s);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> ux(sc.box.xmin, sc.box.xmax),
        uy(sc.box.ymin, sc.box.ymax), ut(0, 2 * M_PI);
    std::normal_distribution<double> n(0, 1);
    int balls = 0;
    for (int trial = 0; trial < 3000; ++trial) {
      const Pose c{ux(rng), uy(rng), ut(rng)};
      const double r = q.free_radius(c, 1e9);
      if (sc.checker->in_collision(c)) {
        EXPECT_EQ(r, 0) << name;
        continue;
      }
      if (r <= 0) continue;
      ++balls;
      // The ball factor is at least docs/design.md's: r * sqrt(1 + rho^2/s^2) <= the distance.
      for (int k = 0; k < 20; ++k) {
        double d[3] = {n(rng), n(rng), n(rng)};
        const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        const double t =
            r * (k == 0 ? 0.999999 : std::cbrt(std::uniform_real_distribution<double>(0, 1)(rng)));
        const Pose p{c.x + t * d[0] / len, c.y + t * d[1] / len, c.theta + t * d[2] / len / s};
        ASSERT_FALSE(sc.checker->in_collision(p))
            << name << " ball at " << c.x << "," << c.y << "," << c.theta << " r " << r;
      }
    }
    EXPECT_GT(balls, 200) << name;
  }
}

// Pieces of more than 64 vertices are first measured on the checker's circumscribed rings
// (SeparationQuery::free_radius): the radius must be exactly what every pair's exact distance
// gives (the formula of separation.h, computed here pair by pair), on a part and a gripper
// each with a 300-gon, and the rings must spare work.
TEST(VerifySeparation, RingsSkipOnlyPairsThatCannotLowerTheRadius) {
  auto gon = [](double cx, double cy, double r, int n) {
    Ring v;
    for (int k = 0; k < n; ++k)
      v.push_back({cx + r * std::cos(2 * M_PI * k / n), cy + 0.6 * r * std::sin(2 * M_PI * k / n)});
    return Polygon{v, {}};
  };
  auto box = [](double x0, double y0, double x1, double y1) {
    return Polygon{Ring{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, {}};
  };
  const PartFrame part = make_part_frame(Shape{{gon(0, 0, 1.5, 300)}}, std::nullopt);
  const PreparedShape gripper =
      prepare_shape(Shape{{box(-4, -3, -2.5, 3), box(2.5, -3, 4, 3), gon(0, -3.2, 1.2, 300)}});
  const CollisionChecker checker(part.shape.pieces, gripper.pieces);
  ASSERT_FALSE(checker.part_rings()[0].vertices.empty());
  const double s = 1.7;
  const SeparationQuery query(checker, s);
  double extent = 0;
  for (const ConvexPiece& g : checker.gripper_pieces())
    for (const Vec2& v : g.vertices) extent = std::max({extent, std::fabs(v.x), std::fabs(v.y)});
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ux(-3, 3), uy(-2.5, 3), ut(0, 2 * M_PI), uc(0.01, 3);
  int measured = 0, zero = 0;
  int64_t ring_work = 0, exact_work = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Pose q{ux(rng), uy(rng), ut(rng)};
    const double cap = uc(rng);
    const double margin =
        SeparationQuery::kRelativeMargin * (std::fabs(q.x) + std::fabs(q.y) + checker.part_radius() + extent);
    double want = cap;
    const double c = std::cos(q.theta), sn = std::sin(q.theta);
    for (const ConvexPiece& p : checker.part_pieces()) {
      std::vector<Vec2> placed;
      double rho_i = 0;
      for (const Vec2& v : p.vertices) {
        placed.push_back({c * v.x - sn * v.y + q.x, sn * v.x + c * v.y + q.y});
        rho_i = std::max(rho_i, std::hypot(v.x, v.y));
      }
      for (const ConvexPiece& g : checker.gripper_pieces()) {
        const double d = convex_distance(placed, g.vertices) - margin;
        exact_work += int64_t(placed.size() * g.vertices.size());
        const double inv_k = 1.0 / std::sqrt(1.0 + rho_i * rho_i * (1.0 / (s * s)));
        want = d > 0 ? std::min(want, d * inv_k) : 0;
        if (want == 0) break;
      }
      if (want == 0) break;
    }
    const int64_t w0 = query.work();
    const double got = query.free_radius(q, cap);
    ring_work += query.work() - w0;
    ASSERT_EQ(got, want) << q.x << "," << q.y << "," << q.theta << " cap " << cap;
    ++measured;
    zero += got == 0;
  }
  EXPECT_GT(zero, 100);
  EXPECT_LT(zero, measured - 100);
  EXPECT_LT(ring_work, exact_work / 2);
}

TEST(VerifyMotion, AcceptedSegmentsAreFreeAndSegmentsThroughTheGripperAreRejected) {
  Scene sc = load_scene("cup");
  const double s = sc.part.rho;
  MotionChecker mc(*sc.checker, s);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> ux(sc.box.xmin, sc.box.xmax), uy(sc.box.ymin, sc.box.ymax),
      ut(0, 2 * M_PI), u01(0, 1), step(-0.6, 0.6);
  int accepted = 0, rejected_colliding = 0, colliding = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const Pose a{ux(rng), uy(rng), ut(rng)};
    const Pose b{a.x + step(rng), a.y + step(rng), wrap_angle(a.theta + 3 * step(rng))};
    // Dense samples of the segment: is it really free?
    bool hit = false;
    for (int k = 0; k <= 400 && !hit; ++k)
      hit = sc.checker->in_collision(interpolate(a, b, k / 400.0));
    const bool ok = mc.segment_free(a, b);
    if (hit) {
      ++colliding;
      EXPECT_FALSE(ok) << "segment through the gripper accepted";
      rejected_colliding += !ok;
    }
    if (ok) {
      ++accepted;
      for (int k = 0; k < 50; ++k)
        ASSERT_FALSE(sc.checker->in_collision(interpolate(a, b, u01(rng))));
    }
  }
  EXPECT_GT(accepted, 300);
  EXPECT_GT(colliding, 300);
  EXPECT_EQ(rejected_colliding, colliding);
  // Straight through the right wall at mid height, and a pure rotation in place at the floor's
  // contact height (the 32-gon's corners dip into the floor): rejected.
  EXPECT_FALSE(mc.segment_free({0, -1, 0}, {5, -1, 0}));
  EXPECT_FALSE(
      mc.segment_free({0, -2.5 + std::cos(M_PI / 32), 0}, {0, -2.5 + std::cos(M_PI / 32), 0.5}));
  EXPECT_TRUE(mc.segment_free({0, -1, 0}, {0, 0.5, 3}));
  // theta the shorter way round: 6.2 -> 0.1 is a turn of 0.18 rad, not 6.1.
  EXPECT_NEAR(lifted_distance({0, 0, 6.2}, {0, 0, 0.1}, 1), 2 * M_PI - 6.1, 1e-12);
}

TEST(VerifyLattice, CupEscapesOverTheWallAtTheTrueLevel) {
  for (auto [name, level] : {std::pair<const char*, double>{"cup", 1.0}, {"cup-low-wall", 0.0}}) {
    Scene sc = load_scene(name);
    MotionChecker mc(*sc.checker, sc.part.rho);
    EscapeProblem pb;
    pb.start = {0.1, -1.2, 0.3};
    pb.pose_box = sc.box;
    LatticeOptions o;
    o.time_limit = 20;
    EscapePath path = plan_lattice(mc, pb, o);
    ASSERT_TRUE(path.found) << name << ": " << path.detail;
    const double truth = level + std::cos(M_PI / 32);  // the 32-gon resting flat on the wall top
    EXPECT_GE(path.max_potential, truth - 1e-9) << name;
    EXPECT_LE(path.max_potential - pb.potential(pb.start), 1.02 * (truth - pb.potential(pb.start)))
        << name << ": " << path.detail;
    EXPECT_TRUE(pb.outside(path.poses.back()));
    EXPECT_TRUE(mc.path_free(path.poses));
    for (size_t i = 0; i < path.poses.size(); ++i)
      ASSERT_FALSE(sc.checker->in_collision(path.poses[i]));
    std::printf("%s: L %.6f (truth %.6f) in %.2f s: %s\n", name, path.max_potential, truth,
                path.seconds, path.detail.c_str());
  }
}

TEST(VerifyLattice, SpinningRingHasNoEscapePath) {
  Scene sc = load_scene("ring-spinning");
  MotionChecker mc(*sc.checker, sc.part.rho);
  EscapeProblem pb;
  pb.start = {0, 0, 0};
  pb.pose_box = sc.box;
  LatticeOptions o;
  o.time_limit = 10;
  EscapePath path = plan_lattice(mc, pb, o);
  EXPECT_FALSE(path.found) << path.detail;
}

TEST(VerifyDescent, ReachesTheCupFloorAlongCheckedDescendingSegments) {
  const Scene s = load_scene("cup");
  const double side = std::max(s.box.xmax - s.box.xmin, s.box.ymax - s.box.ymin);
  MotionOptions mo;
  mo.min_step = 1e-8 * side;
  const MotionChecker mc(*s.checker, 1.0, mo);
  DescentOptions d;
  d.first_step = 0.01 * side;
  d.min_step = 1e-6 * side;
  d.min_clearance = 4e-5 * side;
  const std::array<double, 2> g{0, 1};  // P = y
  const Pose start{1.0, 0.0, 0.3};
  ASSERT_FALSE(s.checker->in_collision(start));
  const std::vector<Pose> path = certified_descent(mc, start, g, d);
  ASSERT_GE(path.size(), 3u);
  EXPECT_EQ(path.front().y, start.y);
  for (size_t i = 1; i < path.size(); ++i) {
    EXPECT_LT(path[i].y, path[i - 1].y) << i;  // every step lowers P
    EXPECT_TRUE(mc.segment_free(path[i - 1], path[i])) << i;
    EXPECT_FALSE(s.checker->in_collision(path[i])) << i;
    EXPECT_GE(mc.free_radius(path[i], 1.0), d.min_clearance) << i;
  }
  // The floor is at y = -2.5, the part a 32-gon of circumradius 1: its centre can sink to
  // -2.5 + cos(pi / 32) = -1.5048 with an edge flat on the floor.
  EXPECT_LT(path.back().y, -1.45);
  EXPECT_GT(path.back().y, -2.5 + std::cos(M_PI / 32));
  // Deterministic, and a pose in collision does not move.
  const std::vector<Pose> again = certified_descent(mc, start, g, d);
  ASSERT_EQ(again.size(), path.size());
  EXPECT_EQ(again.back().y, path.back().y);
  EXPECT_EQ(certified_descent(mc, {0, -2.5, 0}, g, d).size(), 1u);
}

// Two wells side by side, a ridge between them (P = y): a unit square resting in the shallow
// well (floor y = -1) cannot descend into the deep one (floor -3) without climbing over the
// ridge (top 0: the square's centre above 0.5). The descent stays in the shallow well; the
// basin search crosses the ridge when its ceiling lets it, along checked segments below the
// ceiling, and not when the ceiling is under the ridge.
TEST(VerifyDescent, BasinSearchCrossesARidgeOnlyBelowItsCeiling) {
  auto box = [](double x0, double y0, double x1, double y1) {
    return Polygon{Ring{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, {}};
  };
  const PartFrame part = make_part_frame(Shape{{box(-0.5, -0.5, 0.5, 0.5)}}, std::nullopt);
  const PreparedShape gripper = prepare_shape(Shape{{box(-6, -4, -5, 4), box(5, -4, 6, 4),
                                                     box(-5, -2, -0.5, -1), box(-0.5, -4, 0.5, 0),
                                                     box(0.5, -4, 5, -3)}});
  const CollisionChecker checker(part.shape.pieces, gripper.pieces);
  MotionOptions mo;
  mo.min_step = 1e-7;
  const MotionChecker mc(checker, 1.0, mo);
  DescentOptions d;
  d.first_step = 0.1;
  d.min_step = 1e-5;
  d.min_clearance = 4e-4;
  const std::array<double, 2> g{0, 1};
  const Pose start{-3, 0.5, 0.1};
  ASSERT_FALSE(checker.in_collision(start));
  const std::vector<Pose> down = certified_descent(mc, start, g, d);
  ASSERT_GE(down.size(), 2u);
  EXPECT_GT(down.back().y, -0.55);  // still in the shallow well
  EXPECT_LT(down.back().y, -0.45);
  BasinOptions b;
  b.step = 0.2;
  b.max_nodes = 20000;
  b.min_clearance = d.min_clearance;
  b.ceiling = 2.0;
  const std::vector<Pose> path = lowest_reachable(mc, down.back(), g, b);
  ASSERT_GE(path.size(), 2u);
  EXPECT_EQ(path.front().y, down.back().y);
  EXPECT_LT(path.back().y, -2.0);  // in the deep well
  EXPECT_GT(path.back().y, -2.5 - 1e-9);
  EXPECT_GT(path.back().x, 0.5);
  for (size_t i = 1; i < path.size(); ++i) {
    EXPECT_LT(path[i].y, b.ceiling) << i;
    EXPECT_TRUE(mc.segment_free(path[i - 1], path[i])) << i;
    EXPECT_FALSE(checker.in_collision(path[i])) << i;
    EXPECT_GE(mc.free_radius(path[i], 1.0), b.min_clearance) << i;
  }
  EXPECT_TRUE(mc.path_free(path));
  // Deterministic.
  const std::vector<Pose> again = lowest_reachable(mc, down.back(), g, b);
  ASSERT_EQ(again.size(), path.size());
  EXPECT_EQ(again.back().x, path.back().x);
  EXPECT_EQ(again.back().y, path.back().y);
  // A ceiling under the ridge: nothing lower than the shallow well's floor.
  b.ceiling = 0.3;
  const std::vector<Pose> kept = lowest_reachable(mc, down.back(), g, b);
  for (const Pose& q : kept) {
    EXPECT_LT(q.y, 0.3);
    EXPECT_LT(q.x, -0.5);
  }
  EXPECT_GT(kept.back().y, -0.55);
}

}  // namespace
}  // namespace ebcs

namespace ebcs {
namespace {

// The broken-bound rule (common/verify/bounds.h): beyond rounding only, at every scale.
TEST(VerifyBounds, BrokenOnlyBeyondRoundingAtEveryScale) {
  for (double k : {1e-9, 1.0, 1e9}) {
    const double lower = 2.0 * k, potential = 5.0 * k, force = 1.0, box = 10.0 * k;
    EXPECT_FALSE(breaks_lower_bound(lower, lower, potential, force, box));
    EXPECT_FALSE(breaks_lower_bound(lower, lower * (1 - 1e-12), potential, force, box));
    EXPECT_TRUE(breaks_lower_bound(lower, lower * (1 - 1e-3), potential, force, box));
    EXPECT_FALSE(breaks_lower_bound(lower, 3 * lower, potential, force, box));
  }
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(breaks_lower_bound(inf, 1.0, 0.0, 1.0, 1.0));  // a complete cage with a path
  EXPECT_TRUE(breaks_lower_bound(inf, 1e300, 0.0, 1.0, 1.0));
  // (Without a path there is no u+ to test: ebcs-verify records u+ = inf and does not ask.)
}

}  // namespace
}  // namespace ebcs
