#pragma once
// Whole simplices of poses certified to lie in the collision space, from the depths at their
// corners: escape carving's test for the thin walls of Z, where the samples' balls are too
// small to cover the wall (docs/soundness.md, "Simplex certificate"; docs/design.md).
//
// The claim. Let P be a part piece and G a gripper piece (the pieces depths are computed on),
// and g(q) = min over unit u of [h_P(q)(u) + h_G(-u)], with P(q) the part piece placed at pose
// q and h the support function: where positive it is the pair's translational penetration
// depth (what the depth backend returns), and it is positive exactly where their interiors
// overlap. For poses q_k = (t_k, theta_k), k < n (theta unwrapped, as in the lifted
// simplex), and any convex combination q = sum l_k q_k:
//
//   g(q) >= min_k g(q_k) - E,   E = lambda_c D / 2 + |c| (D^2 / 8 + D^3 / 6),
//
// D = max_k theta_k - min_k theta_k, c any point of the part frame and lambda_c the Lipschitz
// constant of P's support function under rotation about c (support_rotation_lipschitz of P's
// vertices minus c). For c = 0 the second term vanishes (lambda_0: the constant the sample
// radii use). Proof, with theta = sum l_k theta_k and delta_k = theta_k - theta:
//  1. The pose (t~_k, theta), t~_k = t_k + R(theta_k) c - R(theta) c, places P as q_k does,
//     rotated by -delta_k about the image of c; every support value moves by at most
//     lambda_c |delta_k|, so g(t~_k, theta) >= g(q_k) - lambda_c |delta_k|.
//  2. At fixed theta, g is a minimum of affine functions of t: concave, and 1-Lipschitz. So
//     g(sum l_k t~_k, theta) >= sum l_k g(t~_k, theta), and g(q) is within |e| of it,
//     e = sum l_k t~_k - t = R(theta) (sum l_k R(delta_k) - I) c.
//  3. sum l_k delta_k = 0, so that matrix has entries sum l_k (cos delta_k - 1), at most
//     sum l_k delta_k^2 / 2 <= D^2 / 8 in size (Popoviciu: the variance is <= D^2 / 4), and
//     +-sum l_k (sin delta_k - delta_k), at most D^3 / 6: |e| <= |c| (D^2 / 8 + D^3 / 6).
//  4. sum l_k |delta_k| <= D / 2 (the mean absolute deviation of values in an interval of
//     length D).
// So if one pair has min_k g(q_k) > E, the pair overlaps at every pose of the simplex, and
// the part collides there. Each piece gets c = the centre of its bounding box, and E is the
// smaller of that and the c = 0 bound.
//
// The second claim, per separating axis (simplex_certificate_axes.cpp), for the pairs the
// first one leaves: a bar parallel to a plate, where the wall is thin only in a narrow band
// of theta and lambda D / 2 exceeds every depth. Two convex polygons' interiors overlap when
// their projections overlap (with positive length) on every edge normal of either one. On a
// unit normal n of G (fixed in the gripper frame) the part's projection reaches past G's low
// end at every pose of the simplex if one point p of P does there, and for a fixed p,
// f(t, theta) = n . (t + R(theta) p) is affine in t plus a sinusoid of theta whose second
// derivative is at most |p| in size. So over a convex combination of the corners (Taylor
// about the combined angle, then Popoviciu: the angles' variance is at most D^2 / 4)
//
//   f(q) >= min_k f(q_k) - |p| D^2 / 8,
//
// second order in D where the depths' bound is first order. Each end of each axis gets its
// own witness p (the best of P's vertices, the points of P's edges where two corners' values
// cross, and for three corners the point where all three are equal), so a bar parallel to a
// plate is certified across the whole thickness of the wall, where no single point of it
// stays inside the plate (its two long sides witness the two ends of the plate's normal). On
// a normal m of P (turning with the part) the witness is a point w of G, and
// phi(t, theta) = m . R(theta)^T (w - t) has |phi_theta,theta| <= |w - t|, |phi_theta,t| <= 1
// and no second derivative in t alone, so over the simplex it is within U D^2 / 8 + T D / 2
// of the corners' combination (U the largest |w - t_k|, T the corners' largest translation
// distance: sum l_k dtheta_k^2 <= D^2 / 4 and sum l_k |dt_k| |dtheta_k| <= T D / 2). A witness
// computed in floating point may lie a few ulps off its polygon, which moves every value by
// as little: far inside eps. Each bound also gets eps and the corners' position error times
// 1 + lever / s (lever: |p| or U), as the depths do.
//
// Rounding: a corner's depth enters as d - eps (eps: the depth's rounding, as in the sample
// radius rule), less the caller's bound on how far the computed corner is from the simplex's
// true corner (a lifted distance r moves the pose by r in translation and r / s in theta:
// the depth by at most r (1 + lambda_0 / s)); E is computed with a relative margin of 1e-9.
#include <array>
#include <vector>

#include "common/collision/collision_checker.h"

namespace ebcs {

class SimplexCertificate {
 public:
  using Depths = std::vector<CollisionChecker::PairDepth>;

  // eps: the depth rounding allowance of the samples' radius rule; theta_scale: the lift's.
  SimplexCertificate(const CollisionChecker& checker, double theta_scale, double eps);

  // The overlapping pairs and their depths at a lifted point (unlifted to a pose).
  void evaluate(const std::array<double, 3>& lifted, Depths& out) const;

  // True only if every pose of the simplex with these n corners (lifted points in one frame,
  // theta unwrapped) is in collision. depths[k]: evaluate(corners[k]). position_error: a
  // bound on the distance of each given corner from the true corner it stands for.
  bool certifies(const std::array<double, 3>* corners, const Depths* const* depths, int n,
                 double position_error) const;

  // E for part piece i and theta spread D (see above), before the rounding margin.
  double rotation_error(size_t piece, double spread) const;

  // The second claim for the pair (part piece, gripper piece) over these corners (the
  // spread already widened for rounding).
  bool axes_overlap_throughout(size_t part_piece, size_t gripper_piece,
                               const std::array<double, 3>* corners, int n, double spread,
                               double position_error) const;

 private:
  const CollisionChecker& checker_;
  double theta_scale_, eps_;
  std::vector<double> lambda_origin_, lambda_centre_, centre_norm_;
  std::vector<std::vector<ConvexSide>> gripper_sides_;  // each depth gripper piece's edges
  std::vector<std::vector<ConvexSide>> part_sides_;     // each depth part piece's (part frame)
};

}  // namespace ebcs
