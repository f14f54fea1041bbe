#pragma once
// ebcs-verify: two-sided certificates. For each reported cage of a run folder (summary.json,
// samples.h5, cages-<k>.h5 from ebcs-synthesize) find a checked escape path from the cage pose
// to outside the pose box; its highest potential L proves u+ = L - P(q) >= the true escape
// energy >= u- (the printed lower bound). Writes RUN_DIR/verify.h5 (format ebcs-verify) and
// RUN_DIR/verify.json. A u+ below u- (beyond kBoundTolerance) is a broken lower bound:
// the cage is named, the path written, and the executable exits with kExitBrokenBound.
#include <cstdint>
#include <string>
#include <vector>

#include "common/io/verify_file.h"
#include "common/verify/bounds.h"
#include "common/util/errors.h"

namespace ebcs {

// Exit code when some u+ < u-: kExitBrokenBound (4), in the table of common/util/errors.h. What
// counts as broken is the rule of common/verify/bounds.h (breaks_lower_bound, kBoundTolerance).

struct VerifyOptions {
  std::string run_dir;
  std::string planner = "lattice";  // lattice, rrtstar, prmstar, rrtconnect, rrt
  double time_limit = 10;           // seconds per cage
  int64_t cages = 0;                // the first N cages of each direction (0: all)
  uint64_t seed = 1;                // OMPL planners' random seed
  bool quiet = true;
};

std::vector<std::string> verify_planner_names();

struct VerifyResult {
  VerifyFile file;
  std::string json;                 // what verify.json holds
  std::vector<std::string> broken;  // one message per broken bound
};

// Throws UsageError for bad options, InputError for a run folder that cannot be read.
VerifyResult run_verify(const VerifyOptions& options);

// Adds the upper bounds to the run's summary.json (per verified cage `escape_energy_upper`,
// a number or "none" when no path was found, `verify_planner`, `verify_seconds`; the same for
// "best"; a top-level "verify" block) and an `escape_energy_upper` column to cages.csv
// (empty for a cage that was not verified). Both are rewritten atomically; running it again
// replaces the earlier values.
void merge_verify_into_run(const std::string& run_dir, const VerifyResult& result);

// The table of verified cages: direction, cage, u-, u+, u+/u-, seconds.
std::string verify_table(const VerifyResult& result);

}  // namespace ebcs
