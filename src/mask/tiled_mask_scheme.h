// The lossless scheme, codec version 4 (doc/mask.md, "Tiles"): every block of the section (a
// "chunk") holds many small tiles, each decodable alone, so that a reader answers one voxel by
// decoding one tile.
//
// Chunk bytes:  [0]                            all free
//               [1]                            all forbidden
//               [2][u32 D][directory][codes]   tiled: D bytes of directory (tile_directory.h),
//                                              then the codes of the mixed tiles in tile order
// A mixed tile's code is encode_mixed_block's output for the tile, its walk seeing the uniform
// tiles of its chunk around it (neighbour_tiles.h).
#pragma once

#include <memory>
#include <vector>

#include "cspz/mask.h"
#include "mask/mask_section_decoder.h"

namespace cspz::detail {

// The default tile edge: the largest edge whose cube holds at most kDefaultTileVoxels voxels,
// one per axis, at most the axis (and at least 2 on axes of 2 samples or more).
std::vector<int64_t> default_mask_tile_edge(const Grid& grid);

// The cells' edge for tiles of `tile_edge` (codec version 5), per axis: the smallest divisor of at
// least 2 of the tile edge (2 for an even one), or 2 when the tile is the whole axis (at most the
// tile edge).
Coord mask_cell_edge(const Grid& grid, const Coord& tile_edge);

// The chunk tiling for `tile_edge`: the requested block edges rounded up to whole tiles.
Result<BlockTiling> tiled_chunk_tiling(const Grid& grid, std::span<const int64_t> block_edge,
                                       std::span<const int64_t> tile_edge);

// Chunks are classified and coded on `threads` threads (MaskOptions::threads), the context model
// trained on the calling one; the bytes do not depend on the threads.
// REQUIRES: every edge of `chunks` is a multiple of tile_edge's on its axis, or the whole axis.
Result<EncodedMask> encode_tiled_mask(const SampledSpace& space, const BlockTiling& chunks,
                                      std::span<const int64_t> tile_edge, int threads);

Result<std::unique_ptr<MaskSectionDecoder>> make_tiled_mask_decoder(const nlohmann::json& metadata,
                                                                    const BlockTiling& chunks, const Grid& grid);

}  // namespace cspz::detail
