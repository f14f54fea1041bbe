#pragma once
// When two certificates disagree: a proved upper bound u+ (a checked escape path's highest
// potential minus P(q)) below a printed lower bound u- breaks the lower bound, the one thing
// ebcs must never print. Both are differences of potentials computed in double precision from
// the same pose, so u+ < u- counts as broken only beyond rounding:
//   u- - u+ > kBoundTolerance * (1e-3 F D + |u-| + |P(q)|),
// D the pose box's larger side, so that the floor scales with the scene (an absolute floor
// would hide every broken bound of a scene 1e-9 across, or flag rounding in one 1e9 across).
// An infinite u- (a complete cage) with any escape path is broken.
#include <cmath>

namespace ebcs {

constexpr double kBoundTolerance = 1e-6;

// force: F; box_size: D; potential: P(q) of the cage pose.
inline bool breaks_lower_bound(double lower, double upper, double potential, double force,
                               double box_size) {
  const double tol =
      kBoundTolerance * (1e-3 * force * box_size + std::fabs(lower) + std::fabs(potential));
  return !(upper >= lower - tol);
}

}  // namespace ebcs
