#include "mask/mask_cells.h"

#include <algorithm>

#include "core/parallel_for.h"

namespace cspz::detail {

namespace {

// Per cell, while classifying: bit 0 some voxel free, bit 1 some voxel forbidden.
constexpr uint8_t kSeenFree = 1, kSeenForbidden = 2;

MaskBlockClass class_of_seen(uint8_t seen) {
  if (seen == (kSeenFree | kSeenForbidden)) return MaskBlockClass::kMixed;
  return seen == kSeenForbidden ? MaskBlockClass::kAllForbidden : MaskBlockClass::kAllFree;
}

}  // namespace

CellGrid::CellGrid(const Grid& grid, const Coord& edge) : rank_(grid.rank()), edge_(edge) {
  cells_ = 1;
  for (int a = rank_ - 1; a >= 0; --a) {
    samples_[a] = grid.axis(a).samples;
    count_[a] = (samples_[a] + edge_[a] - 1) / edge_[a];
    stride_[a] = cells_;
    cells_ *= count_[a];
  }
}

IndexBox CellGrid::cells_of(const IndexBox& box) const {
  IndexBox c;
  for (int a = 0; a < rank_; ++a) {
    c.lo[a] = box.lo[a] / edge_[a];
    c.hi[a] = (box.hi[a] + edge_[a] - 1) / edge_[a];
  }
  return c;
}

Result<CellClasses> classify_cells(const Grid& grid, std::span<const uint8_t> forbidden, const CellGrid& cells,
                                   int threads) {
  const int rank = grid.rank();
  const int last = rank - 1;
  const int64_t row_len = grid.axis(last).samples;
  std::vector<uint8_t> seen(static_cast<size_t>(cells.cells()), 0);
  // One task per cell of axis 0: its voxels write only its own cells.
  CSPZ_RETURN_IF_ERROR(parallel_for(cells.count()[0], threads, [&](int64_t c0) -> Status {
    IndexBox rows;  // the slab's rows: every axis but the last
    for (int a = 0; a < last; ++a) rows.hi[a] = grid.axis(a).samples;
    rows.lo[0] = c0 * cells.edge()[0];
    rows.hi[0] = std::min(rows.lo[0] + cells.edge()[0], grid.axis(0).samples);
    if (rank == 1) {
      for (int64_t i = rows.lo[0]; i < rows.hi[0]; ++i)
        seen[static_cast<size_t>(c0)] |= forbidden[static_cast<size_t>(i)] ? kSeenForbidden : kSeenFree;
      return Status::ok();
    }
    Coord at = rows.lo;
    do {
      const int64_t base = grid.flat_index(at);
      const int64_t cell_base = cells.cell_of(at);
      for (int64_t j = 0; j < row_len; ++j) {
        seen[static_cast<size_t>(cell_base + j / cells.edge()[last])] |=
            forbidden[static_cast<size_t>(base + j)] ? kSeenForbidden : kSeenFree;
      }
    } while (next_coord(last, rows.lo, rows.hi, at) >= 0);
    return Status::ok();
  }));
  CellClasses classes(cells.cells());
  for (int64_t i = 0; i < cells.cells(); ++i) classes.set(i, class_of_seen(seen[static_cast<size_t>(i)]));
  return classes;
}

Coord cell_block_shape(int rank, const IndexBox& box) {
  Coord s{};
  for (int a = 0; a < rank; ++a) s[a] = box.hi[a] - box.lo[a];
  s[rank - 1] *= 2;
  return s;
}

void cells_to_block(const CellGrid& grid, const CellClasses& classes, const IndexBox& box, std::span<uint8_t> out) {
  size_t i = 0;
  Coord at = box.lo;
  do {
    const MaskBlockClass c = classes.get(grid.cell_id(at));
    out[i++] = c != MaskBlockClass::kAllFree;
    out[i++] = c == MaskBlockClass::kAllForbidden;
  } while (next_coord(grid.rank(), box.lo, box.hi, at) >= 0);
}

Status cells_from_block(const CellGrid& grid, std::span<const uint8_t> block, const IndexBox& box,
                        CellClasses* classes) {
  size_t i = 0;
  Coord at = box.lo;
  do {
    const bool not_free = block[i++] != 0;
    const bool all_forbidden = block[i++] != 0;
    if (all_forbidden && !not_free) return Status::corruption("mask cell is marked all forbidden and all free");
    classes->set(grid.cell_id(at), all_forbidden ? MaskBlockClass::kAllForbidden
                                   : not_free    ? MaskBlockClass::kMixed
                                                 : MaskBlockClass::kAllFree);
  } while (next_coord(grid.rank(), box.lo, box.hi, at) >= 0);
  return Status::ok();
}

CellSummary summarize_cells(const CellGrid& grid, const CellClasses& classes, const IndexBox& box) {
  const IndexBox cells = grid.cells_of(box);
  CellSummary s;
  Coord at = cells.lo;
  do {
    const MaskBlockClass c = classes.get(grid.cell_id(at));
    s.free |= c == MaskBlockClass::kAllFree;
    s.forbidden |= c == MaskBlockClass::kAllForbidden;
    s.mixed_cells += c == MaskBlockClass::kMixed;
  } while (next_coord(grid.rank(), cells.lo, cells.hi, at) >= 0);
  s.mixed = s.mixed_cells > 0;
  return s;
}

}  // namespace cspz::detail
