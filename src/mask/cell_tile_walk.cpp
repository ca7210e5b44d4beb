#include "mask/cell_tile_walk.h"

#include <algorithm>
#include <string>

namespace cspz::detail {

namespace {

int64_t floor_div(int64_t a, int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

}  // namespace

Result<CellTiles> CellTiles::make(const CellGrid& cells, const Coord& tile_edge) {
  CellTiles t;
  t.cells_ = cells;
  t.tile_ = tile_edge;
  t.tile_voxels_ = 1;
  t.around_cells_ = 1;
  for (int a = 0; a < cells.rank(); ++a) {
    const int64_t ce = cells.edge()[a];
    t.whole_[static_cast<size_t>(a)] = tile_edge[a] >= cells.samples()[a];
    if (t.whole_[static_cast<size_t>(a)]) {
      t.around_lo_[a] = 0;
      t.around_count_[a] = (tile_edge[a] + ce - 1) / ce;
    } else {
      t.around_lo_[a] = floor_div(-kMaskOffsetReach, ce);
      t.around_count_[a] = floor_div(tile_edge[a] - 1 + kMaskOffsetReach, ce) + 1 - t.around_lo_[a];
    }
    t.tile_voxels_ *= static_cast<size_t>(tile_edge[a]);
    t.around_cells_ *= static_cast<size_t>(t.around_count_[a]);
    if (t.tile_voxels_ + t.around_cells_ + 1 > kMaxCombBytes) {
      return Status::invalid_argument("a mask tile and the cells around it take more than " +
                                      std::to_string(kMaxCombBytes) + " bytes; use smaller tiles");
    }
  }
  for (int a = 0; a < cells.rank(); ++a) {
    t.rel_cell_at_[a] = static_cast<int64_t>(t.rel_cell_.size());
    for (int64_t j = 0; j < tile_edge[a]; ++j) t.rel_cell_.push_back(j / cells.edge()[a]);
  }
  return t;
}

uint16_t CellTiles::neighbour(const Coord& at, const MaskOffset& o) const {
  const int rank = cells_.rank();
  bool inside = true;
  for (int a = 0; a < rank; ++a) {
    const int64_t q = at[a] + o[a];
    inside = inside && q >= 0 && q < tile_[a];
  }
  int64_t index = 0;
  if (inside) {
    for (int a = 0; a < rank; ++a) index = index * tile_[a] + at[a] + o[a];
    return static_cast<uint16_t>(index);
  }
  for (int a = 0; a < rank; ++a) {
    const int64_t q = at[a] + o[a];
    if (whole_[static_cast<size_t>(a)] && (q < 0 || q >= tile_[a])) return static_cast<uint16_t>(comb_bytes() - 1);
  }
  for (int a = 0; a < rank; ++a)
    index = index * around_count_[a] + floor_div(at[a] + o[a], cells_.edge()[a]) - around_lo_[a];
  return static_cast<uint16_t>(tile_voxels_ + static_cast<size_t>(index));
}

CellSummary CellTiles::fill_tile(const CellClasses& classes, const IndexBox& box, uint8_t* comb, uint8_t* coded) const {
  const int rank = cells_.rank();
  const int last = rank - 1;
  const Coord& edge = cells_.edge();
  const Coord& strides = cells_.stride();
  comb[comb_bytes() - 1] = kCellMissing;
  CellSummary s;
  size_t i = 0;
  Coord rel{};        // the row's coordinates in the full tile (slow axes)
  Coord term{};       // per slow axis, its part of the row's first cell index
  uint32_t past = 0;  // bit a: the row lies past the grid's upper face on axis a
  const auto refresh = [&](int from) {
    for (int a = from; a < last; ++a) {
      term[a] = (box.lo[a] / edge[a] + rel_cell_[static_cast<size_t>(rel_cell_at_[a] + rel[a])]) * strides[a];
      past = (past & ~(1u << a)) | (static_cast<uint32_t>(box.lo[a] + rel[a] >= box.hi[a]) << a);
    }
  };
  refresh(0);
  const int64_t* row_cell = rel_cell_.data() + rel_cell_at_[last];
  const int64_t row_len = tile_[last];
  const int64_t row_end = box.hi[last] - box.lo[last];  // the row's voxels inside the grid
  for (;;) {
    if (past != 0) {
      std::fill_n(comb + i, row_len, kCellMissing);
      std::fill_n(coded + i, row_len, uint8_t{0});
      i += static_cast<size_t>(row_len);
    } else {
      int64_t row = box.lo[last] / edge[last];
      for (int a = 0; a < last; ++a) row += term[a];
      // Voxel by voxel (a cell's run along the row is a few voxels: no memset for each).
      uint32_t seen = 0;  // bit c: a cell of class c
      for (int64_t j = 0; j < row_end; ++j) {
        const auto c = static_cast<uint32_t>(classes.get(row + row_cell[j]));
        comb[i] = static_cast<uint8_t>(c == static_cast<uint32_t>(MaskBlockClass::kAllForbidden));
        coded[i] = static_cast<uint8_t>(c == static_cast<uint32_t>(MaskBlockClass::kMixed));
        seen |= 1u << c;
        ++i;
      }
      s.free |= (seen >> static_cast<int>(MaskBlockClass::kAllFree)) & 1u;
      s.forbidden |= (seen >> static_cast<int>(MaskBlockClass::kAllForbidden)) & 1u;
      s.mixed |= (seen >> static_cast<int>(MaskBlockClass::kMixed)) & 1u;
      if (row_end < row_len) {  // a tile cut by the grid's upper face
        std::fill_n(comb + i, row_len - row_end, kCellMissing);
        std::fill_n(coded + i, row_len - row_end, uint8_t{0});
        i += static_cast<size_t>(row_len - row_end);
      }
    }
    const int changed = next_coord(last, Coord{}, tile_, rel);
    if (changed < 0) break;
    refresh(changed);
  }
  return s;
}

uint8_t CellTiles::around_value(const CellClasses& classes, const IndexBox& chunk, const Coord& first,
                                const Coord& rel) const {
  int64_t id = 0;
  for (int a = 0; a < cells_.rank(); ++a) {
    const int64_t c = first[a] + rel[a];
    if (c < chunk.lo[a] || c >= chunk.hi[a]) return kCellMissing;
    id += c * cells_.stride()[a];
  }
  const MaskBlockClass cls = classes.get(id);
  return cls == MaskBlockClass::kMixed ? kCellMissing : static_cast<uint8_t>(cls == MaskBlockClass::kAllForbidden);
}

void CellTiles::fill_around_all(const CellClasses& classes, const IndexBox& box, const IndexBox& chunk,
                                uint8_t* comb) const {
  const int rank = cells_.rank();
  Coord first{}, lo{}, hi{};
  for (int a = 0; a < rank; ++a) {
    first[a] = box.lo[a] / cells_.edge()[a];
    lo[a] = around_lo_[a];
    hi[a] = around_lo_[a] + around_count_[a];
  }
  uint8_t* out = comb + tile_voxels_;
  Coord rel = lo;
  do {
    *out++ = around_value(classes, chunk, first, rel);
  } while (next_coord(rank, lo, hi, rel) >= 0);
}

CellTileWalk::CellTileWalk(const CellTiles& tiles, const MaskContextTemplate& tmpl, std::pmr::memory_resource* memory)
    : tiles_(&tiles),
      offsets_(static_cast<int>(tmpl.offsets.size())),
      table_(tiles.tile_voxels() * tmpl.offsets.size(), memory),
      used_(memory) {
  const int rank = tiles.rank();
  std::vector<bool> used(tiles.comb_bytes(), false);
  Coord at{};
  size_t i = 0;
  do {
    for (const MaskOffset& o : tmpl.offsets) {
      const uint16_t n = tiles.neighbour(at, o);
      table_[i++] = n;
      if (n >= tiles.tile_voxels()) used[n] = true;
    }
  } while (next_coord(rank, Coord{}, tiles.tile_edge(), at) >= 0);
  // The used cells, with their coordinates (the comb's cell part is C order over the box of cells
  // around the tile).
  const CellGrid& cells = tiles.cells();
  Coord lo{}, hi{};
  for (int a = 0; a < rank; ++a) {
    lo[a] = tiles.around_lo_[a];
    hi[a] = tiles.around_lo_[a] + tiles.around_count_[a];
  }
  // Reserved whole: a reader's memory resource does not take back what a vector outgrows.
  used_.reserve(static_cast<size_t>(std::count(used.begin(), used.end(), true)));
  Coord rel = lo;
  size_t index = tiles.tile_voxels();
  do {
    if (used[index]) {
      UsedCell u{static_cast<uint16_t>(index), {}, 0};
      for (int a = 0; a < rank; ++a) {
        u.rel[static_cast<size_t>(a)] = static_cast<int8_t>(rel[a]);
        u.offset += rel[a] * cells.stride()[a];
      }
      used_.push_back(u);
    }
    ++index;
  } while (next_coord(rank, lo, hi, rel) >= 0);
}

size_t CellTileWalk::bytes(const CellTiles& tiles, int offsets) {
  return tiles.tile_voxels() * static_cast<size_t>(offsets) * sizeof(uint16_t) +
         (tiles.comb_bytes() - tiles.tile_voxels()) * sizeof(UsedCell) + 2 * alignof(std::max_align_t);
}

void CellTileWalk::fill_around(const CellClasses& classes, const IndexBox& box, const IndexBox& chunk,
                               uint8_t* comb) const {
  const CellTiles& t = *tiles_;
  const CellGrid& cells = t.cells();
  const int rank = t.rank();
  Coord first{};
  bool inside = true;  // every cell around lies in the chunk
  int64_t base = 0;
  for (int a = 0; a < rank; ++a) {
    first[a] = box.lo[a] / cells.edge()[a];
    base += first[a] * cells.stride()[a];
    inside = inside && first[a] + t.around_lo_[a] >= chunk.lo[a] &&
             first[a] + t.around_lo_[a] + t.around_count_[a] <= chunk.hi[a];
  }
  for (const UsedCell& u : used_) {
    if (inside) {
      const MaskBlockClass cls = classes.get(base + u.offset);
      comb[u.comb] =
          cls == MaskBlockClass::kMixed ? kCellMissing : static_cast<uint8_t>(cls == MaskBlockClass::kAllForbidden);
    } else {
      Coord rel{};
      for (int a = 0; a < rank; ++a) rel[a] = u.rel[static_cast<size_t>(a)];
      comb[u.comb] = t.around_value(classes, chunk, first, rel);
    }
  }
}

}  // namespace cspz::detail
