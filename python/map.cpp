// cspz.open and Map: a .cspz file through the region-of-interest reader (cspz/reader.h).
// values() and is_free() answer an (N, rank) array of configurations in one call with the GIL
// released; a float64 array is read in place whatever its strides, any other dtype is converted
// kBatchRows rows at a time, so no copy of the caller's array exceeds one batch.
#include <pybind11/stl.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include "arrays.h"
#include "bindings.h"
#include "cspz/box_decoder.h"
#include "cspz/describe.h"
#include "cspz/reader.h"
#include "errors.h"

namespace cspz::python {
namespace {

constexpr py::ssize_t kBatchRows = 4096;

Interpolation interpolation_from(const std::string& name) {
  if (name == "nearest") return Interpolation::kNearest;
  if (name == "linear") return Interpolation::kLinear;
  throw py::value_error("interpolation must be 'nearest' or 'linear', not '" + name + "'");
}

// `angles` as an (N, rank) numpy array of numbers (no copy of an array), or ValueError.
py::array configurations(const Reader& reader, const py::object& angles_in) {
  const py::array angles = as_array(angles_in);
  const int rank = reader.grid().rank();
  if (angles.ndim() != 2 || angles.shape(1) != rank) {
    std::string shape;
    for (py::ssize_t d = 0; d < angles.ndim(); ++d) shape += (d ? ", " : "") + std::to_string(angles.shape(d));
    throw py::value_error("angles must be an (N, " + std::to_string(rank) + ") array, one row a configuration; got (" +
                          shape + ")");
  }
  const char kind = angles.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u') throw py::value_error("angles must be numbers (degrees)");
  return angles;
}

// Calls answer(angles, i) for every row i of `angles` (from configurations()), the GIL released;
// the first failing row raises its Status, naming the row.
template <typename Answer>
void for_each_row(const Reader& reader, const py::array& angles, Answer&& answer) {
  const int rank = reader.grid().rank();
  Status status;
  py::ssize_t failed = 0;
  // Rows [first, first + rows) at `data`, with byte strides s0 between rows and s1 between angles.
  const auto run = [&](const char* data, py::ssize_t first, py::ssize_t rows, py::ssize_t s0, py::ssize_t s1) {
    py::gil_scoped_release release;
    std::array<double, kMaxRank> row{};
    for (py::ssize_t i = 0; i < rows; ++i) {
      for (int a = 0; a < rank; ++a) std::memcpy(&row[a], data + i * s0 + a * s1, sizeof(double));  // any alignment
      status = answer(std::span<const double>(row.data(), rank), first + i);
      if (!status.is_ok()) {
        failed = first + i;
        return;
      }
    }
  };
  const py::ssize_t n = angles.shape(0);
  if (angles.dtype().equal(py::dtype::of<double>())) {  // native float64: read in place
    run(static_cast<const char*>(angles.data()), 0, n, angles.strides(0), angles.strides(1));
  } else {
    using Batch = py::array_t<double, py::array::c_style | py::array::forcecast>;
    for (py::ssize_t first = 0; first < n && status.is_ok(); first += kBatchRows) {
      const py::ssize_t rows = std::min(kBatchRows, n - first);
      const Batch batch = Batch::ensure(angles[py::slice(first, first + rows, 1)]);
      if (!batch) throw py::error_already_set();
      run(reinterpret_cast<const char*>(batch.data()), first, rows, rank * py::ssize_t{sizeof(double)}, sizeof(double));
    }
  }
  if (!status.is_ok()) raise(status.with_context("angles[" + std::to_string(failed) + "]"));
}

py::array_t<float> values(const Reader& reader, const py::object& angles_in, const std::string& interpolation) {
  const Interpolation interp = interpolation_from(interpolation);
  const py::array angles = configurations(reader, angles_in);
  py::array_t<float> out(angles.shape(0));
  float* v = out.mutable_data();
  for_each_row(reader, angles,
               [&](std::span<const double> deg, py::ssize_t i) { return reader.value(deg, interp, &v[i]); });
  return out;
}

py::array_t<bool> is_free(const Reader& reader, const py::object& angles_in) {
  const py::array angles = configurations(reader, angles_in);
  py::array_t<bool> out(angles.shape(0));
  bool* f = out.mutable_data();
  for_each_row(reader, angles, [&](std::span<const double> deg, py::ssize_t i) { return reader.is_free(deg, &f[i]); });
  return out;
}

py::tuple read_box(const Reader& reader, const std::vector<int64_t>& lo, const std::vector<int64_t>& hi) {
  const int rank = reader.grid().rank();
  if (static_cast<int>(lo.size()) != rank || static_cast<int>(hi.size()) != rank) {
    throw py::value_error("lo and hi must hold " + std::to_string(rank) + " voxel indices each");
  }
  IndexBox box;
  std::copy(lo.begin(), lo.end(), box.lo.begin());
  std::copy(hi.begin(), hi.end(), box.hi.begin());
  if (box.empty(rank)) throw py::value_error("the box [lo, hi) is empty: every hi must exceed its lo");
  const std::vector<py::ssize_t> shape = box_shape(reader.grid(), box);
  py::array_t<float> field(shape);
  py::array_t<bool> forbidden(shape);
  const auto n = static_cast<size_t>(box.voxels(rank));
  Status st;
  {
    py::gil_scoped_release release;
    st = reader.read_box(box, std::span<float>(field.mutable_data(), n),
                         std::span<uint8_t>(reinterpret_cast<uint8_t*>(forbidden.mutable_data()), n));
  }
  check(st);
  return py::make_tuple(field, forbidden);
}

py::tuple decompress(const Reader& reader) {
  Result<SampledSpace> space = Status::internal("not decoded");
  {
    py::gil_scoped_release release;
    space = decode_space(reader.container());
  }
  SampledSpace s = unwrap(std::move(space));
  const std::vector<py::ssize_t> shape = box_shape(s.grid, s.grid.whole());
  return py::make_tuple(owned_field(std::move(s.field), shape), owned_mask(std::move(s.forbidden), shape));
}

}  // namespace

void bind_map(py::module_& m) {
  py::class_<Reader>(m, "Map",
                     "A .cspz file opened by cspz.open: decodes only the blocks a query touches, through a bounded "
                     "cache. Angles are degrees; every query is safe from many threads at once.")
      .def_property_readonly(
          "rank", [](const Reader& r) { return r.grid().rank(); }, "The number of joints.")
      .def_property_readonly(
          "shape", [](const Reader& r) { return py::tuple(py::cast(box_shape(r.grid(), r.grid().whole()))); },
          "The grid's samples per joint: the shape of decompress()'s arrays.")
      .def_property_readonly(
          "axes", [](const Reader& r) { return axes_to_python(r.grid()); },
          "One (min_deg, max_deg, samples) per joint.")
      .def_property_readonly(
          "field_name", [](const Reader& r) { return r.metadata().info.name; }, "What the field is, e.g. tau1.")
      .def_property_readonly(
          "field_unit", [](const Reader& r) { return r.metadata().info.unit; }, "The field's unit, e.g. N m.")
      .def(
          "info",
          [](const Reader& r) { return py::module_::import("json").attr("loads")(describe_json(r.container())); },
          "The file's description, the dictionary `cspz info --json` prints.")
      .def("values", &values, py::arg("angles"), py::arg("interpolation") = "nearest",
           "The field at each row of an (N, rank) array of angles: float32[N]. interpolation 'nearest' (the "
           "nearest voxel) or 'linear' (multilinear over the free corners of the cell).")
      .def("is_free", &is_free, py::arg("angles"),
           "Whether the voxel nearest to each row of an (N, rank) array of angles is free: bool[N].")
      .def(
          "value",
          [](const Reader& r, const std::vector<double>& angles, const std::string& interpolation) {
            float v = 0;
            check(r.value(angles, interpolation_from(interpolation), &v));
            return v;
          },
          py::arg("angles"), py::arg("interpolation") = "nearest", "The field at one configuration (rank angles).")
      .def(
          "free",
          [](const Reader& r, const std::vector<double>& angles) {
            bool f = false;
            check(r.is_free(angles, &f));
            return f;
          },
          py::arg("angles"), "Whether the voxel nearest to one configuration (rank angles) is free.")
      .def("read_box", &read_box, py::arg("lo"), py::arg("hi"),
           "The voxels lo <= index < hi on every axis: (field float32, forbidden bool) of shape hi - lo.")
      .def("decompress", &decompress, "The whole grid: (field float32, forbidden bool) of the grid's shape.")
      .def("__repr__", [](const Reader& r) {
        std::string shape;
        for (int a = 0; a < r.grid().rank(); ++a) shape += (a ? "x" : "") + std::to_string(r.grid().axis(a).samples);
        return "<cspz.Map " + shape + " " + r.metadata().info.name + " [" + r.metadata().info.unit + "]>";
      });

  m.def(
      "open",
      [](const std::string& path, size_t cache_bytes) {
        ReaderOptions options;
        options.cache_bytes = cache_bytes;
        return unwrap(Reader::open(path, options));
      },
      py::arg("path"), py::arg("cache_bytes") = ReaderOptions{}.cache_bytes,
      "Opens a .cspz file; cache_bytes of decoded blocks are kept.");
}

}  // namespace cspz::python
