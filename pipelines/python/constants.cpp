// What the Python side must agree on with the C++, taken from the C++ (issue 28, "one source of
// truth"): the pair status codes of cages files, the verify planners, the push angle rule, the
// defaults, the stage file formats, the exit codes and the memory rules. The sweep planner and
// the renderer read these through ebcs.constants; a test compares them with their C++ owners.
#include <pybind11/stl.h>

#include "common/cages/cage_fields.h"
#include "common/cages/cages.h"
#include "common/collision/collision_checker.h"
#include "common/io/cages_file.h"
#include "common/io/complex_file.h"
#include "common/io/filtration_file.h"
#include "common/io/samples_file.h"
#include "common/io/verify_file.h"
#include "common/util/errors.h"
#include "common/util/resources.h"
#include "pipelines/python/bindings.h"
#include "pipelines/python/records.h"
#include "pipelines/synthesize/memory_model.h"
#include "pipelines/synthesize/synthesize.h"
#include "stages/sample/sample_stage.h"
#include "pipelines/verify/verify.h"

namespace py = pybind11;

namespace ebcs::python {

void register_constants(py::module_& m) {
  m.attr("__version__") = EBCS_VERSION;
  py::dict status;
  for (uint8_t s = 0; s <= kMaxPairStatus; ++s) status[py::int_(s)] = pair_status_name(PairStatus(s));
  m.attr("PAIR_STATUS") = status;
  m.attr("CAGE_COLUMNS") = report_dtype<Cage>(cage_fields());
  m.attr("VERIFY_PLANNERS") = py::tuple(py::cast(verify_planner_names()));
  py::dict formats;
  formats["samples"] = py::make_tuple(kSamplesFormat, kSamplesFormatVersion);
  formats["complex"] = py::make_tuple(kComplexFormat, kComplexFormatVersion);
  formats["filtration"] = py::make_tuple(kFiltrationFormat, kFiltrationFormatVersion);
  formats["cages"] = py::make_tuple(kCagesFormat, kCagesFormatVersion);
  formats["verify"] = py::make_tuple(kVerifyFormat, kVerifyFormatVersion);
  m.attr("FORMATS") = formats;
  py::dict exits;
  exits["ok"] = int(kExitOk);
  exits["failure"] = int(kExitFailure);
  exits["usage"] = int(kExitUsage);
  exits["bad_input"] = int(kExitBadInput);
  exits["broken_bound"] = int(kExitBrokenBound);
  m.attr("EXIT_CODES") = exits;
  py::dict d;
  d["samples"] = kDefaultSamples;
  d["seed"] = kDefaultSeed;
  d["direction"] = kDefaultDirectionDeg;
  d["directions"] = kDefaultPushDirections;
  d["angle_limit"] = kDefaultPushAngleLimit;
  d["center"] = kDefaultPushCenter;
  d["force_bound"] = kDefaultForceBound;
  d["carve_cages"] = kDefaultCarveCages;
  d["relative_min_energy"] = kRelativeMinEnergy;
  d["nu"] = kDefaultNu;
  d["engine"] = kDefaultPersistenceEngine;
  d["depth_backend"] = kDefaultDepthBackend;
  d["radius_bound"] = kDefaultRadiusBound;
  d["verify_planner"] = VerifyOptions().planner;
  d["verify_time_limit"] = VerifyOptions().time_limit;
  d["stage_job_base_mb"] = kStageJobBaseMb;
  d["stage_job_mb_per_sample"] = kStageJobMbPerSample;
  m.attr("DEFAULTS") = d;
  m.def("push_angles",
        [](int directions, double angle_limit, double center) {
          SynthesizeOptions o;
          o.mode = ForceMode::kPush;
          o.directions = directions;
          o.angle_limit = angle_limit;
          o.center = center;
          return synthesis_angles(o);
        },
        py::arg("directions"), py::arg("angle_limit"), py::arg("center"),
        "The push directions a run uses for --directions, --angle-limit, --center (degrees, in "
        "order; the very doubles ebcs-synthesize computes).");
  m.def("synthesize_peak_bytes", &synthesize_peak_bytes, py::arg("samples"),
        py::arg("parallel_directions") = 1,
        "Estimated peak memory (bytes) of a whole ebcs-synthesize run "
        "(pipelines/synthesize/memory_model.h).");
  m.def("sample_stage_peak_bytes", &sample_stage_peak_bytes, py::arg("samples"));
  m.def("stage_job_mem_mb", &stage_job_mem_mb, py::arg("samples"),
        py::arg("mb_per_sample") = kStageJobMbPerSample,
        "The memory (MB) a sweep's stage job asks for (pipelines/synthesize/memory_model.h).");
}

}  // namespace ebcs::python
