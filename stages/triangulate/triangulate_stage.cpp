#include "stages/triangulate/triangulate_stage.h"

#include <tbb/task_group.h>

#include <cstdio>

#include "common/util/text.h"
#include "common/util/threads.h"
#include "common/util/timer.h"

namespace ebcs {

std::map<std::string, std::string> triangulation_parameter_text(const TriangulateStageOptions& o) {
  std::map<std::string, std::string> p;
  p["initial_padding_fraction"] = exact_text(o.complex.initial_padding_fraction);
  p["frame_margin_fraction"] = exact_text(o.complex.frame_margin_fraction);
  p["alpha"] = "0";
  return p;
}

ComplexFile run_triangulate_stage(const SampleSet& s, const TriangulateStageOptions& o) {
  Timer t;
  ComplexFile out;
  PeriodicComplexReport report;
  // The provenance hash of the samples runs beside the triangulation (whose CGAL insertion
  // leaves a core idle).
  tbb::task_group hashing;
  hashing.run([&] { out.samples_content_sha256 = samples_content_sha256(s); });
  out.complex = build_periodic_complex(s.x, s.y, s.theta, s.radius, s.params.theta_scale, s.box,
                                       o.complex, &report);
  hashing.wait();
  out.geometry = s.geometry;
  out.parameters = sampling_parameter_text(s);
  for (const auto& [k, v] : triangulation_parameter_text(o))
    out.parameters["triangulation." + k] = v;
  out.euler_whole = report.euler_whole;
  out.hidden_samples = report.hidden_samples;
  out.frame_points = report.frame_points;
  out.padding = report.padding;
  out.threads =
      int64_t(run_threads());
  out.timings = report.timings;
  out.timings["stage"] = t.seconds();
  return out;
}

}  // namespace ebcs
