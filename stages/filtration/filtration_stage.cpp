#include "stages/filtration/filtration_stage.h"

#include <tbb/global_control.h>

#include <stdexcept>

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
  for (double a : o.angles_deg) out.directions.push_back(make_filtration(c.complex, a, o.force));
  out.timings["filtration"] = t.seconds();
  return out;
}

}  // namespace ebcs
