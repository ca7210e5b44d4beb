// The checks of cspz/limits.h's limits on a file's grid and tilings, shared by the container
// (at open) and the codecs that add tilings of their own (a tiled mask's tiles).
#pragma once

#include <cstddef>
#include <string>

#include "cspz/container.h"
#include "cspz/grid.h"
#include "cspz/status.h"

namespace cspz::detail {

// The bytes a section's voxel takes decoded: 4 for the field (float32), 1 for the mask.
inline size_t decoded_voxel_bytes(Section s) { return s == Section::kField ? sizeof(float) : 1; }

// kUnsupported when the grid has more than kMaxGridVoxels voxels.
Status check_grid_limits(const Grid& grid);
// kUnsupported when `tiling` (named `what` in the message: "field section", "mask tiles") has
// more than kMaxSectionBlocks blocks, or its largest block more than kMaxBlockVoxels voxels or,
// at `decoded_bytes_per_voxel`, more than kMaxDecodedBlockBytes bytes.
Status check_tiling_limits(const BlockTiling& tiling, size_t decoded_bytes_per_voxel, const std::string& what);

}  // namespace cspz::detail
