// Evaluating a tensor train (doc/tt.md): the one place where TT values are computed.
//
// A TT of rank d over a grid n_0 x ... x n_{d-1} has bond ranks r_0 = 1, r_1..r_{d-1}, r_d = 1
// and cores G_k stored slice-major: core k holds n_k slices, each an r_k x r_{k+1} row-major
// matrix, so slice i of core k starts at cores[k] + i * r_k * r_{k+1}. A voxel's value is the
// product G_0[i_0] G_1[i_1] ... G_{d-1}[i_{d-1}] (a 1 x 1 matrix), formed left to right as a row
// vector times a matrix, in double, plus the voxel's sparse correction when it has one.
//
// Every caller (the encoder's error check, point queries, the whole-grid decode) goes through
// row_times_slice, so a voxel's value is the same bits whichever path computes it: the
// whole-grid walk only reuses the row vectors of the prefixes it shares with the previous voxel.
// Requires IEEE double without contraction (ISO C++ mode: -ffp-contract=off), as the DCT codec.
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>

#include "cspz/grid.h"

namespace cspz::detail {

// The largest bond rank the codec writes or reads; row vectors live on the stack.
inline constexpr int kMaxTtBondRank = 64;

// A decoded TT with its sparse corrections, as views into memory its owner keeps (a decoder's
// slot, or a TtDecoded's vectors).
// Invariant: 1 <= rank <= kMaxRank; bond[0] == bond[rank] == 1, 1 <= bond[k] <= kMaxTtBondRank;
// cores[k] holds shape[k] * bond[k] * bond[k+1] doubles; correction_index is strictly
// ascending with entries in [0, prod shape), correction_value holds as many doubles.
struct TtView {
  int rank = 0;
  Coord shape{};
  int bond[kMaxRank + 1] = {};
  const double* cores[kMaxRank] = {};
  std::span<const int64_t> correction_index;
  std::span<const double> correction_value;
};

// out[c] = sum_{j < rows} row[j] * slice[j * cols + c], summed from j = 0 upwards.
// REQUIRES: out does not alias row.
inline void row_times_slice(const double* row, int rows, const double* slice, int cols, double* out) {
  for (int c = 0; c < cols; ++c) {
    double s = row[0] * slice[c];
    for (int j = 1; j < rows; ++j) s += row[j] * slice[j * cols + c];
    out[c] = s;
  }
}

inline const double* tt_slice(const TtView& tt, int k, int64_t i) {
  return tt.cores[k] + i * tt.bond[k] * tt.bond[k + 1];
}

// The correction at flat voxel `flat`, 0.0 when it has none (binary search).
inline double tt_correction(const TtView& tt, int64_t flat) {
  const auto it = std::lower_bound(tt.correction_index.begin(), tt.correction_index.end(), flat);
  if (it == tt.correction_index.end() || *it != flat) return 0.0;
  return tt.correction_value[static_cast<size_t>(it - tt.correction_index.begin())];
}

// The TT product at `voxel` without its correction. Allocates nothing.
// REQUIRES: 0 <= voxel[a] < shape[a].
inline double tt_product(const TtView& tt, const Coord& voxel) {
  double a[kMaxTtBondRank], b[kMaxTtBondRank];
  a[0] = 1.0;  // the 1 x 1 row before core 0
  const double* row = a;
  double* next = b;
  for (int k = 0; k < tt.rank; ++k) {
    row_times_slice(row, tt.bond[k], tt_slice(tt, k, voxel[k]), tt.bond[k + 1], next);
    row = next;
    next = next == a ? b : a;
  }
  return row[0];
}

// The decoded value at `voxel`: product plus correction. Allocates nothing.
inline double tt_value(const TtView& tt, const Coord& voxel, int64_t flat) {
  return tt_product(tt, voxel) + tt_correction(tt, flat);
}

// The last stage of a walk over the grid: the products of one row vector with every slice of the
// last core (a column each, as r_d = 1), each summed as row_times_slice sums it (from j = 0's term
// upwards), but across the columns at once from the core transposed, so that the sums vectorise.
// A core too large for the transposed buffer is summed one row_times_slice per column.
class LastCoreRows {
 public:
  static constexpr int64_t kMaxEntries = 1536;  // 12 KiB of stack for the transposed core
  static constexpr int64_t kMaxColumns = 512;   // and 4 KiB for a run of products

