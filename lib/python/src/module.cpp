// cagex._core: the Python module of lib/core (pybind11). The package cagex
// (lib/python/cagex) re-exports it with the run() keyword signature and the
// exception classes.
#include <pybind11/pybind11.h>

#include "bindings.h"
#include "cagex/mesh/error.h"
#include "convert.h"

namespace py = pybind11;

PYBIND11_MODULE(_core, m) {
  m.doc() = "Cage Explorer's lib/core: meshes, cages, coordinates, fit, transfer, detail, interpolation, quality";
  m.attr("__version__") = CAGEX_VERSION;
  // cagex::Error -> the class of its kind in cagex._errors, same message.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const cagex::Error& e) {
      const py::object cls = py::module_::import("cagex._errors").attr(cagex::python::error_class_name(e.kind()));
      const py::object instance = cls(e.what());
      PyErr_SetObject(cls.ptr(), instance.ptr());
    }
  });
  cagex::python::bind_mesh(m);
  cagex::python::bind_stages(m);
  cagex::python::bind_run(m);
}
