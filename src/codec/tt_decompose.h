// TT-SVD of a full grid (doc/tt.md, "Construction"): sequential truncated SVDs of the
// unfoldings, in double, with forbidden voxels treated as missing.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "codec/tt_eval.h"
#include "cspz/grid.h"
#include "cspz/status.h"

namespace cspz::detail {

// A TT that owns its cores (layout of tt_eval.h), without corrections.
struct TtCores {
  int rank = 0;
  Coord shape{};
  int bond[kMaxRank + 1] = {};
  std::vector<std::vector<double>> cores;  // rank entries

  // A view of the cores with no corrections. REQUIRES: *this outlives the view.
  TtView view() const;
  // The numbers the cores hold.
  int64_t parameters() const;
};

struct TtSvdOptions {
  // A singular value at or below this is dropped at every bond (absolute, in field units times
  // sqrt(voxels) scale: the Frobenius norm of what is dropped at one bond).
  double drop_below = 0.0;
  int max_bond = kMaxTtBondRank;
  // Rounds of "fill the forbidden voxels with the current TT, decompose again" after the first;
  // round r (0 .. fill_rounds) drops below drop_below * 4^(fill_rounds - r).
  int fill_rounds = 3;
  // Threads for the refills (core/thread_count.h); the decomposition is the same for any.
  int threads = 1;
};

// The TT-SVD of `values` (C order over `shape`, `rank` axes). Forbidden voxels (forbidden[i] ==
// 1) are don't-care: a non-finite one starts at the mean of the free voxels, a finite one at its
// value, and after each decomposition but the last every forbidden voxel takes the TT's value
// there (thresholds as TtSvdOptions::fill_rounds says).
// REQUIRES: values.size() == forbidden.size() == prod shape; every free value finite.
Result<TtCores> tt_svd(int rank, const Coord& shape, std::span<const float> values, std::span<const uint8_t> forbidden,
                       const TtSvdOptions& options);

// The TT-SVD of a grid held in double (no missing voxels), truncating as options say.
TtCores tt_svd_dense(int rank, const Coord& shape, std::span<const double> values, const TtSvdOptions& options);

}  // namespace cspz::detail
