#pragma once
// ebcs-synthesize: every stage in one run, one complex for all directions (DESIGN.md). The
// driver calls the same stage functions the executables do and leaves each stage's file in
// the output folder; a stage whose file is there with matching provenance is not redone.
#include <optional>
#include <string>
#include <vector>

#include "common/geometry/shape.h"
#include "common/io/cages_file.h"
#include "common/lift/lift.h"

namespace ebcs {

struct SynthesizeOptions {
  std::string part_file, gripper_file, out_dir;
  std::optional<Vec2> rotation_center;
  // Sampling.
  int64_t samples = 200000;
  uint64_t seed = 1;
  double nu = kDefaultNu, eps = kDefaultEps, theta_scale_factor = kDefaultThetaScaleFactor,
         theta_scale = 0;
  std::string depth_backend = "exact";
  std::string radius_bound = "support";
  // Directions: gravity uses `direction`; push uses `angles` if given, else M directions
  // evenly spaced over [center - limit, center + limit].
  std::string mode = "gravity";  // or "push"
  double direction = 90;
  int directions = 5;
  double angle_limit = 45, center = 90;
  std::vector<double> angles;
  double force_bound = 1;
  // Persistence and cages.
  std::string engine = "union-find";
  double min_energy = 0.5;
  bool force = false;  // redo every stage
  bool quiet = true;
  int top = 5;  // cages per direction in the printed table
};

// The directions a run will use, in order.
std::vector<double> synthesis_angles(const SynthesizeOptions& o);

struct SynthesizeResult {
  CagesFile cages;                 // all directions
  std::vector<size_t> ranking;     // direction indices, best first
  std::map<std::string, double> timings;
  std::map<std::string, bool> reused;  // stage -> its file was reused
  std::string summary_json;
};

SynthesizeResult run_synthesis(const SynthesizeOptions& options);

// The short table of ranked directions and their best cages.
std::string cage_table(const SynthesizeResult& result, int top);

}  // namespace ebcs
