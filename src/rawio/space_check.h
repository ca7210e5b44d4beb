// The check every raw reader applies to what it read.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "cspz/grid.h"
#include "cspz/status.h"

namespace cspz::detail {

// Checks that mask values are 0 or 1 and the field is finite at every free voxel of `box`
// (arrays dense, C order over the box). kInvalidArgument naming `source` and the voxel.
Status check_box_values(const std::string& source, const Grid& grid, const IndexBox& box, std::span<const float> field,
                        std::span<const uint8_t> forbidden);

// kInvalidArgument unless box lies inside the grid and is non-empty and both arrays fit it.
Status check_box_arrays(const Grid& grid, const IndexBox& box, size_t field_size, size_t forbidden_size);

}  // namespace cspz::detail
