#pragma once
// The worker threads a run may use and records: the process-wide limit (the executables'
// --threads, tbb::global_control) or, when smaller, the task arena the run is in (a library
// caller's own limit per run, e.g. the Python package's `threads=`, where two runs side by side
// each have their own). What the stage files record as `threads`.
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cstddef>

namespace ebcs {

inline size_t run_threads() {
  const size_t global =
      tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
  const int arena = tbb::this_task_arena::max_concurrency();
  return std::max<size_t>(1, std::min(global, size_t(std::max(arena, 1))));
}

}  // namespace ebcs
