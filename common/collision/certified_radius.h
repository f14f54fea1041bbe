#pragma once
// The sound ball radius of one pose: what the sampling kernel gives each sample, and what
// escape carving (common/cages/escape_carving.h) gives the poses it tests. One rule, so that
// both rest on the same proof (docs/soundness.md, "Sample balls") and the same property test
// (test_sample_soundness).
#include <stdexcept>
#include <string>
#include <vector>

#include "common/collision/collision_checker.h"
#include "common/lift/lift.h"

namespace ebcs {

struct RadiusRule {
  double theta_scale = 1;
  double nu = kDefaultNu;
  double eps = 0;
  double rho = 0;          // the part's rotation radius (the "rho" bound only)
  bool per_piece = true;   // "support" (default): each piece's own rotation bound
};

// The --radius-bound names, the default first.
inline std::vector<std::string> radius_bound_names() { return {"support", "rho"}; }
// "support" or "rho" (--radius-bound); throws std::invalid_argument otherwise.
inline bool radius_rule_per_piece(const std::string& radius_bound) {
  if (radius_bound == "support") return true;
  if (radius_bound == "rho") return false;
  throw std::invalid_argument("--radius-bound must be support or rho");
}

struct CertifiedBall {
  double depth = 0;   // the penetration depth lower bound at q (0: free)
  double radius = 0;  // every lifted point within it of lift(q) is a pose in collision
};

inline CertifiedBall certified_ball(const CollisionChecker& checker, const Pose& q,
                                    const RadiusRule& rule) {
  if (rule.per_piece) {
    const auto dc = checker.depth_and_clearance(q, rule.theta_scale, rule.eps, true);
    return {dc.depth, rule.nu * dc.clearance};
  }
  const double d = checker.penetration_depth(q);
  return {d, ball_radius(d, rule.rho, rule.theta_scale, rule.nu, rule.eps)};
}

}  // namespace ebcs
