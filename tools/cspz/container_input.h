// What `cspz info` and `cspz verify` say when their input is not a container: the reason a user
// can act on (a directory, an empty file, a raw space still to be compressed or packed) instead
// of the reader's byte-level complaint.
#pragma once

#include <string>

#include "cspz/status.h"

namespace cspz::tool {

// REQUIRES: `open_error` is the non-ok status ContainerReader::open returned for `path`.
// Returns a status naming the problem: invalid argument when `path` is a directory, an HDF5
// file (the raw layout of doc/design.md) or a .npy array; corruption, as the reader says, for an
// empty file (verify's bad-file contract: a file that is there but not sound exits 1);
// otherwise `open_error`.
Status explain_not_a_container(const std::string& path, const Status& open_error);

}  // namespace cspz::tool
