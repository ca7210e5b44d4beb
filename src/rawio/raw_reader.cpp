#include <array>

#include "cspz/raw_io.h"
#include "rawio/hdf5_util.h"
#include "rawio/space_check.h"

namespace cspz {

using detail::H5Id;

struct RawReader::Impl {
  std::string path;
  Grid grid;
  FieldInfo info;
  std::string robot_json;
  H5Id file;
  H5Id field;
  H5Id forbidden;  // invalid when the file has no mask: every voxel free
};

RawReader::RawReader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RawReader::~RawReader() = default;
const Grid& RawReader::grid() const { return impl_->grid; }
const FieldInfo& RawReader::info() const { return impl_->info; }
const std::string& RawReader::robot_json() const { return impl_->robot_json; }

namespace {

// Opens dataset /name, checks its type class, returns it and its shape.
Result<H5Id> open_dataset(hid_t file, const char* name, H5T_class_t want, const char* kind,
                          std::vector<int64_t>* shape) {
  H5Id ds(H5Dopen2(file, name, H5P_DEFAULT), H5Dclose);
  if (!ds.valid()) return Status::invalid_argument(std::string("cannot open dataset /") + name);
  H5Id type(H5Dget_type(ds.get()), H5Tclose);
  if (H5Tget_class(type.get()) != want) return Status::invalid_argument(std::string("/") + name + " is not " + kind);
  H5Id space(H5Dget_space(ds.get()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 1 || rank > kMaxRank) {
    return Status::invalid_argument(std::string("/") + name + " has rank " + std::to_string(rank) + "; cspz takes 1.." +
                                    std::to_string(kMaxRank) + " joints");
  }
  std::array<hsize_t, kMaxRank> dims{};
  H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  shape->assign(dims.begin(), dims.begin() + rank);
  return ds;
}

std::string shape_string(const std::vector<int64_t>& s) {
  std::string out = "[";
  for (size_t i = 0; i < s.size(); ++i) out += (i ? ", " : "") + std::to_string(s[i]);
  return out + "]";
}

// The axes from the root attributes, or -90..90 on every axis when there are none.
Result<std::vector<Axis>> read_axes(hid_t root, const std::vector<int64_t>& shape) {
  std::vector<Axis> axes;
  const char* names[] = {"axis_min_deg", "axis_max_deg", "axis_samples"};
  int present = 0;
  for (const char* n : names) present += detail::has_attribute(root, n);
  if (present == 0) return detail::default_axes(shape);
  CSPZ_ASSIGN_OR_RETURN(const auto lo, detail::read_double_array_attribute(root, names[0]));
  CSPZ_ASSIGN_OR_RETURN(const auto hi, detail::read_double_array_attribute(root, names[1]));
  CSPZ_ASSIGN_OR_RETURN(const auto samples, detail::read_int_array_attribute(root, names[2]));
  if (lo.size() != shape.size() || hi.size() != shape.size() || samples != shape) {
    return Status::invalid_argument("the axis attributes (axis_samples " + shape_string(samples) +
                                    ") do not match /field's shape " + shape_string(shape));
  }
  for (size_t a = 0; a < shape.size(); ++a) axes.push_back({lo[a], hi[a], samples[a]});
  return axes;
}

Result<std::string> optional_string(hid_t root, const char* name, std::string fallback) {
  if (!detail::has_attribute(root, name)) return fallback;
  return detail::read_string_attribute(root, name);
}

// An integer attribute of one value, 0 or 1; absent: false.
Result<bool> optional_flag(hid_t root, const char* name) {
  if (!detail::has_attribute(root, name)) return false;
  CSPZ_ASSIGN_OR_RETURN(const auto v, detail::read_int_array_attribute(root, name));
  if (v.size() != 1 || (v[0] != 0 && v[0] != 1))
    return Status::invalid_argument(std::string("attribute ") + name + " must be one integer, 0 or 1");
  return v[0] == 1;
}

// HDF5's conversion callback: a value outside the memory type's range stops the read and
// sets *flag (the default would clip it); other exceptions keep HDF5's default handling.
H5T_conv_ret_t abort_on_range_exception(H5T_conv_except_t kind, hid_t, hid_t, void*, void*, void* flag) {
  if (kind != H5T_CONV_EXCEPT_RANGE_HI && kind != H5T_CONV_EXCEPT_RANGE_LOW) return H5T_CONV_UNHANDLED;
  *static_cast<bool*>(flag) = true;
  return H5T_CONV_ABORT;
}

}  // namespace

Result<std::unique_ptr<RawReader::Impl>> RawReader::open_impl(const std::string& path) {
  CSPZ_RETURN_IF_ERROR(detail::check_input_file(path));
  if (H5Fis_hdf5(path.c_str()) <= 0) return Status::invalid_argument("not an HDF5 file");
  auto impl = std::make_unique<RawReader::Impl>();
  impl->path = path;
  impl->file = H5Id(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!impl->file.valid()) return Status::io_error("cannot open: " + detail::hdf5_error_text());
  const hid_t f = impl->file.get();
  if (H5Lexists(f, "field", H5P_DEFAULT) <= 0) return Status::invalid_argument("no dataset /field");
  std::vector<int64_t> shape, mask_shape;
  CSPZ_ASSIGN_OR_RETURN(impl->field, open_dataset(f, "field", H5T_FLOAT, "a float dataset", &shape));
  if (H5Lexists(f, "forbidden", H5P_DEFAULT) > 0) {
    CSPZ_ASSIGN_OR_RETURN(impl->forbidden,
                          open_dataset(f, "forbidden", H5T_INTEGER, "an integer dataset", &mask_shape));
    if (mask_shape != shape) {
      return Status::invalid_argument("/forbidden has shape " + shape_string(mask_shape) + ", /field " +
                                      shape_string(shape));
    }
  }
  H5Id root(H5Gopen2(f, "/", H5P_DEFAULT), H5Gclose);
  CSPZ_ASSIGN_OR_RETURN(auto axes, read_axes(root.get(), shape));
  CSPZ_ASSIGN_OR_RETURN(impl->grid, Grid::make(std::move(axes)));
  CSPZ_ASSIGN_OR_RETURN(impl->info.name, optional_string(root.get(), "field_name", impl->info.name));
  CSPZ_ASSIGN_OR_RETURN(impl->info.unit, optional_string(root.get(), "field_unit", impl->info.unit));
  CSPZ_ASSIGN_OR_RETURN(impl->robot_json, optional_string(root.get(), "robot", ""));
  CSPZ_ASSIGN_OR_RETURN(impl->info.defined_at_forbidden, optional_flag(root.get(), "field_defined_at_forbidden"));
  return impl;
}

Result<std::unique_ptr<RawReader>> RawReader::open(const std::string& path) {
  detail::silence_hdf5_errors();
  auto impl = open_impl(path);
  if (!impl.is_ok()) {
    const Status& st = impl.status();
    // messages from check_input_file already start with the path
    return st.message().rfind(path, 0) == 0 ? st : st.with_context(path);
  }
  return std::unique_ptr<RawReader>(new RawReader(std::move(impl).value()));
}

Status RawReader::read_box(const IndexBox& box, std::span<float> field, std::span<uint8_t> forbidden) {
  const Grid& g = impl_->grid;
  CSPZ_RETURN_IF_ERROR(detail::check_box_arrays(g, box, field.size(), forbidden.size()));
  Coord count{};
  for (int a = 0; a < g.rank(); ++a) count[a] = box.hi[a] - box.lo[a];
  // HDF5 clips a value outside the memory type's range (a mask's -1 would read as 0, free);
  // the transfer's conversion callback stops the read instead, and the error says why.
  bool out_of_range = false;
  H5Id transfer(H5Pcreate(H5P_DATASET_XFER), H5Pclose);
  H5Pset_type_conv_cb(transfer.get(), &abort_on_range_exception, &out_of_range);
  auto read = [&](hid_t ds, hid_t type, void* out, const char* name, const char* range) -> Status {
    H5Id space(H5Dget_space(ds), H5Sclose);
    H5Id mem;
    CSPZ_RETURN_IF_ERROR(detail::select_box(space.get(), g.rank(), box.lo.data(), count.data(), &mem));
    if (H5Dread(ds, type, mem.get(), space.get(), transfer.get(), out) < 0) {
      if (out_of_range) {
        return Status::invalid_argument(impl_->path + ": " + name + " holds a value outside " + range);
      }
      return Status::io_error(impl_->path + ": cannot read a box: " + detail::hdf5_error_text());
    }
    return Status::ok();
  };
  CSPZ_RETURN_IF_ERROR(read(impl_->field.get(), H5T_NATIVE_FLOAT, field.data(), "/field", "float32's range"));
  if (impl_->forbidden.valid()) {
    CSPZ_RETURN_IF_ERROR(read(impl_->forbidden.get(), H5T_NATIVE_UINT8, forbidden.data(), "/forbidden",
                              "0..255 (a mask value is 0, free, or 1, forbidden)"));
  } else {
    std::fill(forbidden.begin(), forbidden.end(), uint8_t{0});
  }
  return detail::check_box_values(impl_->path, g, box, field, forbidden);
}

}  // namespace cspz
