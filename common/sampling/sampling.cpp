#include "common/sampling/sampling.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "common/collision/certified_radius.h"
#include "common/collision/collision_checker.h"
#include "common/lift/lift.h"
#include "common/util/errors.h"
#include "common/util/progress.h"
#include "common/util/random.h"
#include "common/util/run_observer.h"
#include "common/util/sha256.h"
#include "common/util/threads.h"
#include "common/util/timer.h"

namespace ebcs {

BBox colliding_pose_box(const BBox& g, double rho) {
  return {g.xmin - rho, g.ymin - rho, g.xmax + rho, g.ymax + rho};
}

double resolve_theta_scale(const PartFrame& part, const SamplingOptions& o) {
  if (o.theta_scale > 0) return o.theta_scale;
  if (o.theta_scale_factor > 0) return o.theta_scale_factor * part.rho;
  return auto_theta_scale(part.rho, max_rotation_lipschitz(part.shape));
}

double resolve_eps(const PartFrame& part, const BBox& gripper_box, const SamplingOptions& o) {
  if (o.eps != kDefaultEps) return o.eps;
  const BBox b = colliding_pose_box(gripper_box, part.rho);
  const double m =
      std::max({std::fabs(b.xmin), std::fabs(b.xmax), std::fabs(b.ymin), std::fabs(b.ymax)});
  return default_eps(part.rho, m);
}

namespace {

// Attempts are evaluated in blocks; within a block every attempt is independent (its pose is
// a pure function of seed and attempt index) and the kept ones are appended in attempt
// order, so the result is the first N kept attempts whatever the threads or block sizes.
struct AttemptResult {
  double x, y, theta, depth, radius;
  bool kept;
};

}  // namespace

SampleSet sample_poses(const PartFrame& part, const PreparedShape& gripper,
                       const SamplingOptions& o) {
  if (o.samples <= 0) throw std::invalid_argument("--samples must be positive");
  if (!(o.nu > 0 && o.nu <= 1)) throw std::invalid_argument("--nu must be in (0, 1]");
  if (!(o.eps >= 0 || o.eps == kDefaultEps)) throw std::invalid_argument("--eps must be >= 0");
  if (!(part.rho > 0))
    throw InputError(o.part_file + ": part has zero extent around its rotation centre");

  Timer total;
  SampleSet s;
  s.params.samples = o.samples;
  s.params.seed = o.seed;
  s.params.nu = o.nu;
  s.params.eps = resolve_eps(part, gripper.box, o);
  s.params.theta_scale_factor = o.theta_scale_factor;
  CollisionChecker checker(part.shape.pieces, gripper.pieces, o.depth_backend);
  s.params.theta_scale = resolve_theta_scale(part, o);
  if (!(s.params.theta_scale > 0)) throw std::invalid_argument("theta scale must be positive");
  s.params.depth_backend = o.depth_backend;
  s.params.radius_bound = o.radius_bound;
  s.params.max_attempts = o.max_attempts;
  s.geometry.part_wkt = part.shape.wkt;
  s.geometry.gripper_wkt = gripper.wkt;
  s.geometry.part_sha256 = sha256_hex(s.geometry.part_wkt);
  s.geometry.gripper_sha256 = sha256_hex(s.geometry.gripper_wkt);
  s.geometry.part_file = o.part_file;
  s.geometry.gripper_file = o.gripper_file;
  s.geometry.rotation_center = part.rotation_center;
  s.geometry.rho = part.rho;
  s.box = colliding_pose_box(gripper.box, part.rho);
  s.threads =
      int64_t(run_threads());

  const CounterRandom rng(o.seed);
  const BBox box = s.box;
  const double w = box.xmax - box.xmin, h = box.ymax - box.ymin;
  const double rho = part.rho, ts = s.params.theta_scale, nu = o.nu, eps = s.params.eps;
  const RadiusRule rule{ts, nu, eps, rho, radius_rule_per_piece(o.radius_bound)};

  const size_t n = size_t(o.samples);
  s.x.reserve(n);
  s.y.reserve(n);
  s.theta.reserve(n);
  s.depth.reserve(n);
  s.radius.reserve(n);
  s.attempt.reserve(n);

  ProgressBar bar("sampling", o.samples, o.quiet);
  // Results of one block, allocated without initialisation so the parallel loop is the first
  // to touch the memory (a zero-filling resize would be a serial pass over it).
  std::unique_ptr<AttemptResult[]> block;
  size_t block_capacity = 0;
  uint64_t next_attempt = 0;
  size_t block_size = 1 << 14;
  while (s.x.size() < n) {
    if (o.max_attempts > 0 && next_attempt >= uint64_t(o.max_attempts)) break;
    if (o.max_attempts > 0)
      block_size = std::min<size_t>(block_size, o.max_attempts - next_attempt);
    if (block_size > block_capacity) {
      block.reset(new AttemptResult[block_size]);
      block_capacity = block_size;
    }
    const uint64_t base = next_attempt;
    tbb::parallel_for(tbb::blocked_range<size_t>(0, block_size, 256),
                      [&](const tbb::blocked_range<size_t>& r) {
                        checkpoint();  // a stop request (run_observer.h), on the caller's thread
                        for (size_t k = r.begin(); k != r.end(); ++k) {
                          const uint64_t a = base + k;
                          Pose q{box.xmin + w * rng.uniform(a, 0), box.ymin + h * rng.uniform(a, 1),
                                 kTwoPi * rng.uniform(a, 2)};
                          const CertifiedBall b = certified_ball(checker, q, rule);
                          block[k] = {q.x, q.y, q.theta, b.depth, b.radius, b.radius > 0};
                        }
                      });
    size_t kept_in_block = 0;
    for (size_t k = 0; k < block_size && s.x.size() < n; ++k) {
      const AttemptResult& a = block[k];
      if (!a.kept) continue;
      ++kept_in_block;
      s.x.push_back(a.x);
      s.y.push_back(a.y);
      s.theta.push_back(a.theta);
      s.depth.push_back(a.depth);
      s.radius.push_back(a.radius);
      s.attempt.push_back(int64_t(base + k));
      if (s.x.size() == n) next_attempt = base + k + 1;
    }
    if (s.x.size() < n) next_attempt = base + block_size;
    bar.update(int64_t(s.x.size()));
    // Size the next block from the acceptance seen so far (deterministic: it depends only on
    // the results), so threads stay busy without evaluating many attempts past the end.
    const double rate = double(s.x.size() + 1) / double(next_attempt + 1);
    const double need = double(n - s.x.size()) / rate;
    block_size = size_t(std::clamp(need * 1.05 + 1024.0, 4096.0, 4194304.0));
    if (next_attempt >= (uint64_t(1) << 24) && s.x.empty())
      throw InputError(o.part_file + " / " + o.gripper_file + ": no colliding pose found in " +
                       std::to_string(next_attempt) +
                       " attempts (do the part and gripper overlap anywhere?)");
  }
  bar.finish();
  s.attempts = int64_t(next_attempt);
  s.acceptance_rate = s.attempts > 0 ? double(s.size()) / double(s.attempts) : 0;
  s.timings["sampling"] = total.seconds();
  return s;
}

}  // namespace ebcs
