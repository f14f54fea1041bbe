#pragma once
// A scene of data/ sampled and triangulated by the stage functions, with the checker and the
// radius rule of its complex: what the tests of escape carving and of certified walls check
// their simplices against.
#include <cstdint>
#include <memory>
#include <string>

#include "common/collision/scene_checker.h"
#include "common/collision/certified_radius.h"
#include "common/collision/collision_checker.h"
#include "common/io/complex_file.h"
#include "common/io/embedded_geometry.h"
#include "stages/sample/sample_stage.h"
#include "stages/triangulate/triangulate_stage.h"
#include "support/test_support.h"

namespace ebcs::test {

struct SampledScene {
  ComplexFile complex;
  std::unique_ptr<CollisionChecker> checker;
  RadiusRule rule;
};

// part and gripper: paths under data/.
inline SampledScene sampled_scene(const std::string& part, const std::string& gripper,
                                  int64_t samples, uint64_t seed) {
  SampleStageOptions so;
  so.part_file = data_path(part);
  so.gripper_file = data_path(gripper);
  so.samples = samples;
  so.seed = seed;
  SampledScene s;
  s.complex = run_triangulate_stage(run_sample_stage(so), TriangulateStageOptions());
  s.checker = make_scene_checker(s.complex.geometry, complex_depth_backend(s.complex));
  s.rule = complex_radius_rule(s.complex);
  return s;
}

}  // namespace ebcs::test
