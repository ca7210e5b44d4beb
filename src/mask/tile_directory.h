// The directory at the head of a tiled mask chunk (doc/mask.md, "Tiles over cells"). Version 4
// (read only): for every tile of the chunk, in C order over its tiles, the tile's class and, for
// a mixed tile, the byte length of its code. One range code:
//   class  two adaptive bits (mixed?, then forbidden? for a uniform tile), each in the context
//          of the classes of the tiles before it along the last two axes (or "none" at the
//          chunk's face): 16 contexts;
//   length (mixed tiles) the byte count as an AdaptiveUIntModel (Elias gamma on adaptive bits).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "cspz/codec.h"
#include "cspz/grid.h"
#include "cspz/status.h"
#include "entropy/binary_range_coder.h"

namespace cspz::detail {

// Fills classes and sizes (one entry per tile; 0 for a uniform tile) from the directory's
// bytes; `tiles`: the chunk's tiles per axis. Allocates nothing. Corruption when the bytes end
// early. REQUIRES: classes and sizes hold one entry per tile.
Status decode_tile_directory(std::span<const uint8_t> bytes, int rank, const Coord& tiles,
                             std::span<MaskBlockClass> classes, std::span<uint32_t> sizes);

// Version 5, where the cells (mask_cells.h) tell which tiles are coded: the byte lengths of the
// coded tiles only, in tile order, each as an AdaptiveUIntModel.
std::vector<uint8_t> encode_tile_lengths(std::span<const uint32_t> sizes);
// Reads them back one at a time. Allocates nothing.
class TileLengthReader {
 public:
  explicit TileLengthReader(std::span<const uint8_t> bytes) : dec_(bytes) {}
  // Corruption when the bytes end before the length.
  Status next(uint32_t* size) {
    if (!length_.decode(dec_, size) || dec_.overrun())
      return Status::corruption("mask tile directory ends before its tiles");
    return Status::ok();
  }

 private:
  BinaryRangeDecoder dec_;
  AdaptiveUIntModel length_;
};

}  // namespace cspz::detail
