#pragma once
// What ebcs-verify proves of a run's cages (the record; common/io/verify_file.h writes and
// reads it as the verify file): per direction and cage the lower bound u-, the upper bound u+
// proved by a checked escape path, and the path.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "common/geometry/shape.h"
#include "common/persistence/filtration.h"

namespace ebcs {

// Its fields are listed once, in common/verify/verified_cage_fields.h: a new field goes there
// too (the verify file, verify.json and Python follow).
struct VerifiedCage {
  int64_t cage_index = 0;  // row of the direction's cages in its cages file (rank - 1)
  Pose pose;
  double potential = 0;            // P(q)
  double escape_energy = 0;        // u- from the cages file (+inf: complete cage)
  bool found = false;              // an escape path was found
  double escape_level_upper = 0;   // L, the path's highest potential (+inf when not found)
  double escape_energy_upper = 0;  // u+ = L - P(q) (+inf when not found)
  bool broken = false;             // u+ < u- beyond the tolerance: a broken lower bound
  double seconds = 0;
  std::string planner;
  std::vector<Pose> path;  // start (the cage pose) first, the last outside the pose box
  double path_length = 0;  // lifted length
};

struct VerifiedDirection {
  double angle_deg = kDefaultDirectionDeg, force = kDefaultForceBound;
  std::string cages_file;  // name inside the run folder
  std::vector<VerifiedCage> cages;
};

struct VerifyFile {
  std::vector<VerifiedDirection> directions;
  std::map<std::string, std::string> parameters;  // planner, time_limit, ...
  double tolerance = 0;                           // the broken-bound tolerance used (relative)
  int64_t threads = 0;
  std::string ebcs_version;
  std::map<std::string, double> timings;
};

}  // namespace ebcs
