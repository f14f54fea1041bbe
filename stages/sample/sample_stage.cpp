#include "stages/sample/sample_stage.h"

#include <algorithm>

#include "common/util/sha256.h"
#include "common/util/timer.h"

namespace ebcs {

SampleSet run_sample_stage(const SampleStageOptions& o) {
  Timer t;
  Shape part_shape = read_shape_file(o.part_file, "part file");
  Shape gripper_shape = read_shape_file(o.gripper_file, "gripper file");
  PartFrame part = make_part_frame(part_shape, o.rotation_center);
  PreparedShape gripper = prepare_shape(gripper_shape);
  double read_s = t.seconds();
  SampleSet s = sample_poses(part, gripper, o);
  s.geometry.part_file_sha256 = sha256_file_hex(o.part_file);
  s.geometry.gripper_file_sha256 = sha256_file_hex(o.gripper_file);
  s.timings["read_inputs"] = read_s;
  return s;
}

uint64_t sample_stage_peak_bytes(int64_t samples) {
  constexpr double kBaseBytes = 24.0 * 1024 * 1024, kBytesPerSample = 180;
  return uint64_t(kBaseBytes + double(std::max<int64_t>(samples, 0)) * kBytesPerSample);
}

}  // namespace ebcs
