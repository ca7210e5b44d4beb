#include "arrays.h"

#include <string>
#include <utility>

#include "errors.h"

namespace cspz::python {
namespace {

template <typename T>
py::array owned(std::vector<T>&& values, const py::dtype& dtype, std::vector<py::ssize_t> shape) {
  auto* heap = new std::vector<T>(std::move(values));
  py::capsule owner(heap, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array(dtype, std::move(shape), {}, heap->data(), owner);
}

}  // namespace

py::array as_array(const py::object& object) { return py::module_::import("numpy").attr("asarray")(object); }

Grid grid_from_axes(const py::object& axes) {
  std::vector<Axis> out;
  try {
    for (const py::handle item : axes) {
      const auto [min_deg, max_deg, samples] = item.cast<std::tuple<double, double, int64_t>>();
      out.push_back({min_deg, max_deg, samples});
    }
  } catch (const py::cast_error&) {
    throw py::value_error("axes must be a sequence of (min_deg, max_deg, samples), one per joint");
  }
  return unwrap(Grid::make(std::move(out)));
}

py::list axes_to_python(const Grid& grid) {
  py::list axes;
  for (const Axis& a : grid.axes()) axes.append(py::make_tuple(a.min_deg, a.max_deg, a.samples));
  return axes;
}

std::vector<py::ssize_t> box_shape(const Grid& grid, const IndexBox& box) {
  std::vector<py::ssize_t> shape;
  for (int a = 0; a < grid.rank(); ++a) shape.push_back(box.hi[a] - box.lo[a]);
  return shape;
}

py::array_t<float> owned_field(std::vector<float>&& field, std::vector<py::ssize_t> shape) {
  return owned(std::move(field), py::dtype::of<float>(), std::move(shape));
}

py::array_t<bool> owned_mask(std::vector<uint8_t>&& forbidden, std::vector<py::ssize_t> shape) {
  // numpy's bool is one byte holding 0 or 1, as the mask is.
  return owned(std::move(forbidden), py::dtype::of<bool>(), std::move(shape));
}

py::tuple space_to_python(SampledSpace&& space) {
  const std::vector<py::ssize_t> shape = box_shape(space.grid, space.grid.whole());
  return py::make_tuple(owned_field(std::move(space.field), shape), owned_mask(std::move(space.forbidden), shape),
                        axes_to_python(space.grid));
}

}  // namespace cspz::python
