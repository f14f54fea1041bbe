#pragma once
// The filtration stage as a library function (ebcs-filtration is a thin front end).
#include <vector>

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
};

FiltrationFile run_filtration_stage(const ComplexFile& complex,
                                    const FiltrationStageOptions& options);

}  // namespace ebcs
