// Codes the voxels of a tile's mixed cells (lossless mask codec versions 5 and 6) with the binary range
// coder, each at the mixing predictor's probability (mixed_block_predictor.h) for its context
// from the cell walk (cell_tile_walk.h). The bytes hold the range coder's output only.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "cspz/status.h"
#include "mask/cell_tile_walk.h"
#include "mask/mixed_block_predictor.h"

namespace cspz::detail {

// A tile as its encoder sees it: its comb, every voxel's true value in the tile part and every
// cell around filled (CellTiles::fill_around_all), and which voxels are coded.
struct CellTileSample {
  const CellTiles* tiles = nullptr;
  std::span<const uint8_t> comb;
  std::span<const uint8_t> coded;
};

// Adds the tile's (primary context, bit) occurrences to counts[2 * context + bit].
// REQUIRES: counts has 2 * tmpl.primary_contexts() entries.
void count_cell_tile_contexts(const MaskContextTemplate& tmpl, const CellTileSample& tile, std::span<uint64_t> counts);

// Appends the tile's code to *out. `primary_p0`: as for MixedBlockPredictor::start_block.
void encode_cell_tile(const MaskContextTemplate& tmpl, const CellTileSample& tile, std::span<const uint16_t> primary_p0,
                      std::vector<uint8_t>* out);

// Decodes the coded voxels of `comb` (filled by CellTiles::fill_tile and walk.fill_around) from a
// code of encode_cell_tile, with `predictor` (the caller's). Allocates nothing. Corruption when
// the bytes run out before the tile does. REQUIRES: walk was made for tmpl.
Status decode_cell_tile(const CellTileWalk& walk, const MaskContextTemplate& tmpl, std::span<const uint8_t> bytes,
                        std::span<const uint16_t> primary_p0, uint8_t* comb, const uint8_t* coded,
                        MixedBlockPredictor* predictor);

}  // namespace cspz::detail
