#pragma once
// The pieces of the extension module ebcs._ebcs (module.cpp registers them). Each binds one
// concept of the library; the Python package (pipelines/python/ebcs) wraps them in classes.
#include <pybind11/pybind11.h>

namespace ebcs::python {

void register_errors(pybind11::module_& m);      // InputError, UsageError (ValueError)
void register_shapes(pybind11::module_& m);      // Shape: WKT, files, rings; validation
void register_synthesis(pybind11::module_& m);   // synthesize, verify (GIL released)
void register_readers(pybind11::module_& m);     // the stage files, through the C++ readers
void register_constants(pybind11::module_& m);   // status codes, defaults, angle and memory rules

}  // namespace ebcs::python
