// A library Status as a Python exception: ValueError for an invalid argument, FileNotFoundError
// for a missing file, cspz.CorruptionError (an OSError) for a damaged file,
// cspz.UnsupportedError for a newer format or a codec or scheme this build lacks, OSError for an
// I/O error, RuntimeError for an internal error. The message is the Status's.
#pragma once

#include <utility>

#include "cspz/status.h"

namespace cspz::python {

// Sets the Python error for `status` and throws pybind11::error_already_set.
// REQUIRES: !status.is_ok(), and the GIL is held.
[[noreturn]] void raise(const Status& status);

inline void check(const Status& status) {
  if (!status.is_ok()) raise(status);
}

template <typename T>
T unwrap(Result<T> result) {
  if (!result.is_ok()) raise(result.status());
  return std::move(result).value();
}

}  // namespace cspz::python
