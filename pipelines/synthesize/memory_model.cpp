#include "pipelines/synthesize/memory_model.h"

#include <algorithm>
#include <cmath>

namespace ebcs {

// Peak resident memory (maximum resident set size of /usr/bin/time -v), measured on
// data/parts/obj1.wkt in data/grippers/parallel_jaw_fig5.wkt, --threads 2, Release build:
//
//   samples                            50 000     200 000    slope
//   ebcs-synthesize, gravity           167 MiB    451 MiB    1990 bytes/sample
//   ebcs-synthesize, push (5 dirs, 2   240 MiB    728 MiB    3420 bytes/sample
//     of them at a time)
//
// The peak grows linearly with the samples (the complex holds a roughly fixed number of
// simplices per sample, the persistence of a direction a fixed amount per simplex) on a base of
// about 70 MiB (the executable, CGAL, HDF5). Each direction running at the same time adds about
// 1430 bytes/sample. The constants round these up by about a quarter, since other parts give
// somewhat more simplices per sample: the estimate is to catch a request off by orders of
// magnitude, not to budget a run to the megabyte.
namespace {
constexpr double kMiB = 1024.0 * 1024;
constexpr double kSynthesizeBaseBytes = 80 * kMiB;
constexpr double kSynthesizeBytesPerSample = 2500;            // one direction at a time
constexpr double kPerParallelDirectionBytesPerSample = 1800;  // each further one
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
