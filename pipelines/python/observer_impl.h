#pragma once
#include <tbb/task_arena.h>

#include <algorithm>
#include <optional>

#include "common/util/errors.h"
#include "common/util/resources.h"

namespace ebcs::python {

template <class Body>
auto run_observed(PythonObserver& observer, int threads, Body body) -> decltype(body()) {
  if (threads < 0) throw UsageError("threads must be >= 0 (0: every core), got " + std::to_string(threads));
  // Never more workers than the cores this process may use (as the executables' --threads).
  const int cores = int(std::max(1u, available_cores()));
  const int n = threads == 0 ? cores : std::min(threads, cores);
  using Result = decltype(body());
  std::optional<Result> result;
  bool interrupted = false;
  {
    pybind11::gil_scoped_release release;
    ObserveRun scope(&observer);
    tbb::task_arena arena(n);
    try {
      arena.execute([&] { result.emplace(body()); });
    } catch (const Interrupted&) {
      interrupted = true;
    }
  }
  if (interrupted || observer.stopped()) observer.raise_if_stopped();
  observer.issue_warnings();
  return std::move(*result);
}

}  // namespace ebcs::python
