#include "pipelines/synthesize/steps.h"

#include <cmath>

#include "common/geometry/shape_io.h"
#include "common/util/errors.h"

namespace ebcs {

Inputs read_inputs(const SynthesizeOptions& o) {
  Shape part_shape = read_shape_file(o.part_file, "part file");
  return {make_part_frame(part_shape, o.rotation_center),
          prepare_shape(read_shape_file(o.gripper_file, "gripper file"))};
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
  po.push = o.mode == "push";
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

}  // namespace ebcs
