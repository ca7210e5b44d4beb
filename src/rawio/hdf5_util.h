// Small pieces over the HDF5 C API: owned handles, silenced error printing, attributes.
#pragma once

#include <hdf5.h>

#include <string>
#include <vector>

#include "cspz/status.h"

namespace cspz::detail {

// Owns an HDF5 id and closes it with the matching H5?close.
class H5Id {
 public:
  using Closer = herr_t (*)(hid_t);
  H5Id() = default;
  H5Id(hid_t id, Closer close) : id_(id), close_(close) {}
  H5Id(H5Id&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  H5Id& operator=(H5Id&& o) noexcept;
  H5Id(const H5Id&) = delete;
  H5Id& operator=(const H5Id&) = delete;
  ~H5Id() { reset(); }

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  // Closes now; returns what the close call returned (0 when nothing was open).
  herr_t reset();

 private:
  hid_t id_ = -1;
  Closer close_ = nullptr;
};

// Turns off HDF5's printing of its error stack (we report through Status). Idempotent.
void silence_hdf5_errors();

// The HDF5 library's own description of the most recent error, for messages.
std::string hdf5_error_text();

// kNotFound when the path does not exist, kInvalidArgument when it is not a regular file.
Status check_input_file(const std::string& path);

// Attributes on an object (the file's root group here).
bool has_attribute(hid_t obj, const char* name);
Result<std::vector<double>> read_double_array_attribute(hid_t obj, const char* name);
Result<std::vector<int64_t>> read_int_array_attribute(hid_t obj, const char* name);
Result<std::string> read_string_attribute(hid_t obj, const char* name);
Status write_double_array_attribute(hid_t obj, const char* name, const std::vector<double>& values);
Status write_int_array_attribute(hid_t obj, const char* name, const std::vector<int64_t>& values);
Status write_string_attribute(hid_t obj, const char* name, const std::string& value);

// Selects `lo`/`count` in a copy of `space` and makes the matching memory space.
// REQUIRES: rank entries in lo and count.
Status select_box(hid_t file_space, int rank, const int64_t* lo, const int64_t* count, H5Id* mem_space);

}  // namespace cspz::detail
