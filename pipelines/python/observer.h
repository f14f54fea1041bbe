#pragma once
// The RunObserver of a Python call (common/util/run_observer.h): Ctrl-C and a progress
// callback. While the library computes, the GIL is released; at each checkpoint the observer
// takes it back briefly, lets Python run its signal handlers (PyErr_CheckSignals: a
// KeyboardInterrupt raised there, or by the callback, is kept and ends the run), and passes
// progress on. Notes go to sys.stderr when verbose; warnings are kept and issued as Python
// warnings when the call returns.
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "common/util/run_observer.h"

namespace ebcs::python {

class PythonObserver : public RunObserver {
 public:
  // progress: None or a callable (step: str, done: int, total: int).
  PythonObserver(pybind11::object progress, bool verbose)
      : progress_(std::move(progress)), verbose_(verbose) {}
  bool stop_requested() override;
  void progress(const std::string& step, int64_t done, int64_t total) override;
  void message(const std::string& text, bool warning) override;

  // With the GIL held, after the run: raise what stopped it (the kept Python exception) if
  // anything did, else issue the kept warnings. Call before the observer is destroyed.
  void raise_if_stopped();
  void issue_warnings();
  bool stopped() const { return bool(error_); }

 private:
  void keep_error();  // the Python error now set (GIL held)
  pybind11::object progress_;
  bool verbose_;
  pybind11::object error_;  // the exception instance that stopped the run
  std::vector<std::string> warnings_;
};

// Runs `body` with the GIL released, under `observer`, on `threads` worker threads (0: the
// cores this process may use). An Interrupted run re-raises the Python exception that stopped
// it; library errors propagate as their Python exceptions (errors.cpp).
template <class Body>
auto run_observed(PythonObserver& observer, int threads, Body body) -> decltype(body());

}  // namespace ebcs::python

#include "pipelines/python/observer_impl.h"
