#pragma once
// The triangulation stage as a library function (ebcs-triangulate is a thin front end).
#include <string>

#include "common/complex/periodic_complex.h"
#include "common/io/complex_file.h"
#include "common/io/samples_file.h"

namespace ebcs {

struct TriangulateStageOptions {
  PeriodicComplexOptions complex;
  bool quiet = true;
};

// The parameters of this stage as text (what provenance and reuse checks compare).
std::map<std::string, std::string> triangulation_parameter_text(const TriangulateStageOptions& o);

ComplexFile run_triangulate_stage(const SampleSet& samples, const TriangulateStageOptions& options);

}  // namespace ebcs
