#include "rawio/hdf5_raw_file.h"

#include <array>

#include "rawio/space_check.h"

namespace cspz::detail {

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
  for (const char* n : names) present += has_attribute(root, n);
  if (present == 0) return default_axes(shape);
  CSPZ_ASSIGN_OR_RETURN(const auto lo, read_double_array_attribute(root, names[0]));
  CSPZ_ASSIGN_OR_RETURN(const auto hi, read_double_array_attribute(root, names[1]));
  CSPZ_ASSIGN_OR_RETURN(const auto samples, read_int_array_attribute(root, names[2]));
  if (lo.size() != shape.size() || hi.size() != shape.size() || samples != shape) {
    return Status::invalid_argument("the axis attributes (axis_samples " + shape_string(samples) +
                                    ") do not match /field's shape " + shape_string(shape));
  }
  for (size_t a = 0; a < shape.size(); ++a) axes.push_back({lo[a], hi[a], samples[a]});
  return axes;
}

Result<std::string> optional_string(hid_t root, const char* name, std::string fallback) {
  if (!has_attribute(root, name)) return fallback;
  return read_string_attribute(root, name);
}

// An integer attribute of one value, 0 or 1; absent: false.
Result<bool> optional_flag(hid_t root, const char* name) {
  if (!has_attribute(root, name)) return false;
  CSPZ_ASSIGN_OR_RETURN(const auto v, read_int_array_attribute(root, name));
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

Result<std::unique_ptr<Hdf5RawFile>> Hdf5RawFile::open(const std::string& path) {
  silence_hdf5_errors();
  if (H5Fis_hdf5(path.c_str()) <= 0) return Status::invalid_argument("not an HDF5 file");
  std::unique_ptr<Hdf5RawFile> raw(new Hdf5RawFile);
  raw->file_ = H5Id(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!raw->file_.valid()) return Status::io_error("cannot open: " + hdf5_error_text());
  const hid_t f = raw->file_.get();
  if (H5Lexists(f, "field", H5P_DEFAULT) <= 0) return Status::invalid_argument("no dataset /field");
  std::vector<int64_t> shape, mask_shape;
  CSPZ_ASSIGN_OR_RETURN(raw->field_, open_dataset(f, "field", H5T_FLOAT, "a float dataset", &shape));
  if (H5Lexists(f, "forbidden", H5P_DEFAULT) > 0) {
    CSPZ_ASSIGN_OR_RETURN(raw->forbidden_,
                          open_dataset(f, "forbidden", H5T_INTEGER, "an integer dataset", &mask_shape));
    if (mask_shape != shape) {
      return Status::invalid_argument("/forbidden has shape " + shape_string(mask_shape) + ", /field " +
                                      shape_string(shape));
    }
  }
  raw->rank_ = static_cast<int>(shape.size());
  RawHeader& h = raw->header_;
  h.has_mask = raw->forbidden_.valid();
  H5Id root(H5Gopen2(f, "/", H5P_DEFAULT), H5Gclose);
  CSPZ_ASSIGN_OR_RETURN(h.axes, read_axes(root.get(), shape));
  CSPZ_ASSIGN_OR_RETURN(h.info.name, optional_string(root.get(), "field_name", h.info.name));
  CSPZ_ASSIGN_OR_RETURN(h.info.unit, optional_string(root.get(), "field_unit", h.info.unit));
  CSPZ_ASSIGN_OR_RETURN(h.robot_json, optional_string(root.get(), "robot", ""));
  CSPZ_ASSIGN_OR_RETURN(h.info.defined_at_forbidden, optional_flag(root.get(), "field_defined_at_forbidden"));
  return raw;
}

Status Hdf5RawFile::read_box(const IndexBox& box, float* field, uint8_t* forbidden) const {
  Coord count{};
  for (int a = 0; a < rank_; ++a) count[a] = box.hi[a] - box.lo[a];
  // HDF5 clips a value outside the memory type's range (a mask's -1 would read as 0, free);
  // the transfer's conversion callback stops the read instead, and the error says why.
  bool out_of_range = false;
  H5Id transfer(H5Pcreate(H5P_DATASET_XFER), H5Pclose);
  H5Pset_type_conv_cb(transfer.get(), &abort_on_range_exception, &out_of_range);
  auto read = [&](hid_t ds, hid_t type, void* out, const char* name, const char* range) -> Status {
    H5Id space(H5Dget_space(ds), H5Sclose);
    H5Id mem;
    CSPZ_RETURN_IF_ERROR(select_box(space.get(), rank_, box.lo.data(), count.data(), &mem));
    if (H5Dread(ds, type, mem.get(), space.get(), transfer.get(), out) < 0) {
      if (out_of_range) return Status::invalid_argument(std::string(name) + " holds a value outside " + range);
      return Status::io_error(std::string("cannot read a box: ") + hdf5_error_text());
    }
    return Status::ok();
  };
  CSPZ_RETURN_IF_ERROR(read(field_.get(), H5T_NATIVE_FLOAT, field, "/field", "float32's range"));
  if (!forbidden_.valid()) return Status::ok();
  return read(forbidden_.get(), H5T_NATIVE_UINT8, forbidden, "/forbidden",
              "0..255 (a mask value is 0, free, or 1, forbidden)");
}

}  // namespace cspz::detail