  explicit LastCoreRows(const TtView& tt)
      : tt_(tt), last_(tt.rank - 1), rows_(tt.bond[last_]), columns_(tt.shape[last_]) {
    transposed_ = columns_ <= kMaxColumns && rows_ * columns_ <= kMaxEntries;
    if (!transposed_) return;
    for (int j = 0; j < rows_; ++j) {
      for (int64_t c = 0; c < columns_; ++c) core_[j * columns_ + c] = tt_slice(tt, last_, c)[j];
    }
  }

  // Calls fn(c0, products, n) for runs of columns [c0, c0 + n) that cover the core in order;
  // products[c] is column c0 + c's.
  template <typename Fn>
  void for_each_run(const double* row, Fn&& fn) {
    if (!transposed_) {
      for (int64_t c0 = 0; c0 < columns_; c0 += kMaxColumns) {
        const int64_t n = std::min(kMaxColumns, columns_ - c0);
        for (int64_t c = 0; c < n; ++c) row_times_slice(row, rows_, tt_slice(tt_, last_, c0 + c), 1, &products_[c]);
        fn(c0, static_cast<const double*>(products_), n);
      }
      return;
    }
    const double r0 = row[0];
    for (int64_t c = 0; c < columns_; ++c) products_[c] = r0 * core_[c];
    for (int j = 1; j < rows_; ++j) {
      const double rj = row[j];
      const double* g = core_ + j * columns_;
      for (int64_t c = 0; c < columns_; ++c) products_[c] += rj * g[c];
    }
    fn(int64_t{0}, static_cast<const double*>(products_), columns_);
  }

