// The "tt" field encoder (doc/tt.md, "Encoding"): TT-SVD, rank and step candidates, sparse
// corrections, and the check of every free voxel through the decoder's own evaluation.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "codec/tt_eval.h"
#include "cspz/grid.h"
#include "cspz/status.h"

namespace cspz::detail {

enum class TtBoundKind {
  kMaxAbs,  // |decoded - original| <= value on every free voxel
  kRmse,    // sqrt(mean over free voxels of (decoded - original)^2) <= value
};

struct TtBound {
  TtBoundKind kind = TtBoundKind::kMaxAbs;
  double value = 0.0;  // in field units, > 0
};

struct TtEncodeOptions {
  int max_bond = kMaxTtBondRank;
  int fill_rounds = 3;  // tt_decompose.h
  // Threads for the walks over the grid (core/thread_count.h); the encoding is the same for any.
  int threads = 1;
  // Truncation candidates: the singular values dropped at each bond are at most
  // c * bound * sqrt(voxels), for c = drop_factors[i].
  std::vector<double> drop_factors = {1.0 / 64, 1.0 / 16, 1.0 / 4, 1.0, 4.0, 16.0, 64.0};
};

struct TtEncoding {
  std::vector<uint8_t> payload;  // empty when no voxel is free
  int bond[kMaxRank + 1] = {};
  int64_t parameters = 0;   // core numbers
  int64_t corrections = 0;  // voxels with a sparse correction
  // Over free voxels, measured by decoding the payload (tt_eval.h's for_each_tt_value).
  int64_t free_voxels = 0;
  double max_abs_error = 0.0;
  double rmse = 0.0;
};

// Encodes the grid `values` (C order over `shape`) whose voxels with forbidden[i] == 1 are
// don't-care (NaN allowed there) so that the decoded floats meet `bound` on every free voxel,
// keeping the smallest payload among the candidates tried.
// REQUIRES: sizes agree with the shape; every free value finite; bound.value > 0.
Result<TtEncoding> encode_tt_field(int rank, const Coord& shape, std::span<const float> values,
                                   std::span<const uint8_t> forbidden, const TtBound& bound,
                                   const TtEncodeOptions& options = {});

}  // namespace cspz::detail
