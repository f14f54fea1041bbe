#pragma once
// ebcs-synthesize: every stage in one run, one complex for all directions (docs/design.md). The
// driver calls the same stage functions the executables do and leaves each stage's file in
// the output folder; a stage whose file is there with matching provenance is not redone.
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/geometry/shape.h"
#include "common/io/cages_file.h"
#include "common/io/output_folder.h"
#include "common/cages/cages.h"
#include "common/collision/collision_checker.h"
#include "common/persistence/force_mode.h"
#include "common/io/samples_file.h"
#include "common/lift/lift.h"
#include "common/persistence/filtration.h"
#include "common/persistence/persistence.h"
#include "pipelines/synthesize/refine.h"

namespace ebcs {

// Push defaults: M directions evenly spaced over [center - limit, center + limit] (degrees).
constexpr int kDefaultPushDirections = 5;
constexpr double kDefaultPushAngleLimit = 45;
constexpr double kDefaultPushCenter = kDefaultDirectionDeg;

struct SynthesizeOptions {
  std::string part_file, gripper_file, out_dir;
  std::optional<Vec2> rotation_center;
  // Sampling.
  int64_t samples = kDefaultSamples;
  uint64_t seed = kDefaultSeed;
  double nu = kDefaultNu, eps = kDefaultEps, theta_scale_factor = kDefaultThetaScaleFactor,
         theta_scale = 0;
  std::string depth_backend = kDefaultDepthBackend;
  std::string radius_bound = kDefaultRadiusBound;
  // Adaptive refinement (pipelines/synthesize/refine.h): rounds (0 = uniform sampling;
  // kAutoRefineRounds = default_refine_rounds(samples), resolved by run_synthesis), the
  // share of --samples in the uniform pass, and a time budget for the rounds (0 = none).
  int refine = kAutoRefineRounds;
  double refine_first_fraction = kAutoRefineFirstFraction;  // resolved like `refine`
  double time_budget = 0;
  // Directions: gravity uses `direction`; push uses `angles` if given, else M directions
  // evenly spaced over [center - limit, center + limit].
  ForceMode mode = ForceMode::kGravity;
  double direction = kDefaultDirectionDeg;
  int directions = kDefaultPushDirections;
  double angle_limit = kDefaultPushAngleLimit, center = kDefaultPushCenter;
  std::vector<double> angles;
  double force_bound = kDefaultForceBound;
  // Escape carving of each direction's best cages (common/cages/escape_carving.h); 0: none.
  int carve_cages = kDefaultCarveCages;
  // Persistence and cages.
  PersistenceCheck engine = PersistenceCheck::kNone;  // --engine, parsed where it comes in
  double min_energy = kDefaultMinEnergy;  // u_t; kDefaultMinEnergy: relative to the scene
  // The defaults that resolve_scene_defaults (steps.h) took relative to the scene: name ->
  // its rule (summary.json "relative_defaults").
  std::map<std::string, std::string> relative_defaults;
  bool force = false;  // redo every stage
  // Write each computed direction's filtration-k.h5 (false: --no-filtration-files). Only a
  // direction whose cages must be redone reads it back, so a run that keeps only cages (the
  // sweep's temporary direction jobs) need not write 55 MB per direction at 200k samples.
  bool filtration_files = true;
  // A second run into a folder that a run is writing waits for it (kWait) or fails naming its
  // pid (kFail); the folder stays locked while the run writes (FolderLock).
  LockMode lock = LockMode::kWait;
  // Keep the lock in SynthesizeResult::lock after returning (ebcs-synthesize does, for
  // --verify and --render); otherwise it is released when run_synthesis returns.
  bool keep_lock = false;
  bool quiet = true;
  int top = 5;  // cages per direction in the printed table
  // Which direction options the caller set (on the command line or in a config file); the
  // defaults above fill the others. validate_options refuses the ones that do not fit the mode.
  struct Given {
    bool direction = false, directions = false, angle_limit = false, center = false;
  } given;
};

// Refuses, with UsageError (exit code 2) naming the option and the allowed values, options
// that do not fit the mode (--angles or --directions/--angle-limit/--center in gravity mode,
// --direction in push mode, --angles with --directions/--angle-limit/--center), the same
// direction twice, and numbers out of range. run_synthesis calls it before it reads or
// writes anything.
void validate_options(const SynthesizeOptions& o);

// `o` with the defaults that depend on other options filled in (--refine not given: rounds
// by --samples, default_refine_rounds), as run_synthesis uses and records them.
SynthesizeOptions resolved_options(const SynthesizeOptions& o);

// The directions a run will use, in order.
std::vector<double> synthesis_angles(const SynthesizeOptions& o);

// One direction of a run: its files (names inside the output folder) and what was reused.
struct DirectionRun {
  double angle_deg = 0;
  std::string filtration_file, cages_file;
  bool filtration_reused = false, persistence_reused = false;
  std::map<std::string, double> timings;  // this direction's stage times (s)
  // The content hashes that the two files record in their provenance.
  std::string filtration_content_sha256, cages_content_sha256;
};

struct SynthesizeResult {
  std::string out_dir;          // the folder its summary.json and cages.csv went to
  CagesFile cages;              // all directions
  std::vector<size_t> ranking;  // direction indices, best first
  std::map<std::string, double> timings;
  std::map<std::string, bool> reused;  // stage -> its file was reused (for every direction)
  std::vector<DirectionRun> runs;      // per direction, in the order of cages.directions
  std::vector<std::string> removed;    // stale per-direction files removed from the folder
  std::vector<std::string> warnings;   // also printed on stderr unless quiet
  RefinementRecord refinement;         // what refinement did (also for reused samples)
  std::string summary_json;
  // Stage file name -> the content hash it records in its provenance (summary.json
  // "stage_files"): which files this summary was made from.
  std::map<std::string, std::string> stage_hashes;
  // The earlier run's summary.json, cages.csv, ... removed before a stage file changed.
  std::vector<std::string> invalidated;
  // The folder's lock; the caller keeps it while it writes more there (--verify, --render).
  std::shared_ptr<FolderLock> lock;
};

SynthesizeResult run_synthesis(const SynthesizeOptions& options);

// The short table of ranked directions and their best cages.
std::string cage_table(const SynthesizeResult& result, int top);

}  // namespace ebcs
