#pragma once
// Separation of the placed part from the gripper, as a free-ball radius in the lifted space
// (docs/soundness.md, "Upper bounds: checked escape paths"). The collision checker answers
// "do they overlap?"; this answers "how far may the part move before they can?".
#include <cstdint>
#include <vector>

#include "common/collision/collision_checker.h"

namespace ebcs {

// Lower bound on the Euclidean distance between two convex polygons (CCW) given by their
// vertices: 0 when they overlap, touch, or are too close to call (separating-axis gap <= 0);
// otherwise the exact distance computed in double precision (the smallest vertex-to-edge
// distance both ways, which is the distance of two disjoint convex polygons). The caller
// subtracts the rounding margin.
double convex_distance(const std::vector<Vec2>& a, const std::vector<Vec2>& b);

class SeparationQuery {
 public:
  // theta_scale: the run's s (lifted X = (x, y, s theta)).
  SeparationQuery(const CollisionChecker& checker, double theta_scale);

  // A lower bound r on the radius of a lifted ball around q that holds only collision-free
  // poses, capped at `cap` (the result is min(r, cap) or less; pieces that cannot lower it
  // below `cap` are skipped). 0 when q is in collision or closer to it than the rounding
  // margin. r = min over part pieces i and gripper pieces j of
  //   (dist_ij(q) - margin) / sqrt(1 + rho_i^2 / s^2),
  // rho_i the largest distance of piece i's vertices from the rotation centre: under a
  // motion (dt, dtheta) every point of piece i moves by at most |dt| + rho_i |dtheta|
  // <= sqrt(1 + rho_i^2 / s^2) |(dt, s dtheta)| (Cauchy-Schwarz), less than dist_ij inside
  // the ball, so the pair cannot meet. margin = kRelativeMargin * (|x| + |y| + rho + the
  // gripper's largest coordinate): far above the rounding of the placement and of the
  // distance computation (a few ulps of those magnitudes), and scaling with the scene.
  // A pair with a large piece (the checker's rings) is first measured on the rings: their
  // distance is never above the pieces', so a pair whose ring distance cannot lower the
  // radius is skipped without the exact distance (whose cost grows with the piece's
  // vertices), and the result is the same.
  double free_radius(const Pose& q, double cap) const;

  // The same bound with rho in place of every rho_i (docs/design.md's ball factor), for
  // tests and comparison: never larger than free_radius.
  double rotation_factor() const { return rho_factor_; }  // sqrt(1 + rho^2 / s^2)
  double theta_scale() const { return s_; }
  double rho() const { return rho_; }
  // Vertex pairs the distances of free_radius have measured so far (a's vertices times b's
  // per polygon distance): the work a caller can budget, the same on every machine. Not
  // thread-safe (a count only): one query per thread where it is read.
  int64_t work() const { return work_; }
  const CollisionChecker& checker() const { return checker_; }

  static constexpr double kRelativeMargin = 1e-9;

 private:
  struct PartPiece {
    std::vector<Vec2> vertices;
    std::vector<Vec2> ring;  // the checker's circumscribed ring (large pieces), else empty
    Vec2 c;            // bounding disc centre (part frame)
    double r = 0;      // bounding disc radius
    double inv_k = 1;  // 1 / sqrt(1 + rho_i^2 / s^2)
  };
  const CollisionChecker& checker_;
  std::vector<PartPiece> part_;
  std::vector<ConvexPiece> gripper_;
  std::vector<std::vector<Vec2>> gripper_rings_;  // per gripper piece, as PartPiece::ring
  BBox gripper_box_;
  double s_ = 1, rho_ = 0, rho_factor_ = 1, inv_rho_factor_ = 1;
  double gripper_extent_ = 0;
  size_t max_vertices_ = 0;
  mutable int64_t work_ = 0;
};

}  // namespace ebcs
