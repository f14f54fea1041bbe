#pragma once
// The filtration stage as a library function (ebcs-filtration is a thin front end).
#include <vector>

#include "common/cages/certified_walls.h"
#include "common/cages/escape_carving.h"
#include "common/io/complex_file.h"
#include "common/io/filtration_file.h"

namespace ebcs {

struct FiltrationStageOptions {
  std::vector<double> angles_deg = {kDefaultDirectionDeg};
  double force = kDefaultForceBound;  // F, the force bound
  // Escape carving (common/cages/escape_carving.h) of each direction's best cages; 0: none.
  int carve_cages = kDefaultCarveCages;
  bool quiet = true;                  // false: a progress line on stderr per direction
  // The complex's certified walls (common/cages/certified_walls.h), when the caller has them
  // (they depend on the complex only: a run of several directions computes them once);
  // null: run_filtration_stage computes them.
  const WholeInCollision* walls = nullptr;
  // finite_candidates(complex, walls) for those walls, when the caller has them (they too
  // depend on the complex and the walls only); null: run_filtration_stage makes them.
  const FiniteCandidates* candidates = nullptr;
  // The complex's centroid tests (common/cages/centroid_tests.h), shared with the other
  // directions and the cages when the caller has them; null: carving tests its own.
  const CentroidTests* centroid_tests = nullptr;
  // The scene's checker with the complex's depth backend (as make_scene_checker(geometry,
  // complex_depth_backend(complex)) makes it), for the walls and carving, when the caller has
  // one: the directions of a run share it (preparing the part decomposes it: 23 ms for a
  // part of 8,000 vertices). Null: the stage makes its own.
  const CollisionChecker* checker = nullptr;
};

FiltrationFile run_filtration_stage(const ComplexFile& complex,
                                    const FiltrationStageOptions& options);

// The certified walls of a complex file, with its scene and radius rule; `checker`: the scene's
// with the complex's depth backend, if the caller has it (null: made here).
WholeInCollision complex_walls(const ComplexFile& complex,
                               const CollisionChecker* checker = nullptr);

}  // namespace ebcs
