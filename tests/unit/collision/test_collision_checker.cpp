// The collision checker: known poses of a square against rectangles, agreement with a brute
// force over all piece pairs on the real parts and gripper, thread safety, the two backends.
#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "common/collision/collision_checker.h"
#include "common/collision/depth_backends.h"
#include "common/geometry/shape_io.h"
#include "support/test_support.h"
#include "support/collision_test_util.h"

namespace ebcs {
namespace {

using test::rect;

// Unit square centred on the origin vs jaws [1, 3] x [-1, 1] and [-3, -1] x [-1, 1].
std::vector<ConvexPiece> square_part() { return {rect(-0.5, -0.5, 0.5, 0.5)}; }
std::vector<ConvexPiece> two_jaws() { return {rect(1, -1, 3, 1), rect(-3, -1, -1, 1)}; }

TEST(CollisionChecker, PlacePieces) {
  const std::vector<ConvexPiece> part = {rect(1, 0, 2, 1)};
  const auto placed = place_pieces(part, {10, 20, M_PI / 2});
  ASSERT_EQ(placed.size(), 1u);
  const std::vector<Vec2> want = {{10, 21}, {10, 22}, {9, 22}, {9, 21}};
  ASSERT_EQ(placed[0].vertices.size(), 4u);
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(placed[0].vertices[i].x, want[i].x, 1e-14);
    EXPECT_NEAR(placed[0].vertices[i].y, want[i].y, 1e-14);
  }
  EXPECT_NEAR(placed[0].box.xmin, 9, 1e-14);
  EXPECT_NEAR(placed[0].box.xmax, 10, 1e-14);
  EXPECT_NEAR(placed[0].box.ymin, 21, 1e-14);
  EXPECT_NEAR(placed[0].box.ymax, 22, 1e-14);
}

TEST(CollisionChecker, UnknownBackendThrows) {
  EXPECT_THROW(CollisionChecker(square_part(), two_jaws(), "mpr"), std::invalid_argument);
}

// wall_thickness (issue 31): a bar 2 x 0.02 over a plate 6 x 0.02, parallel, overlapping:
// the collision space across is 0.04 thick (the two widths along the plate's normal); turned
// by 30 degrees the bar's width along that normal is 2 sin 30 + 0.02 cos 30, so the wall is
// thicker; a free pose has +inf.
TEST(CollisionChecker, WallThickness) {
  const std::vector<ConvexPiece> bar = {rect(-1, -0.01, 1, 0.01)};
  const std::vector<ConvexPiece> plate = {rect(-3, -0.02, 3, 0)};
  const CollisionChecker cc(bar, plate, "exact");
  EXPECT_NEAR(cc.wall_thickness({0.3, -0.005, 0}), 0.04, 1e-12);
  const double a = M_PI / 6;
  const double turned = cc.wall_thickness({0, -0.01, a});
  EXPECT_NEAR(turned, 2 * std::sin(a) + 0.02 * std::cos(a) + 0.02, 1e-9);
  EXPECT_EQ(cc.wall_thickness({0, 5, 0}), INFINITY);
}

TEST(CollisionChecker, KnownPoses) {
  for (const std::string& name : depth_backend_names()) {
    SCOPED_TRACE(name);
    const CollisionChecker cc(square_part(), two_jaws(), name);
    const double tol = name == "exact" ? 1e-14 : 1e-9;
    EXPECT_STREQ(cc.backend().name(), name.c_str());
    struct Case {
      Pose q;
      bool collide;
      double depth;
    };
    const double diamond = 0.5 + std::sqrt(0.5) - 1;  // corner of the 45-degree square past x = 1
    const Case cases[] = {
        {{0, 0, 0}, false, 0},                // free between the jaws
        {{0.5, 0, 0}, false, 0},              // touching the right jaw along an edge
        {{-0.5, 0, 0}, false, 0},             // touching the left jaw
        {{0.7, 0, 0}, true, 0.2},             // 0.2 into the right jaw
        {{-0.9, 0.3, 0}, true, 0.4},          // 0.4 into the left jaw
        {{0.5, 0, M_PI / 4}, true, diamond},  // turned: a corner pokes in
        {{0.5, 0, M_PI / 2}, false, 0},       // turned a quarter: touching again
        {{2, 0, 0}, true, 1.5},               // inside the right jaw
        {{2, 1.5, 0}, false, 0},              // above the right jaw, touching its top
        {{2, 1.4, 0}, true, 0.1},             // 0.1 into its top
        {{0, 5, 0.3}, false, 0},              // far away
    };
    for (const Case& c : cases) {
      SCOPED_TRACE(testing::Message() << "pose " << c.q.x << " " << c.q.y << " " << c.q.theta);
      EXPECT_EQ(cc.in_collision(c.q), c.collide);
      EXPECT_NEAR(cc.penetration_depth(c.q), c.depth, tol);
      EXPECT_LE(cc.penetration_depth(c.q), c.depth + 1e-14);
    }
    // A wide part overlapping both jaws: the max over pairs, 0.3 (right) vs 0.1 (left).
    const CollisionChecker wide({rect(-1.1, -0.2, 1.3, 0.2)}, two_jaws(), name);
    EXPECT_TRUE(wide.in_collision({0, 0, 0}));
    EXPECT_NEAR(wide.penetration_depth({0, 0, 0}), 0.3, tol);
  }
}

// A part made of two overlapping pieces and a gripper piece inside the part's bounding disc
// but away from the pieces: the quick rejection must not hide or invent contacts.
TEST(CollisionChecker, MultiPiecePart) {
  const std::vector<ConvexPiece> part = {rect(-2, -0.1, 2, 0.1), rect(-0.1, -2, 0.1, 2)};
  const std::vector<ConvexPiece> gripper = {rect(0.5, 0.5, 1, 1)};  // in the cross's notch
  const CollisionChecker cc(part, gripper);
  EXPECT_FALSE(cc.in_collision({0, 0, 0}));
  EXPECT_EQ(cc.penetration_depth({0, 0, 0}), 0.0);
  EXPECT_TRUE(cc.in_collision({0.7, 0, 0}));  // the vertical bar at x in [0.6, 0.8]
  EXPECT_NEAR(cc.penetration_depth({0.7, 0, 0}), 0.3, 1e-14);  // push it left by 0.3
  EXPECT_TRUE(cc.in_collision({0, 0, M_PI / 4}));  // a bar now crosses the square diagonally
  EXPECT_GT(cc.penetration_depth({0, 0, M_PI / 4}), 0.1);
}

struct RealScene {
  std::vector<ConvexPiece> part, gripper;
  double rho = 0;
  BBox gripper_box;
};

RealScene load_scene(const std::string& part_file) {
  RealScene s;
  const PartFrame pf = make_part_frame(read_shape_file(test::data_path(part_file)), std::nullopt);
  s.part = pf.shape.pieces;
  s.rho = pf.rho;
  const PreparedShape g =
      prepare_shape(read_shape_file(test::data_path("grippers/parallel_jaw_fig5.wkt")));
  s.gripper = g.pieces;
  s.gripper_box = g.box;
  return s;
}

std::vector<Pose> random_poses(const RealScene& s, int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  const double m = s.rho;
  std::uniform_real_distribution<double> ux(s.gripper_box.xmin - m, s.gripper_box.xmax + m);
  std::uniform_real_distribution<double> uy(s.gripper_box.ymin - m, s.gripper_box.ymax + m);
  std::uniform_real_distribution<double> ut(0, 2 * M_PI);
  std::vector<Pose> q(n);
  for (Pose& p : q) p = {ux(rng), uy(rng), ut(rng)};
  return q;
}

// Brute force: every placed part piece against every gripper piece, no rejection tests.
std::pair<bool, double> brute_force(const RealScene& s, const Pose& q) {
  bool hit = false;
  double depth = 0;
  for (const ConvexPiece& p : place_pieces(s.part, q))
    for (const ConvexPiece& g : s.gripper)
      if (convex_interiors_overlap(p, g)) {
        hit = true;
        depth = std::max(depth, exact_penetration_depth(p, g));
      }
  return {hit, depth};
}

TEST(CollisionChecker, RealPartsMatchBruteForce) {
  for (const char* part : {"parts/obj1.wkt", "parts/obj4.wkt", "parts/obj7.wkt"}) {
    SCOPED_TRACE(part);
    const RealScene s = load_scene(part);
    ASSERT_FALSE(s.part.empty());
    ASSERT_FALSE(s.gripper.empty());
    const CollisionChecker cc(s.part, s.gripper, "exact");
    int hits = 0;
    for (const Pose& q : random_poses(s, 4000, 7)) {
      const auto [hit, depth] = brute_force(s, q);
      ASSERT_EQ(cc.in_collision(q), hit) << q.x << " " << q.y << " " << q.theta;
      ASSERT_EQ(cc.penetration_depth(q), depth) << q.x << " " << q.y << " " << q.theta;
      hits += hit;
    }
    EXPECT_GT(hits, 400);
    EXPECT_LT(hits, 3600);
  }
}

// Exact backend: depth(q) > 0 iff in_collision(q); libccd: same collision state, never above
// exact, and positive wherever exact is clearly positive.
TEST(CollisionChecker, DepthZeroIffFreeAndBackendsAgree) {
  const RealScene s = load_scene("parts/obj1.wkt");
  const CollisionChecker exact(s.part, s.gripper, "exact");
  const CollisionChecker ccd(s.part, s.gripper, "libccd");
  int hits = 0, ccd_zero = 0;
  for (const Pose& q : random_poses(s, 20000, 11)) {
    const bool hit = exact.in_collision(q);
    const double d = exact.penetration_depth(q);
    ASSERT_EQ(hit, d > 0) << q.x << " " << q.y << " " << q.theta << " depth " << d;
    ASSERT_EQ(ccd.in_collision(q), hit);
    const double dc = ccd.penetration_depth(q);
    ASSERT_LE(dc, d * (1 + 1e-9));
    if (!hit) {
      ASSERT_EQ(dc, 0.0);
    }
    if (d > 1e-9 && dc == 0) ++ccd_zero;
    hits += hit;
  }
  EXPECT_GT(hits, 2000);
  EXPECT_LT(ccd_zero, hits / 100 + 1);
  std::printf("obj1 vs parallel jaw: %d colliding of 20000, libccd 0 on %d of them\n", hits,
              ccd_zero);
}

TEST(CollisionChecker, ThreadSafe) {
  const RealScene s = load_scene("parts/obj1.wkt");
  for (const std::string& name : depth_backend_names()) {
    SCOPED_TRACE(name);
    const CollisionChecker cc(s.part, s.gripper, name);
    const std::vector<Pose> qs = random_poses(s, name == "exact" ? 100000 : 20000, 3);
    std::vector<double> serial(qs.size()), parallel(qs.size());
    std::vector<char> serial_hit(qs.size()), parallel_hit(qs.size());
    for (size_t i = 0; i < qs.size(); ++i) {
      serial[i] = cc.penetration_depth(qs[i]);
      serial_hit[i] = cc.in_collision(qs[i]);
    }
    tbb::parallel_for(size_t(0), qs.size(), [&](size_t i) {
      parallel_hit[i] = cc.in_collision(qs[i]);
      parallel[i] = cc.penetration_depth(qs[i]);
    });
    for (size_t i = 0; i < qs.size(); ++i) {
      ASSERT_EQ(serial[i], parallel[i]) << i;
      ASSERT_EQ(serial_hit[i], parallel_hit[i]) << i;
    }
  }
}

}  // namespace
}  // namespace ebcs
