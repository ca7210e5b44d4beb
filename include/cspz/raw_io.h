// Raw (uncompressed) configuration spaces on disk: the HDF5 layout of doc/design.md, and .npy for
// numpy users.
//
// HDF5: dataset /field (float class, read as float32) of the grid's shape; dataset /forbidden
// (integer class, read as uint8, 1 = forbidden) of the same shape, optional on input (absent:
// every voxel free); root attributes axis_min_deg, axis_max_deg (float64[n]) and axis_samples
// (int64[n]), optional on input as a set (absent: every axis spans -90..90 degrees), the
// strings field_name, field_unit and robot (JSON), each optional on input, and the integer
// field_defined_at_forbidden (FieldInfo::defined_at_forbidden: 1 or 0; optional on input,
// absent: 0).
//
// .npy: X.npy holds the field (float32, '<f4'), X.mask.npy the mask (uint8 '|u1' or bool
// '|b1'; optional on input, absent: every voxel free), X.meta.json the grid's axes, the field's
// name and unit and the robot ({"axes": [{"min_deg", "max_deg", "samples"}], "field_name",
// "field_unit", "field_defined_at_forbidden" (true or false), "robot"}; optional on input,
// absent: as for HDF5). C order only.
//
// Every reader checks what it reads: rank 1..8, the mask's shape equal to the field's, mask
// values 0 or 1, a finite field at every free voxel (a forbidden voxel's value does not
// matter). Bad input is kInvalidArgument (kNotFound for a missing file). Writers go through a
// temporary file renamed into place on commit. The HDF5 classes are not thread-safe: use each
// from one thread at a time.
#pragma once

#include <memory>
#include <span>
#include <string>

#include "cspz/field.h"
#include "cspz/grid.h"
#include "cspz/status.h"

namespace cspz {

// Streams a space into the HDF5 layout one box at a time (chunked datasets), so that a 7-joint
// space need never sit in memory whole.
class RawWriter {
 public:
  static Result<std::unique_ptr<RawWriter>> create(const std::string& path, const Grid& grid, const FieldInfo& info,
                                                   std::string robot_json);
  ~RawWriter();
  RawWriter(const RawWriter&) = delete;
  RawWriter& operator=(const RawWriter&) = delete;

  // Writes the voxels of `box` (dense, C order over the box). Voxels never written read back as
  // 0 (field) and 0 (free). REQUIRES: box inside the grid; both spans hold box.voxels() entries.
  Status write_box(const IndexBox& box, std::span<const float> field, std::span<const uint8_t> forbidden);
  // Closes the file and renames it into place. Destroying an uncommitted writer removes it.
  Status commit();

 private:
  struct Impl;
  explicit RawWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

struct RawReadOptions {
  // The longest one step of reading may take (opening the file and reading its attributes, or
  // one request of at most 4 Mi voxels) before the file is refused as damaged; in (0, 1e6].
  double step_seconds = 30.0;
};

// Reads boxes of a space in the HDF5 layout. libhdf5 runs in a child process that the reader
// starts at open and ends when destroyed: a damaged file that crashes libhdf5, hangs it past
// RawReadOptions::step_seconds or exhausts its memory ends the child, and the reader returns
// kInvalidArgument ("libhdf5 failed on this file ..."). The child is made with fork(); open a
// RawReader while no other thread is inside libhdf5.
class RawReader {
 public:
  static Result<std::unique_ptr<RawReader>> open(const std::string& path, const RawReadOptions& options = {});
  ~RawReader();
  RawReader(const RawReader&) = delete;
  RawReader& operator=(const RawReader&) = delete;

  const Grid& grid() const;
  const FieldInfo& info() const;
  const std::string& robot_json() const;

  // Reads the voxels of `box` (dense, C order over the box) and checks them (mask values,
  // finite field at free voxels; the error names the voxel).
  // REQUIRES: both spans hold box.voxels() entries.
  Status read_box(const IndexBox& box, std::span<float> field, std::span<uint8_t> forbidden);

 private:
  struct Impl;
  explicit RawReader(std::unique_ptr<Impl> impl);
  static Result<std::unique_ptr<Impl>> open_impl(const std::string& path, const RawReadOptions& options);
  std::unique_ptr<Impl> impl_;
};

// The whole space, HDF5 layout.
Result<SampledSpace> read_raw(const std::string& path);
Status write_raw(const std::string& path, const SampledSpace& space);

// The whole space as X.npy (+ X.mask.npy, X.meta.json). REQUIRES: path ends in ".npy".
Result<SampledSpace> read_npy(const std::string& path);
Status write_npy(const std::string& path, const SampledSpace& space);

// By the name: a path ending in ".npy" is .npy, anything else HDF5.
bool is_npy_path(const std::string& path);
Result<SampledSpace> read_space(const std::string& path);
Status write_space(const std::string& path, const SampledSpace& space);

}  // namespace cspz
