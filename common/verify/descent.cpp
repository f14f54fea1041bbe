#include "common/verify/descent.h"

#include <cmath>

namespace ebcs {

namespace {

// Unit directions in the lifted space (dx, dy, s dtheta) that lower P: straight downhill, and
// turned within the xy-plane (slides along a contact) and towards +-theta (turns off it); every
// one has a negative component along the gradient, so an accepted step lowers P.
std::vector<std::array<double, 3>> descent_directions(const std::array<double, 2>& g) {
  const double n = std::hypot(g[0], g[1]);
  const double dx = -g[0] / n, dy = -g[1] / n;
  std::vector<std::array<double, 3>> dirs;
  for (const double turn_deg : {0.0, 30.0, -30.0, 60.0, -60.0, 80.0, -80.0})
    for (const double tilt_deg : {0.0, 45.0, -45.0, 75.0, -75.0}) {
      const double a = turn_deg * M_PI / 180, b = tilt_deg * M_PI / 180;
      const double cx = dx * std::cos(a) - dy * std::sin(a), cy = dx * std::sin(a) + dy * std::cos(a);
      dirs.push_back({cx * std::cos(b), cy * std::cos(b), std::sin(b)});
    }
  return dirs;
}

}  // namespace

std::vector<Pose> certified_descent(const MotionChecker& motion, const Pose& q,
                                    const std::array<double, 2>& g, const DescentOptions& o) {
  std::vector<Pose> path{q};
  if (!(std::hypot(g[0], g[1]) > 0) || !(o.first_step > 0) || !(o.min_step > 0)) return path;
  const std::vector<std::array<double, 3>> dirs = descent_directions(g);
  const double s = motion.theta_scale();
  auto potential = [&](const Pose& p) { return g[0] * p.x + g[1] * p.y; };
  Pose at = q;
  double step = o.first_step;
  int tried = 0;
  while (step >= o.min_step && tried < o.max_segments) {
    // The first direction (in the fixed order) whose step is a checked motion ending lower.
    bool moved = false;
    const double r_at = motion.free_radius(at, step / motion.options().fraction * 2);
    for (const auto& d : dirs) {
      if (++tried > o.max_segments) break;
      const Pose to{at.x + step * d[0], at.y + step * d[1], wrap_angle(at.theta + step * d[2] / s)};
      if (!(potential(to) < potential(at))) continue;
      const double r_to = motion.free_radius(to, o.min_clearance);
      if (!(r_to >= o.min_clearance) || !motion.segment_free(at, to, r_at, r_to)) continue;
      path.push_back(to);
      at = to;
      moved = true;
      break;
    }
    if (moved)
      step *= 1.5;
    else
      step *= 0.5;
  }
  return path;
}

}  // namespace ebcs
