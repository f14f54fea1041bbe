// CollisionChecker::corridor_free, the pushing reachability test: the part placed at q and
// swept along +d (fixed theta) from t = 0 to beyond the gripper must touch no gripper
// interior. Walls ahead block, walls behind or beside do not, obstacles thinner than any
// sampling step are still caught, touching the corridor's edge is allowed, rotation and
// direction matter, and it never calls free what a dense sampled sweep finds colliding.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "common/collision/collision_checker.h"
#include "support/collision_test_util.h"

namespace ebcs {
namespace {

using test::make_piece;
using test::rect;

// The unit square centred on the part origin.
std::vector<ConvexPiece> unit_square() { return {rect(-0.5, -0.5, 0.5, 0.5)}; }

Vec2 dir_deg(double a) { return {std::cos(a * M_PI / 180), std::sin(a * M_PI / 180)}; }

// A thin rectangle of width w and length len, centred at c, its long side along angle a.
ConvexPiece bar(Vec2 c, double a_deg, double len, double w) {
  const Vec2 u = dir_deg(a_deg), n = {-u.y, u.x};
  const Vec2 p0 = c - (0.5 * len) * u - (0.5 * w) * n;
  return make_piece({p0, p0 + len * u, p0 + len * u + w * n, p0 + w * n});
}

TEST(Corridor, SealedBehindAWallAlongThePushIsUnreachable) {
  // A cup open downward around the origin, closed by a lid ahead (+y): pushing along +y the
  // part would have to come through the lid.
  const std::vector<ConvexPiece> cup = {rect(-2, -3, -1, 2), rect(1, -3, 2, 2),
                                        rect(-2, 2, 2, 2.5)};
  const CollisionChecker cc(unit_square(), cup);
  ASSERT_FALSE(cc.in_collision({0, 0, 0}));
  EXPECT_FALSE(cc.corridor_free({0, 0, 0}, {0, 1}));
  // From below the cup is open: the corridor along -y passes between the walls.
  EXPECT_TRUE(cc.corridor_free({0, 0, 0}, {0, -1}));
  // Sideways the walls block.
  EXPECT_FALSE(cc.corridor_free({0, 0, 0}, {1, 0}));
  EXPECT_FALSE(cc.corridor_free({0, 0, 0}, {-1, 0}));
  // A wall far ahead (1000 units) still blocks: the sweep runs until past the gripper.
  const CollisionChecker far(unit_square(), {rect(-5, 1000, 5, 1001)});
  EXPECT_FALSE(far.corridor_free({0, 0, 0}, {0, 1}));
  EXPECT_TRUE(far.corridor_free({0, 0, 0}, {0, -1}));       // behind: t >= 0 only
  EXPECT_TRUE(far.corridor_free({0, 1001.5, 0}, {0, 1}));   // already past it (touching)
  EXPECT_FALSE(far.corridor_free({0, 1001.4, 0}, {0, 1}));  // in it
}

TEST(Corridor, ThinObstacleAcrossTheCorridorIsCaught) {
  // Width 1e-4, far thinner than any sampling step along the sweep.
  for (double w : {1e-4, 1e-7}) {
    SCOPED_TRACE(w);
    const CollisionChecker cc(unit_square(), {rect(-3, 7.3, 3, 7.3 + w)});
    EXPECT_FALSE(cc.corridor_free({0, 0, 0}, {0, 1}));
    // Only just overlapping the corridor's side: the sliver reaches 1e-4 into x < 0.5.
    const CollisionChecker side(unit_square(), {rect(0.5 - 1e-4, 7.3, 3, 7.3 + w)});
    EXPECT_FALSE(side.corridor_free({0, 0, 0}, {0, 1}));
    // A thin diagonal bar across a diagonal corridor.
    const Vec2 d = dir_deg(45);
    const CollisionChecker diag(unit_square(), {bar(10.0 * d, 135, 4, w)});
    EXPECT_FALSE(diag.corridor_free({0, 0, 0}, d));
    EXPECT_TRUE(diag.corridor_free({0, 0, 0}, dir_deg(-45)));
  }
  // A thin needle lying along the corridor, inside it.
  const CollisionChecker needle(unit_square(), {rect(0.2, 5, 0.2 + 1e-4, 9)});
  EXPECT_FALSE(needle.corridor_free({0, 0, 0}, {0, 1}));
  // A tiny speck (1e-4 square) in the middle of the corridor.
  const CollisionChecker speck(unit_square(), {rect(-0.1, 30, -0.1 + 1e-4, 30 + 1e-4)});
  EXPECT_FALSE(speck.corridor_free({0, 0, 0}, {0, 1}));
  EXPECT_TRUE(speck.corridor_free({0.6 + 1e-3, 0, 0}, {0, 1}));  // shifted just clear of it
}

TEST(Corridor, ClearCorridorPasses) {
  // Obstacles on both sides of the corridor and behind the part.
  const std::vector<ConvexPiece> g = {rect(-3, -1, -0.6, 8), rect(0.6, -1, 3, 8),
                                      rect(-3, -4, 3, -0.6)};
  const CollisionChecker cc(unit_square(), g);
  EXPECT_TRUE(cc.corridor_free({0, 0, 0}, {0, 1}));
  EXPECT_TRUE(cc.corridor_free({0, 0, 0}, {0, 7.5}));  // d need not be a unit vector
  EXPECT_FALSE(cc.corridor_free({0, 0, 0}, {0, -1}));  // the floor behind
  // A pose in collision is never reachable (t = 0 is part of the corridor).
  EXPECT_TRUE(cc.in_collision({0.3, 0, 0}));
  EXPECT_FALSE(cc.corridor_free({0.3, 0, 0}, {0, 1}));
  // No gripper piece near at all.
  const CollisionChecker empty_ahead(unit_square(), {rect(10, 10, 11, 11)});
  for (double a = 0; a < 360; a += 30)
    EXPECT_TRUE(empty_ahead.corridor_free({0, 0, 0}, dir_deg(a))) << a;
}

TEST(Corridor, TouchingTheCorridorEdgeIsNotACollision) {
  // Walls exactly at x = +-0.5: the swept square slides along them.
  const CollisionChecker cc(unit_square(), {rect(-2, -1, -0.5, 6), rect(0.5, 2, 2, 6)});
  EXPECT_FALSE(cc.in_collision({0, 0, 0}));
  EXPECT_TRUE(cc.corridor_free({0, 0, 0}, {0, 1}));
  // A wall whose face is exactly the part's front edge, but beside the corridor: free.
  const CollisionChecker corner(unit_square(), {rect(0.5, 0.5, 2, 1.5)});
  EXPECT_TRUE(corner.corridor_free({0, 0, 0}, {0, 1}));
  // The same wall 1e-9 further in is a collision.
  const CollisionChecker in(unit_square(), {rect(0.5 - 1e-9, 0.5, 2, 1.5)});
  EXPECT_FALSE(in.corridor_free({0, 0, 0}, {0, 1}));
  // A diagonal corridor (45 degrees) beside a parallel bar whose face is the line x - y = 1
  // + 2e through the square's corner (0.5, -0.5) (offset e across): with e = 1e-9 the sweep
  // passes, with e = -1e-6 it cuts into the bar. (Exactly e = 0 is not asserted: the unit
  // direction is rounded.)
  for (double e : {1e-9, -1e-6}) {
    const ConvexPiece b = make_piece(
        {{2.5 + e, 1.5 - e}, {3.5 + e, 0.5 - e}, {13.5 + e, 10.5 - e}, {12.5 + e, 11.5 - e}});
    const CollisionChecker edge(unit_square(), {b});
    EXPECT_FALSE(edge.in_collision({0, 0, 0}));
    EXPECT_EQ(edge.corridor_free({0, 0, 0}, dir_deg(45)), e > 0) << e;
    EXPECT_EQ(edge.corridor_free({0, 0, 0}, {1, 1}), e > 0) << e;
  }
}

TEST(Corridor, RotatedPart) {
  // Walls at x = +-0.6 along +y: the unrotated square (half-width 0.5) passes, the one
  // turned 45 degrees (half-diagonal 0.707) does not; a quarter turn passes again.
  const std::vector<ConvexPiece> g = {rect(-2, 1, -0.6, 6), rect(0.6, 1, 2, 6)};
  const CollisionChecker cc(unit_square(), g);
  EXPECT_TRUE(cc.corridor_free({0, 0, 0}, {0, 1}));
  EXPECT_FALSE(cc.corridor_free({0, 0, M_PI / 4}, {0, 1}));
  EXPECT_TRUE(cc.corridor_free({0, 0, M_PI / 2}, {0, 1}));
  // An L-shaped (non-convex, two pieces) part whose arm sticks out to +x at theta = 0: the arm
  // hits a wall beside the corridor; turned by pi it sticks out to -x, into the other wall
  // only if that one is close enough.
  const std::vector<ConvexPiece> ell = {rect(-0.5, -0.5, 0.5, 0.5), rect(0.5, -0.5, 1.5, -0.2)};
  const CollisionChecker l(ell, {rect(1.0, 2, 3, 4), rect(-3, 2, -1.6, 4)});
  EXPECT_FALSE(l.in_collision({0, 0, 0}));
  EXPECT_FALSE(l.corridor_free({0, 0, 0}, {0, 1}));    // the arm (x up to 1.5) meets x >= 1
  EXPECT_TRUE(l.corridor_free({0, 0, M_PI}, {0, 1}));  // arm at x in [-1.5, -0.5]: clear of -1.6
  EXPECT_FALSE(l.corridor_free({-0.2, 0, M_PI}, {0, 1}));  // shifted left: the arm reaches -1.7
  // The arm pointing up (theta = pi/2) fits between the walls.
  EXPECT_TRUE(l.corridor_free({0, 0, M_PI / 2}, {0, 1}));
}

TEST(Corridor, SeveralDirections) {
  // A ring of 8 small blocks at radius 5, one per 45 degrees, with a gap at every 22.5
  // degrees between them: pushing toward a block is blocked, toward a gap is free.
  std::vector<ConvexPiece> g;
  for (int k = 0; k < 8; ++k) {
    const Vec2 c = 5.0 * dir_deg(45.0 * k);
    g.push_back(rect(c.x - 0.4, c.y - 0.4, c.x + 0.4, c.y + 0.4));
  }
  // A small part (square of side 0.2) so that it fits through the gaps.
  const CollisionChecker cc({rect(-0.1, -0.1, 0.1, 0.1)}, g);
  for (int k = 0; k < 8; ++k) {
    EXPECT_FALSE(cc.corridor_free({0, 0, 0}, dir_deg(45.0 * k))) << 45.0 * k;
    EXPECT_TRUE(cc.corridor_free({0, 0, 0}, dir_deg(45.0 * k + 22.5))) << 45.0 * k + 22.5;
    EXPECT_TRUE(cc.corridor_free({0, 0, 0.3}, dir_deg(45.0 * k + 22.5))) << 45.0 * k + 22.5;
  }
  // The paper's push set: M = 5 directions over [45, 135] degrees, against a single block
  // straight above: only 90 is blocked.
  const CollisionChecker up({rect(-0.1, -0.1, 0.1, 0.1)}, {rect(-0.3, 4, 0.3, 5)});
  for (double a : {45.0, 67.5, 90.0, 112.5, 135.0})
    EXPECT_EQ(up.corridor_free({0, 0, 0}, dir_deg(a)), a != 90.0) << a;
}

// Soundness against a dense sampled sweep: wherever a sampled position along the corridor is
// in collision, corridor_free must say blocked (sampling can only miss collisions).
TEST(Corridor, NeverFreeWhereASampledSweepCollides) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(0, 1);
  int blocked_by_sampling = 0, free_reported = 0;
  for (int trial = 0; trial < 60; ++trial) {
    std::vector<ConvexPiece> part = {test::random_convex(rng, {0, 0}, 0.8),
                                     test::random_convex(rng, {0.5, 0.2}, 0.5)};
    std::vector<ConvexPiece> grip;
    for (int k = 0; k < 4; ++k)
      grip.push_back(test::random_convex(rng, {8 * u(rng) - 4, 8 * u(rng) - 4}, 1.0));
    const CollisionChecker cc(part, grip);
    for (int j = 0; j < 20; ++j) {
      const Pose q{6 * u(rng) - 3, 6 * u(rng) - 3, 2 * M_PI * u(rng)};
      const Vec2 d = dir_deg(360 * u(rng));
      bool hit = false;
      for (int s = 0; s <= 1200 && !hit; ++s) {
        const double t = 0.01 * s;
        hit = cc.in_collision({q.x + t * d.x, q.y + t * d.y, q.theta});
      }
      const bool free = cc.corridor_free(q, d);
      if (hit) {
        ++blocked_by_sampling;
        EXPECT_FALSE(free) << "trial " << trial << " pose " << q.x << " " << q.y << " " << q.theta;
      }
      free_reported += free;
    }
  }
  // The random scenes exercise both outcomes.
  EXPECT_GT(blocked_by_sampling, 100);
  EXPECT_GT(free_reported, 100);
}

}  // namespace
}  // namespace ebcs
