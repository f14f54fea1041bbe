// ebcs._ebcs: the Python package's extension (docs/python.md).
#include "pipelines/python/bindings.h"

PYBIND11_MODULE(_ebcs, m) {
  m.doc() = "The C++ core of the ebcs package (use `import ebcs`, not this module).";
  ebcs::python::register_errors(m);
  ebcs::python::register_shapes(m);
  ebcs::python::register_synthesis(m);
  ebcs::python::register_readers(m);
  ebcs::python::register_constants(m);
}
