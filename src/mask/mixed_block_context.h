// The context of a voxel in a mixed mask block: JBIG's template carried to n dimensions.
//
// A block is walked in C order (the last axis, the "row" axis, fastest). A voxel's context is
// the bits of up to kMaskTemplateMax neighbours at fixed offsets that come before it in that
// order (the "template"); bit k of the context is the neighbour at offsets[k]. The first
// `primary` offsets form the primary context (one stored prior each); all of them together,
// with the face bit below, the secondary context (mixed_block_predictor.h). A neighbour
// outside the block is replaced by the nearest voxel inside it (mask_neighbour_delta), so a
// block decodes from its own bytes only; a neighbour with no such voxel is "missing" and reads
// as the first non-missing neighbour in template order (0 when all are missing), and bit K of
// the context (K = number of offsets), the face bit, says that some neighbour was missing. The
// encoder chooses the template per section (context_search.h) and stores it in the section
// metadata.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <utility>
#include <vector>

#include "cspz/grid.h"
#include "cspz/status.h"

namespace cspz::detail {

inline constexpr int kMaskTemplateMax = 20;
inline constexpr int kMaskPrimaryMax = 12;
inline constexpr int kMaskPrimaryContextsMax = 1 << kMaskPrimaryMax;
inline constexpr int kMaskOffsetReach = 2;  // |offset| <= 2 on every axis

using MaskOffset = std::array<int8_t, kMaxRank>;

struct MaskContextTemplate {
  int rank = 0;
  std::vector<MaskOffset> offsets;
  int primary = 0;  // the first `primary` offsets make the primary context

