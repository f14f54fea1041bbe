#pragma once
// The memory ebcs-synthesize's runs and a sweep's jobs need: measured models, so that a run too
// large for the machine is refused before it starts (common/util/resources.h, check_memory)
// and a sweep's scheduler is asked for enough (pipelines/sweep, through the Python package).
#include <cstdint>

namespace ebcs {

// Estimated peak resident memory of a whole ebcs-synthesize run (sampling, one complex,
// filtration and persistence of `parallel_directions` directions at once) for `samples` kept
// samples; the stages alone peak lower (ebcs-sample: sample_stage_peak_bytes in
// stages/sample/sample_stage.h). Measured, see memory_model.cpp.
uint64_t synthesize_peak_bytes(int64_t samples, int parallel_directions);

// What one job of a sweep that runs stage by stage (a stage of one cell) asks its scheduler for,
// in MB (10^6 bytes): kStageJobBaseMb plus mb_per_sample (a sweep config's mem_mb_per_sample;
// default kStageJobMbPerSample) per kept sample, rounded up. Measured peak resident memory at
// 200k samples (obj1, parallel jaw): sample 53 MB, triangulate 347 MB, filtration 237 MB,
// persistence 381 MB (1.9 KB per sample), summary 194 MB. The sweep planner
// (pipelines/sweep/ebcs_sweep/plan.py) takes the rule from here, through the Python package.
constexpr int64_t kStageJobBaseMb = 300;
constexpr double kStageJobMbPerSample = 0.0025;
int64_t stage_job_mem_mb(int64_t samples, double mb_per_sample = kStageJobMbPerSample);

}  // namespace ebcs
