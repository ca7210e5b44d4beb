#include "mask/cell_records.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>

namespace cspz::detail {

namespace {

constexpr int kGroupVoxels = 8;
constexpr uint8_t kGroupFree = 0, kGroupForbidden = 1, kGroupMixed = 2;

// Per header byte (four groups), how many of its groups are mixed.
constexpr std::array<uint8_t, 256> kMixedInByte = [] {
  std::array<uint8_t, 256> t{};
  for (int b = 0; b < 256; ++b) {
    for (int g = 0; g < 4; ++g) t[static_cast<size_t>(b)] += ((b >> (2 * g)) & 3) == kGroupMixed;
  }
  return t;
}();

size_t mixed_groups_in(const uint8_t* header, size_t bytes) {
  size_t m = 0;
  for (size_t b = 0; b < bytes; ++b) m += kMixedInByte[header[b]];
  return m;
}

// The set bits of the first `bits` bits of a bit map.
size_t bits_before(const uint8_t* map, int64_t bits) {
  size_t n = 0;
  int64_t b = 0;
  for (; b + 64 <= bits; b += 64) {
    uint64_t w;
    std::memcpy(&w, map + b / 8, sizeof w);
    n += static_cast<size_t>(std::popcount(w));
  }
  for (; b + 8 <= bits; b += 8) n += static_cast<size_t>(std::popcount(map[b / 8]));
  if (b < bits) n += static_cast<size_t>(std::popcount(static_cast<unsigned>(map[b / 8] & ((1u << (bits - b)) - 1))));
  return n;
}

}  // namespace

CellRecords::CellRecords(const CellGrid& cells, const Coord& tile_edge)
    : cells_(cells), rank_(cells.rank()), cell_edge_(cells.edge()) {
  tile_cells_ = 1;
  positions_ = 1;
  for (int a = rank_ - 1; a >= 0; --a) {
    cells_per_tile_[a] = (tile_edge[a] + cell_edge_[a] - 1) / cell_edge_[a];
    cell_stride_[a] = tile_cells_;
    tile_cells_ *= cells_per_tile_[a];
    position_stride_[a] = positions_;
    positions_ *= cell_edge_[a];
  }
  groups_ = (positions_ + kGroupVoxels - 1) / kGroupVoxels;
  map_bytes_ = static_cast<size_t>((tile_cells_ + 7) / 8);
  header_bytes_ = static_cast<size_t>((groups_ + 3) / 4);
}

size_t CellRecords::max_record_bytes() const {
  return map_bytes_ + static_cast<size_t>(tile_cells_) * (header_bytes_ + static_cast<size_t>(groups_));
}

size_t CellRecords::held_bytes(int64_t tiles, int64_t cells, int64_t groups) const {
  return static_cast<size_t>(tiles) * map_bytes_ + static_cast<size_t>(cells) * header_bytes_ +
         static_cast<size_t>(groups);
}

size_t CellRecords::write(const CellClasses& classes, const IndexBox& box, const uint8_t* voxels, const Coord& shape,
                          uint8_t* out, int64_t* groups) const {
  Coord stride{};
  int64_t s = 1;
  for (int a = rank_ - 1; a >= 0; --a) {
    stride[a] = s;
    s *= shape[a];
  }
  // Where each position of a cell lies in `voxels` from the cell's first voxel, for the cells
  // that no face cuts (when a cell has few enough positions for the table).
  std::array<int64_t, kTablePositions> position_offset;
  const bool table = positions_ <= kTablePositions;
  if (table) {
    Coord p{};
    int64_t offset = 0;
    for (int64_t j = 0; j < positions_; ++j) {
      position_offset[static_cast<size_t>(j)] = offset;
      offset += advance(p, stride);
    }
  }
  Coord first_cell{};  // the tile's first cell, in the grid's cells
  int64_t first_id = 0;
  for (int a = 0; a < rank_; ++a) {
    first_cell[a] = box.lo[a] / cell_edge_[a];
    first_id += first_cell[a] * cells_.stride()[a];
  }
  std::memset(out, 0, map_bytes_);
  size_t at = map_bytes_;
  *groups = 0;
  Coord kc{};  // the cell, from the tile's first
  for (int64_t k = 0; k < tile_cells_; ++k) {
    bool in_grid = true;
    int64_t id = first_id;
    for (int a = 0; a < rank_; ++a) {
      in_grid = in_grid && first_cell[a] + kc[a] < cells_.count()[a];
      id += kc[a] * cells_.stride()[a];
    }
    if (in_grid && classes.get(id) == MaskBlockClass::kMixed) {
      out[k / 8] = static_cast<uint8_t>(out[k / 8] | (1u << (k % 8)));
      uint8_t* header = out + at;
      std::memset(header, 0, header_bytes_);
      uint8_t* bytes = header + header_bytes_;
      size_t mixed = 0;
      // The positions in `box` (a cell cut by the grid's upper faces has fewer), and where the
      // cell's first voxel lies in `voxels`.
      Coord limit{};
      bool cut = false;
      int64_t base = 0;
      for (int a = 0; a < rank_; ++a) {
        const int64_t local = kc[a] * cell_edge_[a];
        limit[a] = std::min(cell_edge_[a], box.hi[a] - box.lo[a] - local);
        cut = cut || limit[a] < cell_edge_[a];
        base += local * stride[a];
      }
      const auto put = [&](int64_t g, uint8_t bits, bool seen_free, bool seen_forbidden) {
        const uint8_t cls = seen_free && seen_forbidden ? kGroupMixed : seen_forbidden ? kGroupForbidden : kGroupFree;
        header[g / 4] = static_cast<uint8_t>(header[g / 4] | (cls << (2 * (g % 4))));
        if (cls == kGroupMixed) bytes[mixed++] = bits;
      };
      if (table && !cut) {
        for (int64_t g = 0; g < groups_; ++g) {
          const int64_t n = std::min<int64_t>(kGroupVoxels, positions_ - g * kGroupVoxels);
          unsigned bits = 0;
          for (int64_t i = 0; i < n; ++i) {
            bits |=
                static_cast<unsigned>(voxels[base + position_offset[static_cast<size_t>(g * kGroupVoxels + i)]] != 0)
                << i;
          }
          put(g, static_cast<uint8_t>(bits), bits != (1u << n) - 1, bits != 0);
        }
      } else {
        Coord p{};
        int64_t offset = base;
        uint8_t bits = 0;
        bool seen_free = false, seen_forbidden = false;
        for (int64_t j = 0; j < positions_; ++j) {
          bool inside = true;
          for (int a = 0; a < rank_; ++a) inside = inside && p[a] < limit[a];
          if (inside) {
            const bool f = voxels[offset] != 0;
            bits = static_cast<uint8_t>(bits | (static_cast<unsigned>(f) << (j % kGroupVoxels)));
            seen_free = seen_free || !f;
            seen_forbidden = seen_forbidden || f;
          }
          if (j % kGroupVoxels == kGroupVoxels - 1 || j == positions_ - 1) {
            put(j / kGroupVoxels, bits, seen_free, seen_forbidden);
            bits = 0;
            seen_free = seen_forbidden = false;
          }
          offset += advance(p, stride);
        }
      }
      at += header_bytes_ + mixed;
      *groups += static_cast<int64_t>(mixed);
    }
    for (int a = rank_ - 1; a >= 0 && ++kc[a] == cells_per_tile_[a]; --a) kc[a] = 0;
  }
  return at;
}

bool CellRecords::forbidden(const uint8_t* record, const Coord& voxel) const {
  // Tiles start on cell boundaries: the voxel's cell among its tile's, and its position in it.
  int64_t k = 0, j = 0;
  for (int a = 0; a < rank_; ++a) {
    k += voxel[a] / cell_edge_[a] % cells_per_tile_[a] * cell_stride_[a];
    j += voxel[a] % cell_edge_[a] * position_stride_[a];
  }
  const size_t before = bits_before(record, k);
  const uint8_t* header = record + map_bytes_;
  for (size_t i = 0; i < before; ++i) header += header_bytes_ + mixed_groups_in(header, header_bytes_);
  const int64_t g = j / kGroupVoxels;
  const auto in_byte = static_cast<size_t>(g / 4);
  const int shift = static_cast<int>(2 * (g % 4));
  const int cls = (header[in_byte] >> shift) & 3;
  if (cls != kGroupMixed) return cls == kGroupForbidden;
  // The mixed groups before g: those of the whole header bytes before its own, then of the
  // groups below it in its byte (its bits masked off).
  const size_t m =
      mixed_groups_in(header, in_byte) + kMixedInByte[static_cast<uint8_t>(header[in_byte] & ((1u << shift) - 1))];
  return (header[header_bytes_ + m] >> (j % kGroupVoxels)) & 1;
}

}  // namespace cspz::detail
