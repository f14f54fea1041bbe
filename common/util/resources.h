#pragma once
// What this machine lets the process use (cores, memory), and the check of a run's estimated
// memory against it, so that an impossible request is told in advance rather than found by the
// OOM killer hours in. The estimates are their tools' own (pipelines/synthesize/memory_model.h,
// stages/sample/sample_stage.h).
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

// Refuses (UsageError, exit 2) a run whose estimate `need` exceeds the available memory, naming
// the option that sizes it (`option` with its `value`, e.g. "--samples", 50000000):
// "--samples 50000000 needs about 67.7 GiB of memory at peak (estimated), more than the 3.2 GiB
// available; lower --samples, or give --force to run anyway" (--force: every executable's flag
// for going on, docs/cli.md). With `force` it warns instead (on stderr unless `quiet`). An
// estimate above 1 GiB that fits is told in a note ("memory: about 4.7 GiB at peak (estimated)
// for --samples 2000000, of the 20.5 GiB available"). Nothing is refused when the available
// memory is unknown.
void check_memory(uint64_t need, const std::string& option, int64_t value, bool force, bool quiet);

// "1.5 GiB", "820 MiB": a byte count as a person reads it.
std::string format_bytes(uint64_t bytes);

}  // namespace ebcs
