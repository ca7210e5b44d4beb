// Reads a root attribute of an HDF5 file straight through the HDF5 C API (no cspz code), for
// tests that check what a writer put there.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <string>

namespace cspz::testing {

// The first value of integer root attribute `name` of the file at `path`; -1 when it is absent.
inline int64_t read_h5_int_attribute(const std::string& path, const char* name) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  int64_t v = -1;
  if (H5Aexists(f, name) > 0) {
    const hid_t a = H5Aopen(f, name, H5P_DEFAULT);
    H5Aread(a, H5T_NATIVE_INT64, &v);
    H5Aclose(a);
  }
  H5Fclose(f);
  return v;
}

}  // namespace cspz::testing
