// The lossless scheme, codec version 6 (doc/mask.md, "Tiles over cells"): every block of the
// section (a "chunk") holds many small tiles, each decodable alone, over a coarse level of cells
// (mask_cells.h) that a reader keeps decoded, so that it answers a voxel of a uniform cell from
// the cells and any other by decoding one tile's mixed cells.
//
// Chunk bytes:  [0]                            all free
//               [1]                            all forbidden
//               [2][u32 D][directory][u32 C][cell code][codes]
//                                              tiled: the coded tiles' lengths (tile_directory.h),
//                                              the chunk's cell block, then the codes of the tiles
//                                              with a mixed cell in tile order
// A coded tile's code is encode_cell_tile's output (cell_tile_coder.h); the metadata counts the
// mixed cells and their groups, so that a reader knows before it decodes anything what holding
// every tile decoded takes (cell_records.h). Version 5 (the same without the counts) and version 4
// (tiles without cells, each mixed tile a version-3 block walked with neighbour_tiles.h) are read,
// not written.
#pragma once

#include <memory>
#include <vector>

#include "cspz/mask.h"
#include "mask/mask_section_decoder.h"

namespace cspz::detail {

// The default tile edge: the largest edge whose cube holds at most kDefaultTileVoxels voxels,
// one per axis, at most the axis (and at least 2 on axes of 2 samples or more).
std::vector<int64_t> default_mask_tile_edge(const Grid& grid);

// The cells' edge for tiles of `tile_edge` (codec versions 5 and 6), per axis: the smallest divisor of at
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
