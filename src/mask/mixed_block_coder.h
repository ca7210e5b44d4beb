// Codes the voxels of one mixed mask block with the adaptive binary range coder, each voxel
// predicted from its n-D context (mixed_block_context.h) by the mixing predictor
// (mixed_block_predictor.h), which starts every block from the section's priors. The bytes hold
// the range coder's output only; the block's shape comes from the tiling.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "cspz/grid.h"
#include "cspz/status.h"
#include "mask/mixed_block_context.h"
#include "mask/mixed_block_predictor.h"
#include "mask/neighbour_tiles.h"

namespace cspz::detail {

// The calling thread's predictor, with tables for templates of at least `offsets` offsets: made
// at the thread's first call, and again larger at its first call with a longer template.
MixedBlockPredictor& thread_mask_predictor(int offsets);

// Drops up to 4 trailing zero bytes of the range code that starts at (*out)[start]: the decoder
// reads missing trailing bytes as zeros.
void trim_mask_code(std::vector<uint8_t>* out, size_t start);

// The decoders take `place`: where a tile of a version-4 chunk sits, so that its walk knows the
// uniform tiles around it (neighbour_tiles.h); nullptr for a block coded alone (every block this
// build writes).

// Adds the block's (primary context, bit) occurrences to counts[2 * context + bit].
// REQUIRES: counts has 2 * tmpl.primary_contexts() entries; voxels holds the block (0 or 1).
void count_mixed_block_contexts(const MaskContextTemplate& tmpl, const Coord& shape, std::span<const uint8_t> voxels,
                                std::span<uint64_t> counts);

// Appends the block's code to *out. `primary_p0`: as for MixedBlockPredictor::start_block.
void encode_mixed_block(const MaskContextTemplate& tmpl, const Coord& shape, std::span<const uint8_t> voxels,
                        std::span<const uint16_t> primary_p0, std::vector<uint8_t>* out);

// Decodes a block coded by encode_mixed_block into `out` (one byte per voxel, 1 = forbidden),
// with `predictor` (the caller's: a reader keeps one in each decode scratch). Allocates nothing.
// Corruption when the bytes run out before the block does.
Status decode_mixed_block(const MaskContextTemplate& tmpl, const Coord& shape, std::span<const uint8_t> bytes,
                          std::span<const uint16_t> primary_p0, std::span<uint8_t> out, MixedBlockPredictor* predictor,
                          const TilePlace* place = nullptr);
// The same with the calling thread's predictor (allocated at a thread's first call).
Status decode_mixed_block(const MaskContextTemplate& tmpl, const Coord& shape, std::span<const uint8_t> bytes,
                          std::span<const uint16_t> primary_p0, std::span<uint8_t> out,
                          const TilePlace* place = nullptr);

}  // namespace cspz::detail
