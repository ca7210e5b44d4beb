// The check every raw reader applies to what it read.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "cspz/grid.h"
#include "cspz/status.h"

namespace cspz::detail {

// Checks that mask values are 0 or 1 and the field is finite at every free voxel of `box`
// (arrays dense, C order over the box). kInvalidArgument naming `source` and the voxel.
Status check_box_values(const std::string& source, const Grid& grid, const IndexBox& box, std::span<const float> field,
                        std::span<const uint8_t> forbidden);

// kInvalidArgument unless box lies inside the grid and is non-empty and both arrays fit it.
Status check_box_arrays(const Grid& grid, const IndexBox& box, size_t field_size, size_t forbidden_size);

// The axes a raw file without axis information gets: -90..90 degrees on every axis of more
// than one sample (the default robot's joint range), 0..0 on a one-sample axis.
std::vector<Axis> default_axes(const std::vector<int64_t>& shape);

}  // namespace cspz::detail
