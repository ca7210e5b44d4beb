// A decoded tile of the tiled lossless mask (codec version 6) held in compact form, its "record"
// (doc/mask.md, "A tile held decoded"): what a reader keeps of a tile to answer the voxels of its
// mixed cells, at about 0.4 bits a voxel of a mixed cell on the inchworm's masks, so that a whole
// mask may stay decoded in a small budget. The voxels of uniform cells are answered from the
// cells' classes and are not in it.
//
// Groups. A cell's positions, C order over its full box (the cell edge on every axis, positions
// past the grid's upper faces included), are taken 8 at a time: group g holds positions 8 g ..
// 8 g + 7. A group is free (0) when none of its voxels in the grid is forbidden, forbidden (1)
// when all are, and mixed (2) otherwise.
//
// A tile's record:
//   - the cell map: one bit per cell of the tile's full box of cells (C order), set for a mixed
//     cell; cell k is bit k % 8 of byte k / 8;
//   - per mixed cell, in that order: its header, group g's class in bits 2 (g % 4) of byte g / 4,
//     then one byte per mixed group (bit i: position 8 g + i forbidden; 0 past the grid).
// A voxel is found by counting the mixed cells before its cell in the map, stepping over their
// headers and mixed groups, then counting the mixed groups before its group.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "cspz/grid.h"
#include "mask/mask_cells.h"

namespace cspz::detail {

class CellRecords {
 public:
  // `tile_edge`: the full tile per axis (a multiple of the cells' edge, or the whole axis).
  CellRecords(const CellGrid& cells, const Coord& tile_edge);

  size_t map_bytes() const { return map_bytes_; }
  size_t header_bytes() const { return header_bytes_; }
  int64_t groups_per_cell() const { return groups_; }
  // Of the largest record: every cell mixed, every group mixed.
  size_t max_record_bytes() const;
  // What records of `tiles` tiles holding `cells` mixed cells with `groups` mixed groups take.
  size_t held_bytes(int64_t tiles, int64_t cells, int64_t groups) const;

  // Writes the record of the tile `box` (grid voxels, on tile boundaries, maybe cut by the grid's
  // upper faces) into out (at least max_record_bytes()) and returns its length. `voxels` holds the
  // tile's voxels (1 forbidden, 0 free) in C order over `shape` (box's own, or the full tile's),
  // the cells' classes which of its cells are mixed. *groups gets its mixed groups.
  size_t write(const CellClasses& classes, const IndexBox& box, const uint8_t* voxels, const Coord& shape, uint8_t* out,
               int64_t* groups) const;

  // Whether `voxel` is forbidden, from the record of its tile.
  // REQUIRES: the voxel lies in a mixed cell of that tile.
  bool forbidden(const uint8_t* record, const Coord& voxel) const;

 private:
  // A table of a cell's positions' offsets is kept on the stack for cells of at most this many.
  static constexpr int64_t kTablePositions = 1024;
  // Steps p to the cell's next position in C order; returns how far its offset moves in an array
  // of these strides.
  int64_t advance(Coord& p, const Coord& stride) const {
    int64_t moved = 0;
    for (int a = rank_ - 1; a >= 0; --a) {
      if (++p[a] < cell_edge_[a]) return moved + stride[a];
      p[a] = 0;
      moved -= (cell_edge_[a] - 1) * stride[a];
    }
    return moved;
  }

  CellGrid cells_;
  int rank_;
  Coord cell_edge_{}, cells_per_tile_{};
  Coord cell_stride_{};      // of the tile's cells, C order
  Coord position_stride_{};  // of a cell's positions, C order
  int64_t tile_cells_ = 0, positions_ = 0, groups_ = 0;
  size_t map_bytes_ = 0, header_bytes_ = 0;
};

}  // namespace cspz::detail
