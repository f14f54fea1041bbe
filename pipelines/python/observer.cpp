#include "pipelines/python/observer.h"

#include <pybind11/pybind11.h>

namespace py = pybind11;

namespace ebcs::python {

void PythonObserver::keep_error() {
  py::error_already_set e;  // fetches (and clears) the error now set
  error_ = e.value();
}

bool PythonObserver::stop_requested() {
  py::gil_scoped_acquire gil;
  if (error_) return true;
  if (PyErr_CheckSignals() != 0) keep_error();  // a signal handler raised (Ctrl-C)
  return bool(error_);
}

void PythonObserver::progress(const std::string& step, int64_t done, int64_t total) {
  if (!progress_ || progress_.is_none()) return;
  py::gil_scoped_acquire gil;
  if (error_) return;
  try {
    progress_(step, done, total);
  } catch (py::error_already_set& e) {
    error_ = e.value();  // the callback raised: the run stops at the next checkpoint
  }
}

void PythonObserver::message(const std::string& text, bool warning) {
  py::gil_scoped_acquire gil;
  if (warning) {
    warnings_.push_back(text);
  } else if (verbose_) {
    py::module_::import("sys").attr("stderr").attr("write")("ebcs: " + text + "\n");
  }
}

void PythonObserver::raise_if_stopped() {
  if (!error_) throw std::runtime_error("ebcs: the run was interrupted");
  py::object e = error_;
  error_ = py::object();
  PyErr_SetObject(reinterpret_cast<PyObject*>(Py_TYPE(e.ptr())), e.ptr());
  throw py::error_already_set();
}

void PythonObserver::issue_warnings() {
  if (warnings_.empty()) return;
  py::object warn = py::module_::import("warnings").attr("warn");
  py::object category = py::module_::import("ebcs._ebcs").attr("EbcsWarning");
  for (const std::string& w : warnings_) warn(w, category, 2);  // at the caller of ebcs.synthesize
  warnings_.clear();
}

}  // namespace ebcs::python
