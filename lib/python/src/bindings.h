// The parts of the cagex._core module, one function per binding file.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "cagex/mesh/mesh.h"

namespace cagex::python {

namespace py = pybind11;

void bind_mesh(py::module_& m);    // Mesh, files, validation (bind_mesh.cpp)
void bind_stages(py::module_& m);  // cages, coordinates, fit, transfer, detail, interpolation, quality
void bind_run(py::module_& m);     // the parameter table and the whole run (bind_run.cpp)

// A read-only 1-D numpy view of n ints owned by owner (no copy).
py::array int_view(const int* data, std::size_t n, py::handle owner);

}  // namespace cagex::python
