// The walk of a tile over cells (lossless mask codec versions 5 and 6; doc/mask.md, "Cells"): the
// voxels of the tile's mixed cells in C order, each with the context of its template neighbours
// (mixed_block_context.h's template, bits and face bit), where a neighbour
//   - inside the tile reads its voxel: decoded before it (the offsets are causal), or known from
//     its uniform cell; past the grid's upper face it is missing;
//   - outside the tile reads its cell's class when that cell is uniform, and is missing when the
//     cell is mixed or lies outside the tile's chunk (so that a chunk decodes alone; a cell cut
//     by the grid's upper face stands for the voxels past it too);
// and a missing neighbour reads as the first non-missing one in template order (0 when all are
// missing) with the face bit set, as in the block walk.
//
// A tile is held in a "comb": the tile's voxels over its full shape (C order), then the cells
// around it (on an axis the tile spans whole, only its own: past it lies no grid), then one byte
// that is always missing; a voxel or cell that is missing holds kCellMissing. A table gives, for every voxel
// of the full shape and every template offset, where in the comb the neighbour is read, so a
// voxel's context is K loads.
#pragma once

#include <array>
#include <bit>
#include <cstdint>
#include <memory_resource>
#include <span>
#include <utility>
#include <vector>

#include "cspz/grid.h"
#include "cspz/status.h"
#include "mask/mask_cells.h"
#include "mask/mixed_block_context.h"

namespace cspz::detail {

inline constexpr uint8_t kCellMissing = 2;

// The comb's layout for tiles of one edge over cells of one edge.
class CellTiles {
 public:
  // The comb's index type bounds its size.
  static constexpr size_t kMaxCombBytes = 65535;

  CellTiles() = default;
  // `tile_edge`: the full tile's voxels per axis (at most the axis), a multiple of cells' edge or
  // the whole axis. Invalid argument when the comb would be larger than kMaxCombBytes.
  static Result<CellTiles> make(const CellGrid& cells, const Coord& tile_edge);

  int rank() const { return cells_.rank(); }
  const CellGrid& cells() const { return cells_; }
  const Coord& tile_edge() const { return tile_; }
  size_t tile_voxels() const { return tile_voxels_; }
  // The tile's voxels, the cells around it, and one byte that is always missing.
  size_t comb_bytes() const { return tile_voxels_ + around_cells_ + 1; }

  // Where the neighbour at offset o of the tile's voxel at `at` (coordinates in the full tile)
  // is read in the comb.
  uint16_t neighbour(const Coord& at, const MaskOffset& o) const;

  // Fills the tile part of the comb for the tile `box` (grid voxels; it starts on tile
  // boundaries and may be cut by the grid's upper faces): a voxel of a uniform cell its value, a
  // voxel of a mixed cell 0 and coded (coded[i] = 1; else 0), a position past the grid
  // kCellMissing. Returns what the tile's cells hold.
  CellSummary fill_tile(const CellClasses& classes, const IndexBox& box, uint8_t* comb, uint8_t* coded) const;
  // Fills every cell around the tile `box` in the comb (CellTileWalk::fill_around fills those
  // its template reads); `chunk`: the cells of the tile's chunk.
  void fill_around_all(const CellClasses& classes, const IndexBox& box, const IndexBox& chunk, uint8_t* comb) const;

 private:
  friend class CellTileWalk;
  // The class, as a comb byte, of the cell at `rel` from the tile's first cell `first`, missing
  // outside the cells `chunk`.
  uint8_t around_value(const CellClasses& classes, const IndexBox& chunk, const Coord& first, const Coord& rel) const;

  CellGrid cells_;
  Coord tile_{};
  Coord around_lo_{}, around_count_{};  // the cells around, relative to the tile's first cell
  std::array<bool, kMaxRank> whole_{};  // axes the tile spans whole
  // Per axis, per voxel coordinate in the tile, its cell from the tile's first (axis a's from
  // rel_cell_at_[a]).
  std::vector<int64_t> rel_cell_;
  Coord rel_cell_at_{};
  size_t tile_voxels_ = 0, around_cells_ = 0;
};

// The table of one template over one comb layout.
class CellTileWalk {
 public:
  // The walk's tables come from `memory`. REQUIRES: tmpl.validate() is ok, tmpl.rank is the
  // tiles' rank, and `tiles` outlives the walk.
  CellTileWalk(const CellTiles& tiles, const MaskContextTemplate& tmpl,
               std::pmr::memory_resource* memory = std::pmr::get_default_resource());

  const CellTiles& tiles() const { return *tiles_; }
  // What the walk takes from its memory resource, at most.
  static size_t bytes(const CellTiles& tiles, int offsets);

  // Fills the cells around the tile `box` that some neighbour reads; `chunk`: the cells of the
  // tile's chunk.
  void fill_around(const CellClasses& classes, const IndexBox& box, const IndexBox& chunk, uint8_t* comb) const;

  // Calls `int bit = next_bit(context, i)` for every coded voxel i of the comb's tile part in C
  // order and stores it in comb[i]. REQUIRES: the comb is filled (fill_tile, fill_around).
  template <typename NextBit>
  void walk(uint8_t* comb, const uint8_t* coded, NextBit&& next_bit) const {
    dispatch(comb, coded, next_bit, std::make_integer_sequence<int, kMaskTemplateMax + 1>{});
  }

 private:
  template <int kCount, typename NextBit>
  void walk_fixed(uint8_t* comb, const uint8_t* coded, NextBit& next_bit) const {
    constexpr uint32_t all = (uint32_t{1} << kCount) - 1;
    const size_t n = tiles_->tile_voxels();
    for (size_t i = 0; i < n; ++i) {
      if (coded[i] == 0) continue;
      const uint16_t* at = table_.data() + i * kCount;
      uint32_t ctx = 0, usable = 0;
#pragma GCC unroll 20
      for (int k = 0; k < kCount; ++k) {
        const uint32_t v = comb[at[k]];
        ctx |= (v & 1u) << k;
        usable |= static_cast<uint32_t>(v != kCellMissing) << k;
      }
      if (usable != all) {
        if (usable != 0 && ((ctx >> std::countr_zero(usable)) & 1u) != 0) ctx |= all & ~usable;
        ctx |= uint32_t{1} << kCount;
      }
      comb[i] = static_cast<uint8_t>(next_bit(ctx, static_cast<int64_t>(i)));
    }
  }
  template <typename NextBit, int... kCounts>
  void dispatch(uint8_t* comb, const uint8_t* coded, NextBit& next_bit, std::integer_sequence<int, kCounts...>) const {
    ((offsets_ == kCounts ? walk_fixed<kCounts>(comb, coded, next_bit) : void()), ...);
  }

  // A cell around the tile that some neighbour reads.
  struct UsedCell {
    uint16_t comb;                     // its index in the comb
    std::array<int8_t, kMaxRank> rel;  // its cell coordinates from the tile's first cell
    int64_t offset;                    // its cell index less the first cell's
  };

  const CellTiles* tiles_;
  int offsets_;
  std::pmr::vector<uint16_t> table_;  // per voxel of the full tile, per offset: the comb index read
  std::pmr::vector<UsedCell> used_;
};

}  // namespace cspz::detail
