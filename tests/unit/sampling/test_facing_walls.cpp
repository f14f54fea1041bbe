// facing_wall_targets (common/sampling/refined_sampling.h): the thin walls a thin part makes
// face to face with thin gripper plates are tiled along their waists, only there, and only
// where they are thinner than asked.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/collision/collision_checker.h"
#include "common/lift/lift.h"
#include "common/sampling/refined_sampling.h"

namespace ebcs {
namespace {

ConvexPiece rect(double x0, double y0, double x1, double y1) {
  ConvexPiece p;
  p.vertices = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  p.box = {x0, y0, x1, y1};
  return p;
}

// scenes/thin-cup-0.02: a bar 2 x 0.02 and a cup of three plates 0.02 thick.
CollisionChecker thin_cup() {
  return CollisionChecker(
      {rect(-1, -0.01, 1, 0.01)},
      {rect(-3.02, -2.52, 3.02, -2.5), rect(-3.02, -2.5, -3, 1), rect(3, -2.5, 3.02, 1)});
}

// theta's distance to the nearest multiple of pi / 2.
double off_axis(double theta) {
  const double q = std::fmod(theta, M_PI / 2);
  return std::min(q, M_PI / 2 - q);
}

TEST(FacingWalls, TileTheWaistsOfTheThinCupsWalls) {
  const CollisionChecker checker = thin_cup();
  const double s = std::sqrt(2.0), thin = 0.06, limit = 0.15;
  const std::vector<RefinementTarget> t = facing_wall_targets(checker, s, thin, limit);
  ASSERT_GT(t.size(), 500u);
  int floor = 0, left = 0, right = 0;
  std::vector<double> along_floor;
  for (const RefinementTarget& r : t) {
    const Pose q = unlift(r.center, s);
    EXPECT_TRUE(checker.in_collision(q)) << q.x << " " << q.y << " " << q.theta;
    EXPECT_NEAR(r.half_width, 0.04, 1e-12) << "the wall's thickness at its waist, 2 t";
    EXPECT_LT(off_axis(q.theta), 1e-12) << "the bar parallel to a plate";
    if (std::fabs(q.y + 2.51) < 1e-9 && off_axis(q.theta) < 1e-12)
      ++floor, along_floor.push_back(q.x);
    if (std::fabs(q.x + 3.01) < 1e-9) ++left;
    if (std::fabs(q.x - 3.01) < 1e-9) ++right;
  }
  EXPECT_GT(floor, 100);
  EXPECT_GT(left, 50);
  EXPECT_GT(right, 50);
  // Along the floor the cubes are spaced by at most the thickness (no gap between them), over
  // the whole length where the bar overlaps the plate.
  std::sort(along_floor.begin(), along_floor.end());
  along_floor.erase(std::unique(along_floor.begin(), along_floor.end()), along_floor.end());
  for (size_t k = 1; k < along_floor.size(); ++k)
    EXPECT_LE(along_floor[k] - along_floor[k - 1], 0.04 + 1e-12);
  EXPECT_LT(along_floor.front(), -3.5);
  EXPECT_GT(along_floor.back(), 3.5);
  // Deterministic.
  const std::vector<RefinementTarget> again = facing_wall_targets(checker, s, thin, limit);
  ASSERT_EQ(again.size(), t.size());
  for (size_t k = 0; k < t.size(); ++k) EXPECT_EQ(again[k].center, t[k].center);
}

TEST(FacingWalls, NoneWhereTheWallIsThickerThanAsked) {
  const CollisionChecker cup = thin_cup();
  EXPECT_TRUE(facing_wall_targets(cup, 1, 0.039, 0.15).empty()) << "0.04 is not under 0.039";
  // A square part (1 across) against the same plates: every face-to-face wall is 1.02 thick.
  const CollisionChecker square({rect(-0.5, -0.5, 0.5, 0.5)},
                                {rect(-3.02, -2.52, 3.02, -2.5), rect(-3.02, -2.5, -3, 1)});
  EXPECT_TRUE(facing_wall_targets(square, 1, 0.5, 2).empty());
  EXPECT_FALSE(facing_wall_targets(square, 1, 1.1, 2).empty());
}

}  // namespace
}  // namespace ebcs
