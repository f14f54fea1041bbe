#include "pipelines/synthesize/steps.h"

#include <algorithm>
#include <cmath>

#include "common/collision/scene_checker.h"
#include "common/geometry/shape_io.h"
#include "common/util/errors.h"
#include "common/util/sha256.h"
#include "common/util/threads.h"

namespace ebcs {

Inputs read_inputs(const SynthesizeOptions& o) {
  Shape part_shape = read_shape_file(o.part_file, "part file");
  return {make_part_frame(part_shape, o.rotation_center),
          prepare_shape(read_shape_file(o.gripper_file, "gripper file"))};
}

void resolve_scene_defaults(SynthesizeOptions& o, const Inputs& in) {
  if (o.min_energy == kDefaultMinEnergy) {
    o.min_energy = default_min_energy(in.part.rho, o.force_bound);
    o.relative_defaults["u_t"] = format_number(kRelativeMinEnergy) + " * rho * force_bound";
  }
  // Recorded beside it: the sampler resolves these itself (samples.h5 keeps the values).
  if (o.eps == kDefaultEps)
    o.relative_defaults["eps"] = format_number(kRelativeEps) + " * rho + " +
                                 format_number(kRoundingEps) + " * max |pose-box coordinate|";
  if (o.theta_scale == 0 && o.theta_scale_factor == kDefaultThetaScaleFactor)
    o.relative_defaults["theta_scale"] = "clamp(sqrt(2) lambda_max / rho, 1, 1.5) * rho";
}

SampleStageOptions sample_options(const SynthesizeOptions& o) {
  SampleStageOptions so;
  so.part_file = o.part_file;
  so.gripper_file = o.gripper_file;
  so.rotation_center = o.rotation_center;
  so.samples = o.samples;
  so.seed = o.seed;
  so.nu = o.nu;
  so.eps = o.eps;
  so.theta_scale_factor = o.theta_scale_factor;
  so.theta_scale = o.theta_scale;
  so.depth_backend = o.depth_backend;
  so.radius_bound = o.radius_bound;
  so.quiet = o.quiet;
  return so;
}

PersistenceStageOptions persistence_options(const SynthesizeOptions& o) {
  PersistenceStageOptions po;
  po.engine = o.engine;
  po.min_energy = o.min_energy;
  po.push = o.mode == ForceMode::kPush;
  return po;
}

// Warnings that help before the run: a part that cannot fit in the gripper at all.
void check_sizes(const SynthesizeOptions& o, const Inputs& in, SynthesizeResult& res) {
  const BBox& b = in.gripper.box;
  const double w = b.xmax - b.xmin, h = b.ymax - b.ymin, diagonal = std::hypot(w, h);
  const double diameter = 2 * in.part.rho;
  // Much larger: a part somewhat larger than the gripper's box is often caged (obj1 in the
  // parallel jaw is); three times its diagonal is more like mixed-up units.
  if (diameter > 3 * diagonal)
    res.warnings.push_back(
        "the part (bounding circle diameter " + format_number(diameter) +
        " about its rotation centre) is much larger than the whole gripper (bounding box " +
        format_number(w) + " x " + format_number(h) +
        "): it can hardly be caged; check the files and their units");
}

void record_input_files(const SynthesizeOptions& o, SampleSet& samples) {
  samples.geometry.part_file_sha256 = sha256_file_hex(o.part_file);
  samples.geometry.gripper_file_sha256 = sha256_file_hex(o.gripper_file);
}

std::optional<std::string> kept_fewer_warning(const SynthesizeOptions& o, const SampleSet& samples) {
  if (int64_t(samples.size()) >= o.samples) return std::nullopt;
  return "kept " + std::to_string(samples.size()) + " of the " + std::to_string(o.samples) +
         " samples asked for (the attempt limit was reached)";
}

SceneCheckers::SceneCheckers(const ComplexFile& complex) : cages_(make_checker(complex.geometry)) {
  const std::string backend = complex_depth_backend(complex);
  if (backend != kDefaultDepthBackend) carving_ = make_scene_checker(complex.geometry, backend);
}

const WholeInCollision* SharedWalls::get() {
  tbb::collaborative_call_once(once_, [&] {
    walls_ = complex_walls(complex_, checker_);
    candidates_ = finite_candidates(complex_.complex, &walls_);
  });
  return &walls_;
}

FiltrationFile direction_filtration(const ComplexFile& complex, const SynthesizeOptions& o,
                                    double angle_deg, const WholeInCollision* walls,
                                    const CentroidTests* centroids, const CollisionChecker* checker,
                                    const FiniteCandidates* candidates) {
  FiltrationStageOptions fo;
  fo.walls = walls;
  fo.candidates = candidates;
  fo.centroid_tests = centroids;
  fo.checker = checker;
  fo.angles_deg = {angle_deg};
  fo.force = o.force_bound;
  fo.carve_cages = o.carve_cages;
  return run_filtration_stage(complex, fo);
}

CagesFile direction_cages(const ComplexFile& complex, const Filtration& filtration,
                          const CollisionChecker& checker, const PersistenceStageOptions& po,
                          const std::string& filtration_hash) {
  CagesFile out;
  out.filtration_content_sha256 = filtration_hash;
  out.parameters = persistence_parameter_text(po);
  out.threads =
      int64_t(run_threads());
  out.directions.push_back(run_persistence_direction(complex, filtration, checker, po, &out.timings));
  return out;
}

void add_direction_timings(std::map<std::string, double>& timings, std::optional<double> f,
                           std::optional<double> p, double directions_wall) {
  const double sum = f.value_or(0) + p.value_or(0);
  const double scale = sum > directions_wall && sum > 0 ? directions_wall / sum : 1.0;
  if (f) timings["filtration"] = *f * scale;
  if (p) timings["persistence"] = *p * scale;
}

void add_total_timings(std::map<std::string, double>& timings, double total) {
  double staged = 0;
  for (const auto& [k, v] : timings) staged += v;
  timings["other"] = std::max(0.0, total - staged);
  timings["total"] = std::max(total, staged);
}

}  // namespace ebcs