  int primary_contexts() const { return 1 << primary; }
  // Rank 1..kMaxRank, at most kMaskTemplateMax offsets, each within kMaskOffsetReach, zero past
  // the rank, distinct, and causal (before the voxel in C order); primary in
  // 0..min(kMaskPrimaryMax, offsets).
  Status validate() const;
};

// True when `o` precedes the origin in C order (its first non-zero entry is negative).
bool mask_offset_is_causal(const MaskOffset& o, int rank);

// Where the neighbour at offset `o` of voxel `c` (in a block of `shape`) is read from: the
// voxel at c + o with each coordinate clamped into the block (so at a face the nearest voxel
// inside stands in, as for a replicated border), provided that voxel precedes c in C order.
// Returns its flat distance from c (negative), or 0 when no such voxel exists (the neighbour is
// missing). The walk below applies exactly this rule, row by row.
int64_t mask_neighbour_delta(const MaskOffset& o, const Coord& c, const Coord& shape, int rank);

// What a walk knows of the voxels around its block. The neighbouring block in direction d
// (d[a] in {-1, 0, 1}, not all 0) is named by key(d) = sum over axes of (d[a] + 1) 3^a;
// `outside(key)` returns the value (0 or 1) of all its voxels when it is uniform and known, or
// -1. A neighbour outside the block whose block is known reads that value; any other is replaced
// by the block-local rule above. NoOutside knows nothing: the walk then sees the block alone.
struct NoOutside {
  int operator()(int /*key*/) const { return -1; }
};

// Rows of uniform known voxels that a row's outside neighbours read from.
inline constexpr int64_t kMaskConstantRow = 256;
alignas(64) inline constexpr std::array<uint8_t, kMaskConstantRow> kMaskZeroRow{};
alignas(64) inline constexpr std::array<uint8_t, kMaskConstantRow> kMaskOneRow = [] {
  std::array<uint8_t, kMaskConstantRow> r{};
  r.fill(1);
  return r;
}();

// Walks the voxels of a block of `shape` in C order. For each voxel calls
// `int bit = next_bit(context, flat_offset)` and stores it in voxels[flat_offset]; the context
// (K + 1 bits: the K neighbours, missing ones replaced as above, and the face bit) reads only
// voxels stored before and what `outside` knows. Encoders return the voxel's known bit, decoders
// the decoded one, statistics passes count. REQUIRES: tmpl.validate() is ok, tmpl.rank is the
// block's rank, voxels holds the block's voxel count.
template <int kCount, typename NextBit, typename Outside>
void walk_mixed_block_fixed(const MaskContextTemplate& tmpl, const Coord& shape, uint8_t* voxels, NextBit&& next_bit,
                            const Outside& outside) {
  const int rank = tmpl.rank;
  constexpr int k_count = kCount;
  const int row_axis = rank - 1;
  const int64_t row_len = shape[row_axis];
  Coord stride{};
  int64_t rows = 1;
  stride[row_axis] = 1;
  for (int a = row_axis - 1; a >= 0; --a) {
    stride[a] = rows * row_len;
    rows *= shape[a];
  }
  int pow3[kMaxRank];
  for (int a = 0, p = 1; a < rank; ++a, p *= 3) pow3[a] = p;
  Coord c{};  // the current row's coordinates on the slow axes
  // Per slow axis a and offset k, over axes 0..a: the flat distance from the current row to the
  // neighbour's row (clamped), the sign of the first axis where they differ (-1: the
  // neighbour's row comes before, +1 after), and the direction key (over axes 0..a) of the block
  // the unclamped neighbour row lies in, with whether it lies outside this one. Moving to the
  // next row changes the coordinates from one axis on, so only the levels from that axis on are
  // recomputed.
  int64_t prefix_delta[kMaxRank][kMaskTemplateMax + 1];
  int8_t prefix_order[kMaxRank][kMaskTemplateMax + 1];
  int prefix_key[kMaxRank][kMaskTemplateMax + 1];
  bool prefix_out[kMaxRank][kMaskTemplateMax + 1];
  auto refresh_from = [&](int a0) {
    for (int a = a0; a < row_axis; ++a) {
      for (int k = 0; k < k_count; ++k) {
        const int64_t g = c[a] + tmpl.offsets[k][a];
        const int64_t v = std::clamp<int64_t>(g, 0, shape[a] - 1);
        const int64_t before = a == 0 ? 0 : prefix_delta[a - 1][k];
        const int8_t order = a == 0 ? int8_t{0} : prefix_order[a - 1][k];
        prefix_delta[a][k] = before + (v - c[a]) * stride[a];
        prefix_order[a][k] = order != 0 ? order : static_cast<int8_t>(v == c[a] ? 0 : (v < c[a] ? -1 : 1));
        const int d = g < 0 ? -1 : (g >= shape[a] ? 1 : 0);
        prefix_key[a][k] = (a == 0 ? 0 : prefix_key[a - 1][k]) + (d + 1) * pow3[a];
        prefix_out[a][k] = (a == 0 ? false : prefix_out[a - 1][k]) || d != 0;
      }
    }
  };
  refresh_from(0);
  int64_t row_delta[kMaskTemplateMax + 1];
  int row_order[kMaskTemplateMax + 1];
  int row_shift[kMaskTemplateMax + 1];
  int row_key[kMaskTemplateMax + 1];  // the neighbour row's block key without the row axis
  bool row_out[kMaskTemplateMax + 1];
  for (int k = 0; k < k_count; ++k) row_shift[k] = tmpl.offsets[k][row_axis];
  const uint8_t* src[kMaskTemplateMax + 1];
  uint8_t keep[kMaskTemplateMax + 1];
  const bool constant_rows_fit = row_len <= kMaskConstantRow;
  for (int64_t r = 0; r < rows; ++r) {
    const int64_t base = r * row_len;
    uint8_t* row = voxels + base;
    int64_t lo = 0, hi = row_len;  // on [lo, hi) no kept offset needs clamping along the row
    int first_usable = -1;
    for (int k = 0; k < k_count; ++k) {
      row_delta[k] = row_axis == 0 ? 0 : prefix_delta[row_axis - 1][k];
      row_order[k] = row_axis == 0 ? 0 : prefix_order[row_axis - 1][k];
      row_key[k] = row_axis == 0 ? 0 : prefix_key[row_axis - 1][k];
      row_out[k] = row_axis == 0 ? false : prefix_out[row_axis - 1][k];
      const int known = row_out[k] && constant_rows_fit ? outside(row_key[k] + pow3[row_axis]) : -1;
      const bool usable = known >= 0 || row_order[k] < 0 || (row_order[k] == 0 && row_shift[k] < 0);
      keep[k] = usable ? 1 : 0;
      src[k] = known >= 0 ? (known ? kMaskOneRow.data() : kMaskZeroRow.data())
                          : (usable ? row + row_delta[k] + row_shift[k] : row);
      if (usable) {
        lo = std::max<int64_t>(lo, -row_shift[k]);
        hi = std::min<int64_t>(hi, row_len - row_shift[k]);
        if (first_usable < 0) first_usable = k;
      }
    }
    // On [lo, hi) the usable neighbours are the row's kept ones: a missing one reads the first
    // kept one, and the face bit is set when any is missing.
    uint32_t row_face = 0;
    for (int k = 0; k < k_count; ++k) {
      if (keep[k]) continue;
      row_face = uint32_t{1} << k_count;
      if (first_usable >= 0) {
        src[k] = src[first_usable];
        keep[k] = 1;
      }
    }
    // Every read stays inside the block (clamped) or in what `outside` knows; missing
    // neighbours are masked, then filled.
    auto context_checked = [&](int64_t i) {
      uint32_t ctx = 0, usable_bits = 0;
#pragma GCC unroll 20
      for (int k = 0; k < k_count; ++k) {
        const int64_t unclamped = i + row_shift[k];
        const int d = unclamped < 0 ? -1 : (unclamped >= row_len ? 1 : 0);
        const int known = row_out[k] || d != 0 ? outside(row_key[k] + (d + 1) * pow3[row_axis]) : -1;
        const int64_t j = std::clamp<int64_t>(unclamped, 0, row_len - 1);
        const bool usable = known >= 0 || row_order[k] < 0 || (row_order[k] == 0 && j < i);
        const uint8_t bit = known >= 0 ? static_cast<uint8_t>(known) : row[row_delta[k] + j];
        ctx |= static_cast<uint32_t>(bit & (usable ? 1 : 0)) << k;
        usable_bits |= static_cast<uint32_t>(usable) << k;
      }
      const uint32_t all = (uint32_t{1} << k_count) - 1;
      if (usable_bits != all) {
        if (usable_bits != 0 && ((ctx >> std::countr_zero(usable_bits)) & 1u) != 0) ctx |= all & ~usable_bits;
        ctx |= uint32_t{1} << k_count;
      }
      return ctx;
    };
    const int64_t mid_end = std::min(row_len, std::max(lo, hi));
    int64_t i = 0;
    for (; i < lo && i < row_len; ++i) row[i] = static_cast<uint8_t>(next_bit(context_checked(i), base + i));
    for (; i < mid_end; ++i) {
      uint32_t ctx = 0;
#pragma GCC unroll 20
      for (int k = 0; k < k_count; ++k) ctx |= static_cast<uint32_t>(src[k][i] & keep[k]) << k;
      row[i] = static_cast<uint8_t>(next_bit(ctx | row_face, base + i));
    }
    for (; i < row_len; ++i) row[i] = static_cast<uint8_t>(next_bit(context_checked(i), base + i));
    const int changed = next_coord(row_axis, Coord{}, shape, c);
    if (changed >= 0) refresh_from(changed);
  }
}

template <typename NextBit, typename Outside, int... kCounts>
void walk_mixed_block_dispatch(const MaskContextTemplate& tmpl, const Coord& shape, uint8_t* voxels, NextBit& next_bit,
                               const Outside& outside, std::integer_sequence<int, kCounts...>) {
  const int k = static_cast<int>(tmpl.offsets.size());
  ((k == kCounts ? walk_mixed_block_fixed<kCounts>(tmpl, shape, voxels, next_bit, outside) : void()), ...);
}

// The walk with the template's size fixed at compile time, so that the context loops unroll.
template <typename NextBit, typename Outside = NoOutside>
void walk_mixed_block(const MaskContextTemplate& tmpl, const Coord& shape, uint8_t* voxels, NextBit&& next_bit,
                      const Outside& outside = Outside{}) {
  walk_mixed_block_dispatch(tmpl, shape, voxels, next_bit, outside,
                            std::make_integer_sequence<int, kMaskTemplateMax + 1>{});
}

}  // namespace cspz::detail
