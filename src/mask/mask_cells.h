// The coarse level of the tiled lossless mask (codec versions 5 and 6; doc/mask.md, "Cells"): the grid
// cut into cells of `edge` voxels per axis (fewer at the grid's upper faces), each all free, all
// forbidden or mixed. A reader keeps every cell's class (2 bits a cell) and answers a voxel of a
// uniform cell from it; a tile's code holds only the voxels of its mixed cells.
//
// A chunk stores the classes of its cells as one binary block coded like a mixed tile (its own
// context model), "the cell block": shape (cells per axis), the last axis doubled, where voxel
// (c, 2 j) is 1 when cell (c, j) is not all free and (c, 2 j + 1) is 1 when it is all forbidden.
#pragma once

#include <cstdint>
#include <memory_resource>
#include <span>
#include <vector>

#include "cspz/codec.h"
#include "cspz/grid.h"
#include "cspz/status.h"

namespace cspz::detail {

// Where the cells lie.
class CellGrid {
 public:
  CellGrid() = default;
  // REQUIRES: every edge is at least 1.
  CellGrid(const Grid& grid, const Coord& edge);

  int rank() const { return rank_; }
  const Coord& edge() const { return edge_; }
  const Coord& count() const { return count_; }      // cells per axis
  const Coord& stride() const { return stride_; }    // of the cells, C order
  const Coord& samples() const { return samples_; }  // the grid's voxels per axis
  int64_t cells() const { return cells_; }
  int64_t cell_of(const Coord& voxel) const {
    int64_t i = 0;
    for (int a = 0; a < rank_; ++a) i += voxel[a] / edge_[a] * stride_[a];
    return i;
  }
  int64_t cell_id(const Coord& cell) const {
    int64_t i = 0;
    for (int a = 0; a < rank_; ++a) i += cell[a] * stride_[a];
    return i;
  }
  // The cells that hold the voxels of `box`.
  IndexBox cells_of(const IndexBox& box) const;

 private:
  int rank_ = 0;
  Coord edge_{}, count_{}, stride_{}, samples_{};
  int64_t cells_ = 0;
};

// Every cell's class, 2 bits a cell (C order over the cells).
class CellClasses {
 public:
  explicit CellClasses(int64_t cells, std::pmr::memory_resource* memory = std::pmr::get_default_resource())
      : bits_(static_cast<size_t>((cells + 3) / 4), 0, memory) {}
  static size_t bytes(int64_t cells) { return static_cast<size_t>((cells + 3) / 4); }

  MaskBlockClass get(int64_t cell) const {
    return static_cast<MaskBlockClass>((bits_[static_cast<size_t>(cell >> 2)] >> (2 * (cell & 3))) & 3);
  }
  void set(int64_t cell, MaskBlockClass cls) {
    uint8_t& b = bits_[static_cast<size_t>(cell >> 2)];
    const int shift = static_cast<int>(2 * (cell & 3));
    b = static_cast<uint8_t>((b & ~(3 << shift)) | (static_cast<int>(cls) << shift));
  }

 private:
  std::pmr::vector<uint8_t> bits_;
};

// The classes of every cell of `forbidden` (C order over the grid), the first axis shared out
// on `threads` threads.
Result<CellClasses> classify_cells(const Grid& grid, std::span<const uint8_t> forbidden, const CellGrid& cells,
                                   int threads);

// The shape of the cell block of the cells in `box` (cell coordinates).
Coord cell_block_shape(int rank, const IndexBox& box);
// The cell block of the cells in `box`. REQUIRES: out holds cell_block_shape's voxel count.
void cells_to_block(const CellGrid& grid, const CellClasses& classes, const IndexBox& box, std::span<uint8_t> out);
// Sets the classes of the cells in `box` from their cell block. Corruption when a cell is marked
// all forbidden but all free.
Status cells_from_block(const CellGrid& grid, std::span<const uint8_t> block, const IndexBox& box,
                        CellClasses* classes);

// What the cells of a voxel box hold.
struct CellSummary {
  bool free = false, forbidden = false, mixed = false;  // some cell all free, all forbidden, mixed
  int64_t mixed_cells = 0;

  // The box's class without its voxels: uniform when its cells are, else mixed.
  MaskBlockClass box_class() const {
    if (mixed || (free && forbidden)) return MaskBlockClass::kMixed;
    return forbidden ? MaskBlockClass::kAllForbidden : MaskBlockClass::kAllFree;
  }
};
CellSummary summarize_cells(const CellGrid& grid, const CellClasses& classes, const IndexBox& box);

}  // namespace cspz::detail
