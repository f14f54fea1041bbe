#include "stages/filtration/filtration_stage.h"

#include <tbb/global_control.h>

#include <stdexcept>

#include "common/util/errors.h"
#include "common/util/progress.h"
#include "common/util/timer.h"

namespace ebcs {

FiltrationFile run_filtration_stage(const ComplexFile& c, const FiltrationStageOptions& o) {
  if (o.angles_deg.empty()) throw std::invalid_argument("at least one --direction is needed");
  if (!(o.force > 0)) throw std::invalid_argument("--force-bound must be positive");
  FiltrationFile out;
  out.complex_content_sha256 = complex_content_sha256(c);
  out.threads =
      int64_t(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
  Timer t;
  const size_t m = o.angles_deg.size();
  for (size_t k = 0; k < m; ++k) {
    // One line per direction (a direction is one sort of every simplex: seconds to minutes).
    const std::string which = "direction " + std::to_string(k + 1) + "/" + std::to_string(m);
    ProgressStep step(o.quiet,
                      which + " (" + format_number(o.angles_deg[k]) + " deg): ordering " +
                          std::to_string(c.complex.num_vertices() + c.complex.num_edges() +
                                         c.complex.num_triangles() + c.complex.num_tetrahedra()) +
                          " simplices",
                      which);
    out.directions.push_back(make_filtration(c.complex, o.angles_deg[k], o.force));
    step.done();
  }
  out.timings["filtration"] = t.seconds();
  return out;
}

}  // namespace ebcs
