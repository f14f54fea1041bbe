#pragma once
// The filtration stage as a library function (ebcs-filtration is a thin front end).
#include <vector>

#include "common/io/complex_file.h"
#include "common/io/filtration_file.h"

namespace ebcs {

struct FiltrationStageOptions {
  std::vector<double> angles_deg = {kDefaultDirectionDeg};
  double force = kDefaultForceBound;  // F, the force bound
  bool quiet = true;                  // false: a progress line on stderr per direction
};

FiltrationFile run_filtration_stage(const ComplexFile& complex,
                                    const FiltrationStageOptions& options);

}  // namespace ebcs
