#pragma once
// What this machine lets the process use (cores, memory), and the memory a run will need, so
// that an impossible request is told in advance rather than found by the OOM killer hours in.
#include <cstdint>
#include <optional>
#include <string>

namespace ebcs {

// Cores this process may run on: the least of std::thread::hardware_concurrency, the CPU
// affinity mask (taskset, Slurm's cpusets) and the cgroup CPU quota (cgroup v2 cpu.max or v1
// cpu.cfs_quota_us / cpu.cfs_period_us, rounded up). At least 1.
unsigned available_cores();

// Bytes this process may still allocate: /proc/meminfo's MemAvailable, lowered to the cgroup
// memory limit less its present usage where a limit is set (v2 memory.max, v1
// memory.limit_in_bytes). std::nullopt if neither can be read. For tests only, the
// environment variable EBCS_TEST_MEM_AVAILABLE_MB replaces the answer (a number of MiB).
std::optional<uint64_t> available_memory_bytes();

// Estimated peak resident memory of a whole ebcs-synthesize run (sampling, one complex,
// filtration and persistence of `parallel_directions` directions at once) for `samples` kept
// samples; the stages alone peak lower (ebcs-sample: sample_stage_peak_bytes). Measured, see
// resources.cpp.
uint64_t synthesize_peak_bytes(int64_t samples, int parallel_directions);
uint64_t sample_stage_peak_bytes(int64_t samples);
// What one job of a sweep that runs stage by stage (a stage of one cell) asks its scheduler for,
// in MB (10^6 bytes): kStageJobBaseMb plus mb_per_sample (a sweep config's mem_mb_per_sample;
// default kStageJobMbPerSample) per kept sample, rounded up. Measured peak resident memory at
// 200k samples (obj1, parallel jaw): sample 53 MB, triangulate 347 MB, filtration 237 MB,
// persistence 381 MB (1.9 KB per sample), summary 194 MB. The sweep planner
// (pipelines/sweep/ebcs_sweep/plan.py) takes the rule from here, through the Python package.
constexpr int64_t kStageJobBaseMb = 300;
constexpr double kStageJobMbPerSample = 0.0025;
int64_t stage_job_mem_mb(int64_t samples, double mb_per_sample = kStageJobMbPerSample);

// Refuses (UsageError, exit 2) a run whose estimate `need` exceeds the available memory:
// "--samples 50000000 needs about 116.5 GiB of memory at peak (estimated), more than the 3.2 GiB
// available; lower --samples, or give --force to run anyway". With `force` it warns instead
// (on stderr unless `quiet`). An estimate above 1 GiB that fits is told in a note
// ("memory: about 4.7 GiB at peak (estimated) for --samples 2000000, of the 20.5 GiB
// available"). Nothing is refused when the available memory is unknown.
void check_memory(uint64_t need, int64_t samples, bool force, bool quiet);

// "1.5 GiB", "820 MiB": a byte count as a person reads it.
std::string format_bytes(uint64_t bytes);

}  // namespace ebcs
