// cspz.compress: a field and a forbidden mask from numpy arrays into a .cspz file, through
// write_map (cspz/map_file.h) with the options `cspz compress` has, as keywords.
#include <pybind11/stl.h>

#include <algorithm>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "arrays.h"
#include "bindings.h"
#include "cspz/compressor.h"
#include "cspz/container.h"
#include "cspz/fill.h"
#include "cspz/map_file.h"
#include "cspz/mask.h"
#include "errors.h"

namespace cspz::python {
namespace {

// The rate modes, each given or not.
struct Rates {
  std::optional<double> max_error, max_abs_error, rmse, threshold;
  std::optional<int64_t> target_bytes;
};

// The one rate mode given, or the default (a normalised max error of 1e-3).
RateControl rate_from(const Rates& r) {
  std::vector<RateControl> given;
  if (r.max_error) given.push_back({RateMode::kMaxError, *r.max_error});
  if (r.max_abs_error) given.push_back({RateMode::kMaxAbsError, *r.max_abs_error});
  if (r.rmse) given.push_back({RateMode::kRmse, *r.rmse});
  if (r.threshold) given.push_back({RateMode::kThreshold, *r.threshold});
  if (r.target_bytes) given.push_back({RateMode::kTargetBytes, static_cast<double>(*r.target_bytes)});
  if (given.size() > 1) {
    throw py::value_error("give at most one of max_error, max_abs_error, rmse, threshold and target_bytes");
  }
  return given.empty() ? RateControl{} : given.front();
}

// `array` (of the grid's shape) as a C-order vector of T, or ValueError naming `what`.
template <typename T>
std::vector<T> grid_array(const py::array& array, const Grid& grid, const char* what) {
  const std::vector<py::ssize_t> shape = box_shape(grid, grid.whole());
  if (array.ndim() != grid.rank() || !std::equal(shape.begin(), shape.end(), array.shape())) {
    std::string want;
    for (py::ssize_t d : shape) want += (want.empty() ? "" : ", ") + std::to_string(d);
    throw py::value_error(std::string(what) + " must have the axes' shape (" + want + ")");
  }
  const auto c = py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(array);
  if (!c) throw py::error_already_set();
  std::vector<T> out(static_cast<size_t>(grid.size()));
  std::memcpy(out.data(), c.data(), out.size() * sizeof(T));
  return out;
}

py::dict compress(const py::object& field_in, const py::object& forbidden_in, const py::object& axes,
                  const std::string& path, std::optional<double> max_error, std::optional<double> max_abs_error,
                  std::optional<double> rmse, std::optional<double> threshold, std::optional<int64_t> target_bytes,
                  const std::string& field_codec, const std::string& mask, const std::vector<int64_t>& block,
                  const std::optional<std::string>& fill, double slope, const std::string& norm, double dead_zone,
                  const std::vector<int64_t>& mask_block, const std::vector<int64_t>& mask_tile, int64_t mask_budget,
                  double mask_tolerance, int threads, const std::string& field_name, const std::string& field_unit,
                  bool field_defined_at_forbidden) {
  const py::array field = as_array(field_in);
  const py::array forbidden = as_array(forbidden_in);
  if (field.dtype().kind() != 'f') throw py::value_error("field must be a float32 or float64 array");
  if (!forbidden.dtype().equal(py::dtype::of<bool>()) && !forbidden.dtype().equal(py::dtype::of<uint8_t>())) {
    throw py::value_error("forbidden must be a bool or uint8 array (True or 1 = forbidden)");
  }
  SampledSpace space;
  space.grid = grid_from_axes(axes);
  space.field = grid_array<float>(field, space.grid, "field");
  space.forbidden = grid_array<uint8_t>(forbidden, space.grid, "forbidden");
  space.info = {field_name, field_unit, field_defined_at_forbidden};
  check(space.validate());

  CompressOptions options;
  options.rate = rate_from({max_error, max_abs_error, rmse, threshold, target_bytes});
  options.codec = unwrap(parse_field_codec(field_codec));
  options.block_edge = block;
  options.slope = slope;
  options.norm = unwrap(parse_quantizer_norm(norm));
  options.dead_zone = dead_zone;
  options.threads = threads;
  // As `cspz compress` does for files: values defined at forbidden voxels are kept, others filled.
  const std::string fill_name = fill.value_or(field_defined_at_forbidden ? "keep" : "biharmonic");
  if (fill_name == "keep") {
    options.fill.reset();
  } else {
    options.fill = unwrap(parse_fill_method(fill_name));
  }
  check(validate_options(space.grid, options));
  MaskOptions mask_options;
  mask_options.scheme = unwrap(mask_scheme_from_name(mask));
  mask_options.block_edge = mask_block;
  mask_options.tile_edge = mask_tile;
  mask_options.budget_bytes = mask_budget;
  mask_options.max_free_loss = mask_tolerance;

  Result<MapSummary> summary = Status::internal("not written");
  {
    py::gil_scoped_release release;
    Result<std::unique_ptr<ContainerWriter>> writer = ContainerWriter::create(path);
    summary = writer.is_ok() ? write_map(space, options, mask_options, **writer) : writer.status();
  }
  const MapSummary s = unwrap(std::move(summary));
  const double norm_value = s.field.params.normalisation > 0 ? s.field.params.normalisation : 1.0;
  py::dict out;
  out["path"] = path;
  out["field_codec"] = s.field.codec;
  out["field_bytes"] = s.field.stats.payload_bytes;
  out["field_ranks"] = s.field.ranks;
  out["max_abs_free"] = s.field.stats.max_abs_free;
  out["max_abs_error"] = s.field.stats.max_abs_error;
  out["max_error"] = s.field.stats.max_abs_error / norm_value;
  out["rmse"] = s.field.stats.rmse / norm_value;
  out["mask_codec"] = s.mask_codec;
  out["mask_bytes"] = s.mask_bytes;
  return out;
}

}  // namespace

void bind_compress(py::module_& m) {
  m.def("compress", &compress, py::arg("field"), py::arg("forbidden"), py::arg("axes"), py::arg("path"), py::kw_only(),
        py::arg("max_error") = py::none(), py::arg("max_abs_error") = py::none(), py::arg("rmse") = py::none(),
        py::arg("threshold") = py::none(), py::arg("target_bytes") = py::none(), py::arg("field_codec") = "auto",
        py::arg("mask") = "lossless", py::arg("block") = std::vector<int64_t>{}, py::arg("fill") = py::none(),
        py::arg("slope") = 0.0, py::arg("norm") = "2", py::arg("dead_zone") = 0.5,
        py::arg("mask_block") = std::vector<int64_t>{}, py::arg("mask_tile") = std::vector<int64_t>{},
        py::arg("mask_budget") = 0, py::arg("mask_tolerance") = 0.0, py::arg("threads") = 0,
        py::arg("field_name") = "tau1", py::arg("field_unit") = "N m", py::arg("field_defined_at_forbidden") = false,
        R"(Compresses a field (float32 or float64, the axes' shape; NaN allowed at forbidden voxels) and its
forbidden mask (bool or uint8, True = forbidden) over `axes` (one (min_deg, max_deg, samples) per joint)
into the .cspz file `path`, as `cspz compress` does. One rate mode at most: max_error (normalised, the
default 1e-3), max_abs_error, rmse, threshold or target_bytes. field_codec: auto, tt or dct; mask:
lossless, conservative or hull. fill: keep or a fill method (default: keep when
field_defined_at_forbidden, else biharmonic). Returns a summary dict (codec, bytes, measured errors).)");
}

}  // namespace cspz::python
