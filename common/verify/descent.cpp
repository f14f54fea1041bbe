#include "common/verify/descent.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <queue>
#include <unordered_map>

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

std::vector<Pose> lowest_reachable(const MotionChecker& motion, const Pose& q,
                                   const std::array<double, 2>& g, const BasinOptions& o) {
  std::vector<Pose> path{q};
  auto potential = [&](const Pose& p) { return g[0] * p.x + g[1] * p.y; };
  if (!(o.step > 0) || o.max_nodes <= 0 || !(potential(q) < o.ceiling)) return path;
  const double s = motion.theta_scale();
  // Lattice node (i, j, k): q + step (i, j, k) in the lifted space. Its free radius is
  // computed once, when a neighbour first looks at it; it is reached (parent >= -1) once a
  // checked segment from a reached neighbour ends there.
  struct Node {
    int i, j, k;
    Pose pose;
    double radius;
    int parent;  // -2: not reached; -1: q
  };
  std::vector<Node> nodes;
  std::unordered_map<uint64_t, int> index;
  // theta is periodic: the lattice has n_theta cells round the circle (its theta step at most
  // `step` lifted), and k is taken modulo n_theta, so the search never walks round and round.
  const int n_theta = int(std::min(1e6, std::max(3.0, std::ceil(2 * M_PI * s / o.step))));
  const double d_theta = 2 * M_PI / n_theta;
  auto key = [](int i, int j, int k) {
    return (uint64_t(uint32_t(i) & 0x1fffff) << 42) | (uint64_t(uint32_t(j) & 0x1fffff) << 21) |
           uint64_t(uint32_t(k) & 0x1fffff);
  };
  const double cap = 2 * o.step / motion.options().fraction;
  nodes.push_back({0, 0, 0, q, motion.free_radius(q, cap), -1});
  index[key(0, 0, 0)] = 0;
  // Lowest potential first; ties by node number (the order nodes were made).
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  open.push({potential(q), 0});
  int best = 0, expanded = 0;
  constexpr int kReach = 1 << 20;  // lattice steps from q a key can tell apart
  const int64_t work0 = motion.query().work();
  while (!open.empty() && expanded < o.max_nodes &&
         !(o.max_work > 0 && motion.query().work() - work0 > o.max_work)) {
    const int n = open.top().second;
    open.pop();
    ++expanded;
    if (potential(nodes[size_t(n)].pose) < potential(nodes[size_t(best)].pose)) best = n;
    const int ni = nodes[size_t(n)].i, nj = nodes[size_t(n)].j, nk = nodes[size_t(n)].k;
    if (std::abs(ni) >= kReach || std::abs(nj) >= kReach) continue;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          if (!dx && !dy && !dz) continue;
          const int i = ni + dx, j = nj + dy, k = (nk + dz + n_theta) % n_theta;
          const Pose to{q.x + o.step * i, q.y + o.step * j, wrap_angle(q.theta + d_theta * k)};
          if (!(potential(to) < o.ceiling)) continue;
          auto [it, made] = index.try_emplace(key(i, j, k), int(nodes.size()));
          if (made) nodes.push_back({i, j, k, to, motion.free_radius(to, cap), -2});
          Node& m = nodes[size_t(it->second)];
          if (m.parent != -2 || !(m.radius >= o.min_clearance)) continue;
          if (!motion.segment_free(nodes[size_t(n)].pose, to, nodes[size_t(n)].radius, m.radius))
            continue;  // another neighbour may still reach it
          m.parent = n;
          open.push({potential(to), it->second});
        }
  }
  std::vector<Pose> back;
  for (int n = best; n > 0; n = nodes[size_t(n)].parent) back.push_back(nodes[size_t(n)].pose);
  path.insert(path.end(), back.rbegin(), back.rend());
  return path;
}

}  // namespace ebcs
