// The raw HDF5 layout (cspz/raw_io.h) read through libhdf5 in the calling process. RawReader
// runs it in a child process (reader_process.h): libhdf5 1.10 can crash, hang or ask for absurd
// memory on a damaged file, and must not take the caller with it.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "cspz/field.h"
#include "cspz/grid.h"
#include "cspz/status.h"
#include "rawio/hdf5_util.h"

namespace cspz::detail {

// What a raw file says about itself, before any voxel is read.
struct RawHeader {
  std::vector<Axis> axes;  // checked against /field's shape, not yet by Grid::make
  FieldInfo info;
  std::string robot_json;
  bool has_mask = false;  // false: no /forbidden, every voxel free
};

class Hdf5RawFile {
 public:
  // Opens the file and reads its header: /field (and /forbidden) of rank 1..8 and of one shape,
  // the axis attributes matching it, the optional strings and flag. Errors name no path.
  static Result<std::unique_ptr<Hdf5RawFile>> open(const std::string& path);

  const RawHeader& header() const { return header_; }

  // Reads the voxels of `box` (C order over the box) as float32 and, when the file has a mask,
  // as uint8 into `forbidden`; values are not checked. A value outside the memory type's range
  // is kInvalidArgument. REQUIRES: box inside the grid; the arrays hold box.voxels() entries
  // (`forbidden` only when header().has_mask).
  Status read_box(const IndexBox& box, float* field, uint8_t* forbidden) const;

 private:
  Hdf5RawFile() = default;

  RawHeader header_;
  int rank_ = 0;
  H5Id file_;
  H5Id field_;
  H5Id forbidden_;
};

}  // namespace cspz::detail