 private:
  const TtView& tt_;
  int last_, rows_;
  int64_t columns_;
  bool transposed_;
  double core_[kMaxEntries];
  double products_[kMaxColumns];
};

// Calls fn(flat, products, n) for runs of voxels [flat, flat + n) that cover, in C order, the
// voxels whose index on axis 0 lies in [first, end) (the whole grid by default), products[c] the
// TT product at flat + c exactly as tt_product computes it (the same sums of the same products
// in the same order): the row vector after cores 0..k is kept per depth and recomputed only from
// the first axis whose index changed. REQUIRES: 0 <= first < end <= shape[0], and the whole
// axis when the TT has rank 1 (axis 0 is then the last core's).
template <typename Fn>
void for_each_tt_run(const TtView& tt, Fn&& fn, int64_t first = 0, int64_t end = -1) {
  const int d = tt.rank;
  // prefix[k]: the row after cores 0..k-1 (prefix[0] = the 1 x 1 one).
  double prefix[kMaxRank + 1][kMaxTtBondRank];
  prefix[0][0] = 1.0;
  Coord lo{}, hi = tt.shape;
  lo[0] = first;
  if (end >= 0) hi[0] = end;
  Coord i = lo;
  int from = 0;  // the first depth whose prefix is stale
  const int last = d - 1;
  int64_t flat = first;
  for (int a = 1; a < d; ++a) flat *= tt.shape[a];
  LastCoreRows last_core(tt);
  for (;;) {
    for (int k = from; k < last; ++k) {
      row_times_slice(prefix[k], tt.bond[k], tt_slice(tt, k, i[k]), tt.bond[k + 1], prefix[k + 1]);
    }
    last_core.for_each_run(prefix[last],
                           [&](int64_t c0, const double* products, int64_t n) { fn(flat + c0, products, n); });
    flat += tt.shape[last];
    from = next_coord(last, lo, hi, i);
    if (from < 0) return;
  }
}

// A walk over the grid cut into slabs for threads: slab s holds index s of axis 0 (at rank 1,
// the one slab is the whole grid). The slabs depend on the grid alone, so that a figure summed
// slab by slab in order is the same on any number of threads.
inline int64_t tt_slab_count(const TtView& tt) { return tt.rank >= 2 ? tt.shape[0] : 1; }

// for_each_tt_run over slab `slab` (tt_slab_count).
template <typename Fn>
void for_each_tt_run_in_slab(const TtView& tt, int64_t slab, Fn&& fn) {
  if (tt.rank >= 2) {
    for_each_tt_run(tt, fn, slab, slab + 1);
  } else {
    for_each_tt_run(tt, fn);
  }
}

// Calls fn(flat, product) for every voxel in C order, product as for_each_tt_run gives it.
template <typename Fn>
void for_each_tt_product(const TtView& tt, Fn&& fn) {
  for_each_tt_run(tt, [&](int64_t flat, const double* products, int64_t n) {
    for (int64_t c = 0; c < n; ++c) fn(flat + c, products[c]);
  });
}

// Calls fn(flat, value) for every voxel in C order: for_each_tt_product plus the corrections,
// merged in order; value == tt_value(voxel) bit for bit.
template <typename Fn>
void for_each_tt_value(const TtView& tt, Fn&& fn) {
  size_t next = 0;
  const size_t count = tt.correction_index.size();
  for_each_tt_product(tt, [&](int64_t flat, double product) {
    double correction = 0.0;
    if (next < count && tt.correction_index[next] == flat) correction = tt.correction_value[next++];
    fn(flat, product + correction);
  });
}

// The multilinear interpolant of the decoded grid at fractional index `x` (x[a] in
// [0, shape[a] - 1]): each core's slice is (1 - t) G[i] + t G[i + 1], i = floor(x), t = x - i,
// contracted left to right; the corrections of the 2^rank corner voxels are blended with the
// same weights. Allocates nothing. REQUIRES: every x[a] in range and finite.
inline double tt_interpolate(const TtView& tt, const double* x) {
  double a[kMaxTtBondRank], b[kMaxTtBondRank];
  double slice[kMaxTtBondRank * kMaxTtBondRank];
  a[0] = 1.0;
  const double* row = a;
  double* next = b;
  Coord lo{};
  double t[kMaxRank] = {};
  for (int k = 0; k < tt.rank; ++k) {
    const int64_t top = tt.shape[k] - 1;
    lo[k] = std::clamp<int64_t>(static_cast<int64_t>(x[k]), 0, top > 0 ? top - 1 : 0);
    t[k] = top > 0 ? x[k] - static_cast<double>(lo[k]) : 0.0;
    const int entries = tt.bond[k] * tt.bond[k + 1];
    const double* g0 = tt_slice(tt, k, lo[k]);
    const double* g1 = top > 0 ? tt_slice(tt, k, lo[k] + 1) : g0;
    for (int e = 0; e < entries; ++e) slice[e] = (1.0 - t[k]) * g0[e] + t[k] * g1[e];
    row_times_slice(row, tt.bond[k], slice, tt.bond[k + 1], next);
    row = next;
    next = next == a ? b : a;
  }
  double value = row[0];
  if (tt.correction_index.empty()) return value;
  Coord strides{};
  int64_t s = 1;
  for (int k = tt.rank - 1; k >= 0; --k) {
    strides[k] = s;
    s *= tt.shape[k];
  }
  for (uint32_t corner = 0; corner < (1u << tt.rank); ++corner) {
    double w = 1.0;
    int64_t flat = 0;
    for (int k = 0; k < tt.rank; ++k) {
      const bool up = (corner >> k) & 1u;
      if (up && tt.shape[k] == 1) {
        w = 0.0;
        break;
      }
      w *= up ? t[k] : 1.0 - t[k];
      flat += (lo[k] + (up ? 1 : 0)) * strides[k];
    }
    if (w != 0.0) value += w * tt_correction(tt, flat);
  }
  return value;
}

}  // namespace cspz::detail
