#include "pipelines/synthesize/memory_model.h"

#include <algorithm>
#include <cmath>

namespace ebcs {

// Peak resident memory (maximum resident set size of /usr/bin/time -v; scripts/bench_memory.py),
// measured on data/parts/obj1.wkt in data/grippers/parallel_jaw_fig5.wkt, --threads 2,
// Release build, the defaults, after the triangulation stage and the union-find persistence
// stopped holding their inputs beside their outputs (issue 29's second session):
//
//   samples                      200 000    2 000 000   10 000 000   slope
//   ebcs-synthesize, gravity     271 MiB    1897 MiB     8837 MiB     890 / 910 bytes/sample
//   ebcs-synthesize, push (5     387 MiB    2753 MiB                 1300 bytes/sample
//     directions, 2 at a time)
//
// The peak grows about linearly with the samples (the complex holds a roughly fixed number of
// simplices per sample, the persistence of a direction a fixed amount per simplex) on a base of
// about 100 MiB (the executable, CGAL, HDF5, the first pass's buffers). Each direction running
// at the same time adds 450-600 bytes/sample. The peak varies by up to 8% between runs of the
// same inputs (how the two threads' allocations interleave in the heap), so the constants sit a
// little above the slopes (960, and 500 for each further direction): the estimate is within
// 1.12x of these peaks (never 1.25x off: issue 29), and runs that fit are not refused.
namespace {
constexpr double kMiB = 1024.0 * 1024;
constexpr double kSynthesizeBaseBytes = 120 * kMiB;
constexpr double kSynthesizeBytesPerSample = 960;            // one direction at a time
constexpr double kPerParallelDirectionBytesPerSample = 500;  // each further one
}  // namespace

uint64_t synthesize_peak_bytes(int64_t samples, int parallel_directions) {
  const double n = double(std::max<int64_t>(samples, 0));
  const double extra = std::max(0, parallel_directions - 1);
  return uint64_t(kSynthesizeBaseBytes +
                  n * (kSynthesizeBytesPerSample + extra * kPerParallelDirectionBytesPerSample));
}

int64_t stage_job_mem_mb(int64_t samples, double mb_per_sample) {
  return kStageJobBaseMb +
         int64_t(std::ceil(mb_per_sample * double(std::max<int64_t>(samples, 0))));
}

}  // namespace ebcs
