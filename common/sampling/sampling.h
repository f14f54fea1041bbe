#pragma once
// The sampling kernel (docs/design.md, "Sampling and the ball radius"): colliding poses of a
// prepared part and gripper with sound ball radii, deterministic for any thread count. The
// sample stage (stages/sample/sample_stage.h) reads the input files and calls it.
#include <optional>
#include <string>

#include "common/collision/collision_checker.h"
#include "common/geometry/shape_io.h"
#include "common/sampling/sample_set.h"
#include "common/lift/lift.h"

namespace ebcs {

struct SamplingOptions {
  std::string part_file, gripper_file;
  std::optional<Vec2> rotation_center;  // default: the part's area centroid
  int64_t samples = kDefaultSamples;
  uint64_t seed = kDefaultSeed;
  double nu = kDefaultNu;
  double eps = kDefaultEps;  // kDefaultEps: relative to the scene (resolve_eps); else absolute
  double theta_scale_factor = kDefaultThetaScaleFactor;
  double theta_scale = 0;  // > 0 overrides factor * rho
  std::string depth_backend = kDefaultDepthBackend;
  // "support": per-piece rotation bound (never smaller, see CollisionChecker::
  // depth_and_clearance); "rho": docs/design.md's r = nu max(depth - eps, 0) / sqrt(1 + rho^2/s^2).
  std::string radius_bound = kDefaultRadiusBound;
  int64_t max_attempts = 0;  // 0: no limit (a gripper the part never touches is an error)
  bool quiet = true;
};

// The box of poses (x, y) that can collide: a colliding pose puts some part point (within rho
// of (x, y)) inside the gripper, so (x, y) lies in the gripper's box grown by rho. Exactly
// those poses matter; a pose outside is never in collision (closed box: touching is free).
BBox colliding_pose_box(const BBox& gripper_box, double rho);

// The theta scale s the options ask for: --theta-scale, else factor * rho, else (factor 0)
// auto_theta_scale from the part's pieces (common/lift/lift.h).
double resolve_theta_scale(const PartFrame& part, const SamplingOptions& options);

// The depth tolerance the options ask for: --eps when given (>= 0), else default_eps(rho, M)
// (common/lift/lift.h) with M the largest |coordinate| of the pose box.
double resolve_eps(const PartFrame& part, const BBox& gripper_box, const SamplingOptions& options);

// The sampling kernel on prepared inputs: deterministic for any thread count.
SampleSet sample_poses(const PartFrame& part, const PreparedShape& gripper,
                       const SamplingOptions& options);

}  // namespace ebcs
