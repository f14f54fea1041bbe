// Checked segments: cover the lifted segment with free balls (see checked_motion.h and
// docs/soundness.md). Walking from a towards b, the ball at the current point t (distance
// along the segment) has radius r and holds only free poses; every point of [t, t + f r] is
// within f r < r of its centre, so the next centre t + f r leaves no gap. The walk ends when
// the ball reaches the end (or the end's own ball), and fails on a ball below min_step.
#include "common/verify/checked_motion.h"

#include <cmath>

namespace ebcs {

double wrap_angle(double theta) {
  double t = std::fmod(theta, 2 * M_PI);
  if (t < 0) t += 2 * M_PI;
  if (t >= 2 * M_PI) t = 0;
  return t;
}

double angle_difference(double a, double b) {
  double d = std::fmod(b - a, 2 * M_PI);
  if (d > M_PI) d -= 2 * M_PI;
  if (d < -M_PI) d += 2 * M_PI;
  return d;
}

Pose interpolate(const Pose& a, const Pose& b, double t) {
  const double dth = angle_difference(a.theta, b.theta);
  return {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), wrap_angle(a.theta + t * dth)};
}

double lifted_distance(const Pose& a, const Pose& b, double s) {
  const double dth = angle_difference(a.theta, b.theta);
  return std::sqrt((b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y) + s * s * dth * dth);
}

MotionChecker::MotionChecker(const CollisionChecker& checker, double theta_scale,
                             MotionOptions options)
    : query_(checker, theta_scale), options_(options) {}

bool MotionChecker::segment_free(const Pose& a, const Pose& b, double ra, double rb) const {
  ++stats_.segments;
  const double f = options_.fraction;
  const double L = lifted_distance(a, b, theta_scale());
  const double cap = L / f * (1 + 1e-12) + options_.min_step;
  if (ra < 0) {
    ra = query_.free_radius(a, cap);
    ++stats_.evaluations;
  }
  if (ra < options_.min_step) return false;
  if (f * ra >= L) return ++stats_.accepted, true;
  if (rb < 0) {
    rb = query_.free_radius(b, cap);
    ++stats_.evaluations;
  }
  if (rb < options_.min_step) return false;
  const double end = L - f * std::min(rb, cap);  // [end, L] lies in b's ball
  double t = f * ra;                             // [0, t] lies in a's ball
  int64_t evals = 0;
  while (t < end) {
    if (++evals > options_.max_evaluations) return false;
    const Pose p = interpolate(a, b, t / L);
    const double r = query_.free_radius(p, (end - t) / f * (1 + 1e-12) + options_.min_step);
    ++stats_.evaluations;
    if (r < options_.min_step) return false;
    t += f * r;
  }
  ++stats_.accepted;
  return true;
}

bool MotionChecker::path_free(const std::vector<Pose>& path) const {
  if (path.empty()) return false;
  // The cap: twice the threshold (relative to the scene, as min_step is), not a length of 1.
  if (path.size() == 1)
    return query_.free_radius(path[0], 2 * options_.min_step) >= options_.min_step;
  for (size_t i = 0; i + 1 < path.size(); ++i)
    if (!segment_free(path[i], path[i + 1])) return false;
  return true;
}

}  // namespace ebcs
