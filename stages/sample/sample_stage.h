#pragma once
// The sampling stage as a library function (ebcs-sample is a thin front end over it).
#include <functional>
#include <optional>
#include <string>

#include "common/sampling/sampling.h"

namespace ebcs {

// The options of the sampling kernel (common/sampling/sampling.h), which also declares
// colliding_pose_box, resolve_theta_scale and sample_poses.
using SampleStageOptions = SamplingOptions;

// Reads and validates both shapes (InputError naming the file), then samples.
SampleSet run_sample_stage(const SampleStageOptions& options);

}  // namespace ebcs
