#pragma once
// SE(2) <-> R^3: a pose (x, y, theta) lifts to X = (x, y, s * theta), s the theta scale.
#include <array>
#include <cmath>

#include "common/geometry/shape.h"

namespace ebcs {

constexpr double kTwoPi = 6.283185307179586476925286766559;

// Default theta scale ("auto", factor 0): s = rho * clamp(sqrt(2) lambda / rho, 1, 1.5),
// lambda the largest rotation Lipschitz constant of the part's pieces (<= rho). A ball of
// radius d / sqrt(1 + lambda^2 / s^2) covers a C-space volume proportional to
// s^2 / (s^2 + lambda^2)^(3/2) (times d^3), which peaks at s = sqrt(2) lambda: about the
// paper's 1.5 rho for ordinary parts (lambda ~ rho), smaller for round ones (lambda << rho),
// kept >= rho so the theta period stays long against the sample spacing. Measured: the cup
// scenes reach 0.92-0.93 of their true energy at 50,000 samples with s = rho, 0.89-0.92
// with 1.5 rho.
constexpr double kDefaultThetaScaleFactor = 0;  // auto
inline double auto_theta_scale(double rho, double lambda_max) {
  double f = 1.4142135623730951 * lambda_max / rho;
  f = f < 1.0 ? 1.0 : (f > 1.5 ? 1.5 : f);
  return f * rho;
}
// Default shrink factor nu and depth tolerance eps (paper, App. C): r = nu * max(depth - eps, 0).
constexpr double kDefaultNu = 0.95;
// The default eps is relative to the scene, so that a scene scaled by k samples the scaled
// balls (an absolute 1e-6 rejects every sample of a part 1e-9 across): kDefaultEps marks
// "relative" and the sampler uses default_eps(rho, M), M the largest |coordinate| of the pose
// box. 1e-6 rho is the paper's 1e-6 for a part of unit size; 1e-12 M covers the depth's own
// rounding (a few ulps of the placed coordinates, which are at most about M) where the part
// is tiny against the gripper. An explicit --eps (>= 0) is absolute; samples.h5 records the
// eps used either way.
constexpr double kDefaultEps = -1;
constexpr double kRelativeEps = 1e-6, kRoundingEps = 1e-12;
inline double default_eps(double rho, double coordinate_magnitude) {
  return kRelativeEps * rho + kRoundingEps * coordinate_magnitude;
}

// Sound ball radius in the lifted space (docs/design.md). A part point moves by at most
// |dt| + rho |dtheta| <= sqrt(1 + rho^2 / s^2) * |(dt, s dtheta)| (Cauchy-Schwarz), and a
// translation shorter than the penetration depth cannot separate the pieces, so every lifted
// point within this radius of X is a pose in collision. nu and eps then add the paper's
// margins for the depth's own rounding.
inline double ball_radius(double depth, double rho, double theta_scale, double nu, double eps) {
  double shrunk = depth - eps;
  if (!(shrunk > 0)) return 0;
  return nu * shrunk / std::sqrt(1.0 + (rho * rho) / (theta_scale * theta_scale));
}

inline std::array<double, 3> lift(const Pose& q, double theta_scale) {
  return {q.x, q.y, theta_scale * q.theta};
}

// theta in [0, 2 pi).
inline double wrap_theta(double theta) {
  double t = std::fmod(theta, kTwoPi);
  if (t < 0) t += kTwoPi;
  if (t >= kTwoPi) t = 0;
  return t;
}

inline Pose unlift(const std::array<double, 3>& X, double theta_scale) {
  return {X[0], X[1], wrap_theta(X[2] / theta_scale)};
}

}  // namespace ebcs
