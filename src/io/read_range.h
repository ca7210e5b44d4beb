// The bounds check that every RandomAccessFile applies before a read.
#pragma once

#include <cstdint>
#include <string>

#include "cspz/status.h"

namespace cspz::detail {

// Ok when [offset, offset + n) lies inside a file of `size` bytes (computed without overflow).
inline Status check_read_range(const std::string& name, uint64_t offset, uint64_t n, uint64_t size) {
  if (offset <= size && n <= size - offset) return Status::ok();
  return Status::invalid_argument(name + ": read of " + std::to_string(n) + " bytes at byte " + std::to_string(offset) +
                                  " runs past the end (" + std::to_string(size) + " bytes)");
}

}  // namespace cspz::detail
