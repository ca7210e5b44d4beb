// Axes, grids and spaces between Python and the library. Axes are a list of
// (min_deg, max_deg, samples) tuples, one per joint; fields are float32 and masks bool numpy
// arrays of the grid's shape (C order, True = forbidden).
#pragma once

#include <pybind11/numpy.h>

#include <cstdint>
#include <vector>

#include "bindings.h"
#include "cspz/field.h"
#include "cspz/grid.h"

namespace cspz::python {

// `object` as a numpy array (numpy.asarray: an array as it is, anything else converted).
py::array as_array(const py::object& object);

// The grid of `axes` (any sequence of (min_deg, max_deg, samples)); ValueError when it is not.
Grid grid_from_axes(const py::object& axes);
py::list axes_to_python(const Grid& grid);
// The shape of arrays over `box` (over the whole grid when box is grid.whole()).
std::vector<py::ssize_t> box_shape(const Grid& grid, const IndexBox& box);

// Numpy arrays that take over the vectors' storage (no copy).
py::array_t<float> owned_field(std::vector<float>&& field, std::vector<py::ssize_t> shape);
py::array_t<bool> owned_mask(std::vector<uint8_t>&& forbidden, std::vector<py::ssize_t> shape);
// (field, forbidden, axes) of a space, taking over its arrays.
py::tuple space_to_python(SampledSpace&& space);

}  // namespace cspz::python
