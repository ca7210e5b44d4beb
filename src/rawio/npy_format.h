// The .npy file format (numpy's NEP 1), versions 1.0 to 3.0 on input, 1.0 on output (2.0 when
// the header needs it): magic, version, a Python-literal header dict, then the data in C order.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "cspz/file.h"
#include "cspz/status.h"

namespace cspz::detail {

struct NpyArray {
  std::string descr;              // e.g. "<f4", "|u1", "|b1"
  std::vector<int64_t> shape;     // rank 1..8
  std::span<const uint8_t> data;  // a view into the file; exactly product(shape) * item size bytes
};

// Parses an .npy held by `file` (which must read in place). kInvalidArgument for anything not a
// C-order array of rank 1..8 whose data matches its header.
Result<NpyArray> parse_npy(const RandomAccessFile& file);

// The .npy bytes of a header for `descr` and `shape`; the data follows it.
std::vector<uint8_t> npy_header(const std::string& descr, const std::vector<int64_t>& shape);

}  // namespace cspz::detail
