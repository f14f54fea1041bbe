#pragma once
// The samples of a run: kept colliding poses with their sound ball radii, the parameters that
// drew them and what adaptive refinement did (the record; common/io/samples_file.h writes and
// reads it as the samples file).
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "common/geometry/embedded_geometry.h"
#include "common/geometry/shape.h"

namespace ebcs {

// Sampling defaults (with kDefaultNu, kDefaultEps, kDefaultThetaScaleFactor in common/lift/lift.h
// and kDefaultDepthBackend in common/collision/collision_checker.h).
constexpr int64_t kDefaultSamples = 200000;
constexpr uint64_t kDefaultSeed = 1;
// "support": per-piece rotation bound; "rho": the whole part's (common/sampling/sampling.h).
constexpr const char* kDefaultRadiusBound = "support";

struct SamplingParameters {
  int64_t samples = kDefaultSamples;  // kept samples to draw
  uint64_t seed = kDefaultSeed;
  double nu = 0;                  // shrink factor
  double eps = 0;                 // depth tolerance
  double theta_scale_factor = 0;  // s = factor * rho unless theta_scale > 0
  double theta_scale = 0;         // the s used (resolved)
  std::string depth_backend;
  std::string radius_bound;  // "support" or "rho" (see SampleStageOptions)
  int64_t max_attempts = 0;  // 0 = no limit
  // Adaptive refinement (pipelines/synthesize/refine.h): rounds after the uniform pass (0:
  // uniform sampling) and the uniform pass's share of the samples. Part of the parameter
  // text only when rounds > 0, so uniform files keep their identity.
  int64_t refine_rounds = 0;
  double refine_first_fraction = 0;
};

// What adaptive refinement did (pipelines/synthesize/refine.h), kept with its samples so a
// rerun that reuses them reports the same: per round (0 = the uniform pass) the samples kept,
// the attempts made and the targets drawn near, and the best escape energy over all
// directions measured on the samples of the earlier rounds, before that round drew (rounds
// >= 1; the final value is the run's own best). Empty for uniform sampling.
struct RefinementRecord {
  std::vector<int64_t> samples_per_round;
  std::vector<int64_t> attempts_per_round;
  std::vector<int64_t> targets_per_round;     // rounds >= 1
  std::vector<double> best_energy_per_round;  // rounds >= 1 (-inf: no cage yet)
};

struct SampleSet {
  // Kept samples, in increasing attempt index.
  std::vector<double> x, y, theta;  // theta in [0, 2 pi), radians
  std::vector<double> depth;        // penetration-depth lower bound
  std::vector<double> radius;       // sound ball radius in the lifted space
  std::vector<int64_t> attempt;     // attempt index that produced the sample
  // Adaptive refinement round of each sample (0: the uniform pass); empty means all 0.
  std::vector<int32_t> round;
  RefinementRecord refinement;

  SamplingParameters params;
  EmbeddedGeometry geometry;  // so later stages need no other input
  BBox box;                   // the pose box (x, y) that provably contains every colliding pose
  int64_t attempts = 0;
  double acceptance_rate = 0;
  int64_t threads = 0;
  std::string ebcs_version;  // the ebcs that wrote the file (provenance), "" for new sets
  std::map<std::string, double> timings;  // phase -> seconds

  size_t size() const { return x.size(); }
};

}  // namespace ebcs
