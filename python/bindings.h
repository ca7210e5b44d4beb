// The parts of the Python module cspz, each adding its functions and classes to the module.
#pragma once

#include <pybind11/pybind11.h>

namespace cspz::python {

namespace py = pybind11;

void bind_errors(py::module_& m);    // errors.cpp
void bind_map(py::module_& m);       // map.cpp
void bind_compress(py::module_& m);  // compress.cpp
void bind_sample(py::module_& m);    // sample.cpp

}  // namespace cspz::python
