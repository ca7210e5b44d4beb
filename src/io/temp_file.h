// Temporary files beside their destination, and publishing one under the destination's name:
// the pieces that AtomicFileWriter and the HDF5 writer share.
#pragma once

#include <string>

#include "cspz/status.h"

namespace cspz::detail {

// Checks that `path` can be an output file: not a directory, in a folder that exists.
Status check_output_path(const std::string& path);

// Creates an empty temporary file in the folder of `path` (named ".<name>.tmp-XXXXXX") and
// returns its name; *fd receives an open descriptor when fd is non-null (else it is closed).
Result<std::string> create_temp_beside(const std::string& path, int* fd);

// fsyncs the temporary file, renames it to `path` and fsyncs the folder.
Status publish_temp(const std::string& temp_path, const std::string& path);

// "<what>: <strerror(errno)>" as a Status whose code fits errno (kNotFound for ENOENT).
Status errno_status(const std::string& what, int err);

}  // namespace cspz::detail
