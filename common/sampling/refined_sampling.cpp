#include "common/sampling/refined_sampling.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "common/collision/collision_checker.h"
#include "common/util/errors.h"
#include "common/util/random.h"

namespace ebcs {

void sample_near_targets(const PartFrame& part, const PreparedShape& gripper,
                         const std::vector<RefinementTarget>& targets, int round, int64_t count,
                         int64_t target_attempts, SampleSet& s) {
  if (round < 1) throw std::invalid_argument("sample_near_targets: round must be >= 1");
  if (count <= 0) return;
  if (targets.empty()) target_attempts = 0;
  const SamplingParameters& p = s.params;
  const bool per_piece = p.radius_bound == "support";
  if (!per_piece && p.radius_bound != "rho")
    throw std::invalid_argument("--radius-bound must be support or rho");
  CollisionChecker checker(part.shape.pieces, gripper.pieces, p.depth_backend);
  const CounterRandom rng(p.seed);
  const double ts = p.theta_scale, rho = part.rho, nu = p.nu, eps = p.eps;
  const BBox box = s.box;
  const double w = box.xmax - box.xmin, h = box.ymax - box.ymin;
  const size_t t_count = targets.size();
  if (s.round.size() != s.size()) s.round.resize(s.size(), 0);

  struct Result {
    double x, y, theta, depth, radius;
  };
  const size_t block = 1 << 14;
  std::unique_ptr<Result[]> res(new Result[block]);
  int64_t kept = 0;
  const uint64_t first = uint64_t(s.attempts);  // this round's attempt indices start here
  uint64_t k0 = 0;
  while (kept < count) {
    if (k0 >= (uint64_t(1) << 24) && kept == 0)
      throw InputError(s.geometry.part_file + " / " + s.geometry.gripper_file +
                       ": refinement found no colliding pose in " + std::to_string(k0) +
                       " attempts");
    size_t nb = block;
    if (k0 < uint64_t(target_attempts)) nb = size_t(std::min<uint64_t>(nb, target_attempts - k0));
    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, nb, 256), [&](const tbb::blocked_range<size_t>& r) {
          for (size_t j = r.begin(); j != r.end(); ++j) {
            const uint64_t k = k0 + j, a = first + k;
            double x, y, theta;
            if (k < uint64_t(target_attempts)) {
              const RefinementTarget& t = targets[k % t_count];
              const double hw = t.half_width;
              x = t.center[0] + hw * (2 * rng.uniform(a, 0) - 1);
              y = t.center[1] + hw * (2 * rng.uniform(a, 1) - 1);
              theta = wrap_theta((t.center[2] + hw * (2 * rng.uniform(a, 2) - 1)) / ts);
            } else {
              x = box.xmin + w * rng.uniform(a, 0);
              y = box.ymin + h * rng.uniform(a, 1);
              theta = kTwoPi * rng.uniform(a, 2);
            }
            Result& out = res[j];
            out = {x, y, theta, 0, 0};
            if (!(x >= box.xmin && x <= box.xmax && y >= box.ymin && y <= box.ymax)) continue;
            const Pose q{x, y, theta};
            if (per_piece) {
              const auto dc = checker.depth_and_clearance(q, ts, eps, true);
              out.depth = dc.depth;
              out.radius = nu * dc.clearance;
            } else {
              out.depth = checker.penetration_depth(q);
              out.radius = ball_radius(out.depth, rho, ts, nu, eps);
            }
          }
        });
    size_t used = nb;
    for (size_t j = 0; j < nb; ++j) {
      const Result& r = res[j];
      if (!(r.radius > 0)) continue;
      s.x.push_back(r.x);
      s.y.push_back(r.y);
      s.theta.push_back(r.theta);
      s.depth.push_back(r.depth);
      s.radius.push_back(r.radius);
      s.attempt.push_back(int64_t(first + k0 + j));
      s.round.push_back(round);
      if (++kept == count) {
        used = j + 1;
        break;
      }
    }
    k0 += used;
  }
  s.attempts = int64_t(first + k0);
  s.acceptance_rate = s.attempts > 0 ? double(s.size()) / double(s.attempts) : 0;
}

std::vector<RefinementTarget> boundary_targets(const SampleSet& s, double scale) {
  std::vector<RefinementTarget> out;
  out.reserve(s.size());
  const double ts = s.params.theta_scale;
  for (size_t i = 0; i < s.size(); ++i)
    out.push_back({{s.x[i], s.y[i], ts * s.theta[i]}, scale * s.radius[i]});
  return out;
}

std::vector<RefinementTarget> thin_wall_targets(const PartFrame& part, const PreparedShape& gripper,
                                                const SampleSet& s, double factor) {
  std::vector<RefinementTarget> out;
  const size_t m = s.size();
  if (m == 0 || !(factor > 0)) return out;
  const double ts = s.params.theta_scale;
  const double volume = s.acceptance_rate * (s.box.xmax - s.box.xmin) *
                        (s.box.ymax - s.box.ymin) * kTwoPi * ts;
  const double spacing = std::cbrt(volume / double(m));
  if (!(spacing > 0) || !std::isfinite(spacing)) return out;
  CollisionChecker checker(part.shape.pieces, gripper.pieces, s.params.depth_backend);
  std::vector<double> thickness(m);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, m, 256), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i != r.end(); ++i)
      thickness[i] = checker.wall_thickness({s.x[i], s.y[i], s.theta[i]});
  });
  for (size_t i = 0; i < m; ++i)
    if (thickness[i] < factor * spacing)
      out.push_back({{s.x[i], s.y[i], ts * s.theta[i]}, thickness[i]});
  // The walls' waists from the geometry, where the samples show thin walls at all (the
  // reference pairs have no face pair that thin from 6,000 samples: their samples are as
  // they were).
  if (out.empty()) return out;
  const std::vector<RefinementTarget> faces =
      facing_wall_targets(checker, ts, kFacingThinSpacings * spacing, factor * spacing);
  out.insert(out.end(), faces.begin(), faces.end());
  return out;
}

}  // namespace ebcs
