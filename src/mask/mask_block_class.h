// A mask block's class (all free, all forbidden, mixed), as the coded schemes store and find it.
#pragma once

#include <cstdint>
#include <span>

#include "cspz/codec.h"
#include "cspz/status.h"

namespace cspz::detail {

// The class of a block's voxels (0 or 1 each).
MaskBlockClass mask_voxels_class(std::span<const uint8_t> voxels);

// The class byte (byte 0) of block `block` of `blocks`, as the coded schemes store it.
Result<MaskBlockClass> read_mask_block_class(int64_t block, int64_t blocks, std::span<const uint8_t> bytes);

}  // namespace cspz::detail
