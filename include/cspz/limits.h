// The resource limits a reader holds every file to (doc/format.md, "Limits"). They are checked
// when a file is opened, before anything is sized from its metadata, so that a file whose
// metadata was rewritten (and its checksums recomputed) cannot make a reader allocate without
// bound; a file beyond them is refused as unsupported.
#pragma once

#include <cstddef>
#include <cstdint>

namespace cspz {

// Voxels of a grid: 2^40 (1.1e12), 64 times the largest grid cspz samples (19^8, 8 joints).
inline constexpr int64_t kMaxGridVoxels = int64_t{1} << 40;
// Blocks of a section's tiling (and tiles of a tiled mask): 2^26. A reader keeps about 5 bytes
// per block (its cache's block map and the mask blocks' classes), at most 320 MiB.
inline constexpr int64_t kMaxSectionBlocks = int64_t{1} << 26;
// Voxels of one block: 2^31, so that an offset inside a block fits 32 bits.
inline constexpr int64_t kMaxBlockVoxels = int64_t{1} << 31;
// Bytes of one decoded block (4 per field voxel, 1 per mask voxel): 4 GiB; a tt field of 19^7
// voxels (one block of 3.6 GB) fits.
inline constexpr uint64_t kMaxDecodedBlockBytes = uint64_t{4} << 30;
// Slots of a reader's block cache (a budget that buys more gets this many): 2^22, whose
// bookkeeping takes 256 MiB.
inline constexpr size_t kMaxCacheSlots = size_t{1} << 22;
// A reader's one-block minimum (whatever the budget, it keeps one decoded block of each section)
// may exceed a nonzero cache budget only up to this: 64 MiB, the default budget. Beyond, open
// fails and names the budget the file needs (a budget of 0 asks for the minimum, whatever it is).
inline constexpr size_t kMaxOverBudgetBlockBytes = size_t{64} << 20;
// Voxels of a whole-space decode (decode_space: 5 bytes per voxel in memory): 2^32.
inline constexpr int64_t kMaxWholeDecodeVoxels = int64_t{1} << 32;

}  // namespace cspz
