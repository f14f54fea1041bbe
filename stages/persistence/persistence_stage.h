#pragma once
// The persistence stage as a library function (ebcs-persistence is a thin front end):
// H2 pairs per direction, then cages from the voids.
#include <memory>
#include <string>

#include "common/cages/cages.h"
#include "common/collision/collision_checker.h"
#include "common/io/cages_file.h"
#include "common/io/complex_file.h"
#include "common/io/filtration_file.h"
#include "common/persistence/persistence.h"

namespace ebcs {

struct PersistenceStageOptions {
  PersistenceCheck engine = PersistenceCheck::kNone;  // --engine, parsed where it comes in
  // u_t; kDefaultMinEnergy: relative to the scene (common/cages/cages.h), resolved by
  // resolved_persistence_options from the complex's rho and the direction's force.
  double min_energy = kDefaultMinEnergy;
  bool push = false;                      // pushing: check reachability along the push direction
  bool quiet = true;  // false: run_persistence_stage prints a progress line per direction
  // The complex's centroid tests (common/cages/centroid_tests.h), shared by its directions;
  // null: run_persistence_stage makes one for its directions, run_persistence_direction tests
  // its own.
  const CentroidTests* centroid_tests = nullptr;
};

std::map<std::string, std::string> persistence_parameter_text(const PersistenceStageOptions& o);

// `o` with the relative u_t resolved for a part of radius rho and force bound `force` (an
// explicit min_energy stays as given).
PersistenceStageOptions resolved_persistence_options(PersistenceStageOptions o, double rho,
                                                     double force);

// A collision checker on the part and gripper embedded in the complex file.
std::unique_ptr<CollisionChecker> make_checker(const EmbeddedGeometry& geometry);

// One direction: pairs and cages. PHAT gives pairs only; cages then come from union-find's
// void structure, which is computed too (and the pairs checked equal).
DirectionCages run_persistence_direction(const ComplexFile& complex, const Filtration& filtration,
                                         const CollisionChecker& checker,
                                         const PersistenceStageOptions& options,
                                         std::map<std::string, double>* timings = nullptr);

// Every direction of the filtration file, one at a time (so only one order is in memory).
CagesFile run_persistence_stage(const ComplexFile& complex, const std::string& filtration_path,
                                const PersistenceStageOptions& options);

}  // namespace ebcs
