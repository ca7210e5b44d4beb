// What a tile of a tiled mask chunk knows of the tiles around it (doc/mask.md, "Tiles"): a
// neighbouring tile of the same chunk that is all free or all forbidden gives the walk
// (mixed_block_context.h) the value of every voxel in it; a mixed one, or one outside the chunk,
// is not known. Answers are computed at first use and kept for the tile's walk.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <span>

#include "cspz/codec.h"
#include "cspz/grid.h"

namespace cspz::detail {

// Where a tile sits in its chunk.
struct TilePlace {
  int rank = 0;
  Coord tiles{};                            // the chunk's tiles per axis
  Coord tile{};                             // the tile's coordinates among them
  std::span<const MaskBlockClass> classes;  // every tile of the chunk, C order over `tiles`
};

class NeighbourTiles {
 public:
  explicit NeighbourTiles(const TilePlace& place)
      : rank_(place.rank), tiles_(place.tiles), tile_(place.tile), classes_(place.classes) {
    size_t n = 1;
    for (int a = 0; a < rank_; ++a) n *= 3;
    std::fill(known_.begin(), known_.begin() + static_cast<long>(n), kUnasked);
  }

  // The walk's question (mixed_block_context.h, NoOutside): 0 or 1 for a uniform neighbour in
  // direction `key`, else -1.
  int operator()(int key) const {
    int8_t& v = known_[static_cast<size_t>(key)];
    if (v == kUnasked) v = ask(key);
    return v;
  }

 private:
  static constexpr int8_t kUnasked = -2;
  static constexpr size_t kDirections = 6561;  // 3^kMaxRank

  int8_t ask(int key) const {
    int64_t index = 0;
    for (int a = 0; a < rank_; ++a, key /= 3) {
      const int64_t t = tile_[a] + key % 3 - 1;
      if (t < 0 || t >= tiles_[a]) return -1;  // outside the chunk
      index = index * tiles_[a] + t;
    }
    const MaskBlockClass c = classes_[static_cast<size_t>(index)];
    return c == MaskBlockClass::kMixed ? int8_t{-1} : static_cast<int8_t>(c == MaskBlockClass::kAllForbidden);
  }

  int rank_;
  Coord tiles_, tile_;
  std::span<const MaskBlockClass> classes_;
  mutable std::array<int8_t, kDirections> known_;
};

}  // namespace cspz::detail
