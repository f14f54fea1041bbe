// The library's errors as Python exceptions: ebcs.InputError (a file or shape that cannot be
// read or validated; the CLI's exit 3) and ebcs.UsageError (options that do not fit; exit 2),
// both subclasses of ValueError, carrying the CLI's message unchanged; ebcs.EbcsError (a
// RuntimeError) for any other failure of a run (the CLI's exit 1).
#include "common/util/errors.h"
#include "pipelines/python/bindings.h"

namespace ebcs::python {

void register_errors(pybind11::module_& m) {
  // Registered first: pybind11 tries the translators last-registered first, so the two
  // subclasses below are matched before this one (any other failure of a run).
  pybind11::register_exception<std::runtime_error>(m, "EbcsError", PyExc_RuntimeError);
  pybind11::register_exception<InputError>(m, "InputError", PyExc_ValueError);
  pybind11::register_exception<UsageError>(m, "UsageError", PyExc_ValueError);
}

}  // namespace ebcs::python
