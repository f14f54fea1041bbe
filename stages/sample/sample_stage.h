#pragma once
// The sampling stage as a library function (ebcs-sample is a thin front end over it).
#include <cstdint>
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

// Estimated peak resident memory of ebcs-sample for `samples` kept samples (measured on obj1 in
// the parallel jaw, Release: 25 MiB at 50,000 samples, 45 MiB at 200,000, 140 bytes a sample
// on about 18 MiB; the constants round up by about a quarter), for check_memory.
uint64_t sample_stage_peak_bytes(int64_t samples);

}  // namespace ebcs
