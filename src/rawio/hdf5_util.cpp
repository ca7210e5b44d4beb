#include "rawio/hdf5_util.h"

#include <sys/stat.h>
#include <array>
#include <cerrno>
#include <mutex>

#include "cspz/grid.h"
#include "io/temp_file.h"

namespace cspz::detail {

H5Id& H5Id::operator=(H5Id&& o) noexcept {
  if (this != &o) {
    reset();
    id_ = o.id_;
    close_ = o.close_;
    o.id_ = -1;
  }
  return *this;
}

herr_t H5Id::reset() {
  herr_t rc = 0;
  if (id_ >= 0 && close_) rc = close_(id_);
  id_ = -1;
  return rc;
}

void silence_hdf5_errors() {
  static std::once_flag once;
  std::call_once(once, [] { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); });
}

std::string hdf5_error_text() {
  std::string text;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_DOWNWARD,
      [](unsigned n, const H5E_error2_t* e, void* out) -> herr_t {
        if (n == 0 && e->desc) *static_cast<std::string*>(out) = e->desc;
        return 0;
      },
      &text);
  return text.empty() ? "HDF5 error" : text;
}

Status check_input_file(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return errno_status(path, errno);
  if (S_ISDIR(st.st_mode)) return Status::invalid_argument(path + ": is a directory");
  if (!S_ISREG(st.st_mode)) return Status::invalid_argument(path + ": is not a regular file");
  return Status::ok();
}

bool has_attribute(hid_t obj, const char* name) { return H5Aexists(obj, name) > 0; }

namespace {

// Opens a 1-D numeric attribute and returns its length.
Result<H5Id> open_numeric_array(hid_t obj, const char* name, hssize_t* n) {
  H5Id attr(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
  if (!attr.valid()) return Status::invalid_argument(std::string("no attribute ") + name);
  H5Id type(H5Aget_type(attr.get()), H5Tclose);
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls != H5T_INTEGER && cls != H5T_FLOAT)
    return Status::invalid_argument(std::string("attribute ") + name + " is not numeric");
  H5Id space(H5Aget_space(attr.get()), H5Sclose);
  if (H5Sget_simple_extent_ndims(space.get()) > 1)
    return Status::invalid_argument(std::string("attribute ") + name + " is not 1-D");
  *n = H5Sget_simple_extent_npoints(space.get());
  return attr;
}

template <typename T>
Result<std::vector<T>> read_numeric_array(hid_t obj, const char* name, hid_t mem_type) {
  hssize_t n = 0;
  CSPZ_ASSIGN_OR_RETURN(H5Id attr, open_numeric_array(obj, name, &n));
  if (n < 0 || n > 64)
    return Status::invalid_argument(std::string("attribute ") + name + " has " + std::to_string(n) + " values");
  std::vector<T> v(static_cast<size_t>(n));
  if (n > 0 && H5Aread(attr.get(), mem_type, v.data()) < 0) {
    return Status::invalid_argument(std::string("cannot read attribute ") + name + ": " + hdf5_error_text());
  }
  return v;
}

template <typename T>
Status write_numeric_array(hid_t obj, const char* name, hid_t file_type, hid_t mem_type, const std::vector<T>& v) {
  const hsize_t n = v.size();
  H5Id space(H5Screate_simple(1, &n, nullptr), H5Sclose);
  H5Id attr(H5Acreate2(obj, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!attr.valid() || H5Awrite(attr.get(), mem_type, v.data()) < 0) {
    return Status::io_error(std::string("cannot write attribute ") + name + ": " + hdf5_error_text());
  }
  return Status::ok();
}

}  // namespace

Result<std::vector<double>> read_double_array_attribute(hid_t obj, const char* name) {
  return read_numeric_array<double>(obj, name, H5T_NATIVE_DOUBLE);
}

Result<std::vector<int64_t>> read_int_array_attribute(hid_t obj, const char* name) {
  return read_numeric_array<int64_t>(obj, name, H5T_NATIVE_INT64);
}

Result<std::string> read_string_attribute(hid_t obj, const char* name) {
  H5Id attr(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
  if (!attr.valid()) return Status::invalid_argument(std::string("no attribute ") + name);
  H5Id type(H5Aget_type(attr.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_STRING)
    return Status::invalid_argument(std::string("attribute ") + name + " is not a string");
  H5Id space(H5Aget_space(attr.get()), H5Sclose);
  if (H5Sget_simple_extent_npoints(space.get()) != 1) {
    return Status::invalid_argument(std::string("attribute ") + name + " is not a single string");
  }
  const std::string failed = std::string("cannot read attribute ") + name;
  if (H5Tis_variable_str(type.get()) > 0) {
    H5Id mem(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mem.get(), H5T_VARIABLE);
    H5Tset_cset(mem.get(), H5Tget_cset(type.get()));
    char* s = nullptr;
    if (H5Aread(attr.get(), mem.get(), &s) < 0) return Status::invalid_argument(failed + ": " + hdf5_error_text());
    std::string out = s ? s : "";
    H5free_memory(s);
    return out;
  }
  const size_t size = H5Tget_size(type.get());
  std::string out(size, '\0');
  if (size > 0 && H5Aread(attr.get(), type.get(), out.data()) < 0) {
    return Status::invalid_argument(failed + ": " + hdf5_error_text());
  }
  out.resize(out.find('\0') == std::string::npos ? out.size() : out.find('\0'));
  return out;
}

Status write_double_array_attribute(hid_t obj, const char* name, const std::vector<double>& values) {
  return write_numeric_array(obj, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, values);
}

Status write_int_array_attribute(hid_t obj, const char* name, const std::vector<int64_t>& values) {
  return write_numeric_array(obj, name, H5T_STD_I64LE, H5T_NATIVE_INT64, values);
}

Status write_string_attribute(hid_t obj, const char* name, const std::string& value) {
  H5Id type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  H5Id space(H5Screate(H5S_SCALAR), H5Sclose);
  H5Id attr(H5Acreate2(obj, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  const char* s = value.c_str();
  if (!attr.valid() || H5Awrite(attr.get(), type.get(), &s) < 0) {
    return Status::io_error(std::string("cannot write attribute ") + name + ": " + hdf5_error_text());
  }
  return Status::ok();
}

Status select_box(hid_t file_space, int rank, const int64_t* lo, const int64_t* count, H5Id* mem_space) {
  std::array<hsize_t, kMaxRank> start{}, cnt{};
  for (int a = 0; a < rank; ++a) {
    start[a] = static_cast<hsize_t>(lo[a]);
    cnt[a] = static_cast<hsize_t>(count[a]);
  }
  if (H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start.data(), nullptr, cnt.data(), nullptr) < 0) {
    return Status::internal("cannot select a box: " + hdf5_error_text());
  }
  *mem_space = H5Id(H5Screate_simple(rank, cnt.data(), nullptr), H5Sclose);
  return Status::ok();
}

}  // namespace cspz::detail
