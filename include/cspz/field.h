// A sampled configuration space held in memory: a float32 weight field and a forbidden mask on
// one grid, with the names that travel with them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "cspz/grid.h"
#include "cspz/status.h"

namespace cspz {

struct FieldInfo {
  std::string name = "tau1";  // what the field is ("tau1", "max-torque", "effort", ...)
  std::string unit = "N m";
  // The field's values at forbidden voxels are its true values there (a robot's torque is
  // computed at every configuration, colliding or not), so a compressor may code them as they
  // are instead of filling them in; false when they mean nothing.
  bool defined_at_forbidden = false;
};

struct SampledSpace {
  Grid grid;
  std::vector<float> field;        // grid.size() values, C order
  std::vector<uint8_t> forbidden;  // grid.size() entries, 1 = forbidden, 0 = free
  FieldInfo info;
  std::string robot_json;  // the model and scene that produced it, as JSON; empty when unknown

  // Checks that both arrays have grid.size() entries, that the mask holds only 0 and 1, and that
  // the field is finite at every free voxel (a forbidden voxel's value does not matter). The
  // message names the first offending voxel.
  Status validate() const;
  // Forbidden voxels / all voxels.
  double forbidden_fraction() const;
  // max |field| over free voxels (0 when no voxel is free): the scale of normalised errors.
  double max_abs_free() const;
};

// A voxel's coordinates as "[i0, i1, ...]" for messages.
std::string voxel_to_string(const Coord& voxel, int rank);

}  // namespace cspz
