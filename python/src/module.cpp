// The module nurbsub._core: the library's errors as Python exceptions, then each part's
// bindings (curves and level matrices, surfaces, grid meshes, files).
#include <pybind11/pybind11.h>

#include "common.hpp"
#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/kernel/version.hpp"

namespace py = pybind11;

PYBIND11_MODULE(_core, m) {
  m.doc() = "nurbsub: non-uniform, general-degree B-spline subdivision (the compiled part).";
  m.attr("__version__") = nurbsub::kVersion;
  // The library's messages, unchanged, as the CLI prints them: bad input or usage -> ValueError,
  // file trouble -> OSError, a job too large -> MemoryError, anything else -> RuntimeError.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const nurbsub::Error& e) {
      switch (e.kind()) {
        case nurbsub::ErrorKind::usage:
        case nurbsub::ErrorKind::input:
          PyErr_SetString(PyExc_ValueError, e.what());
          return;
        case nurbsub::ErrorKind::io:
          PyErr_SetString(PyExc_OSError, e.what());
          return;
        case nurbsub::ErrorKind::resource:
          PyErr_SetString(PyExc_MemoryError, e.what());
          return;
        case nurbsub::ErrorKind::validation:
          PyErr_SetString(PyExc_RuntimeError, e.what());
          return;
      }
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });
  nurbsub::python::bind_arrays(m);
  nurbsub::python::bind_curve(m);
  nurbsub::python::bind_surface(m);
  nurbsub::python::bind_mesh(m);
  nurbsub::python::bind_documents(m);
  nurbsub::python::bind_mesh_files(m);
}
