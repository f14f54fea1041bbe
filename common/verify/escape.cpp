#include "common/verify/escape.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/verify/checked_motion.h"

namespace ebcs {

double EscapeProblem::potential(const Pose& q) const {
  const double a = angle_deg * M_PI / 180.0;
  return force * (std::cos(a) * q.x + std::sin(a) * q.y);
}

double path_max_potential(const EscapeProblem& problem, const std::vector<Pose>& path) {
  double L = -std::numeric_limits<double>::infinity();
  for (const Pose& q : path) L = std::max(L, problem.potential(q));
  return L;
}

double path_length(const std::vector<Pose>& path, double theta_scale) {
  double len = 0;
  for (size_t i = 0; i + 1 < path.size(); ++i)
    len += lifted_distance(path[i], path[i + 1], theta_scale);
  return len;
}

}  // namespace ebcs
