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
  // The complex's centroid tests (common/cages/centroid_tests.h), shared with the other
  // directions and the cages when the caller has them; null: carving tests its own.
  const CentroidTests* centroid_tests = nullptr;
};

FiltrationFile run_filtration_stage(const ComplexFile& complex,
                                    const FiltrationStageOptions& options);

// The certified walls of a complex file, with its scene and radius rule.
WholeInCollision complex_walls(const ComplexFile& complex);

}  // namespace ebcs
