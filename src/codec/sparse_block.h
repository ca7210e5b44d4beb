// Values of single voxels straight from a block's nonzero coefficients, without decoding the
// block: value(x) = mean + sum over nonzero q(k) of Q(k) q(k) prod_a C_a[k_a][x_a]. For a reader
// whose query touches a few voxels of a large block.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "codec/block_payload.h"
#include "codec/quantizer.h"
#include "cspz/grid.h"

namespace cspz::detail {

class SparseBlock {
 public:
  // Keeps the nonzero coefficients of `block` (parsed for `shape`).
  void assign(const QuantizerShape& qs, int rank, const Coord& shape, const QuantizedBlock& block);

  // The value at `local` (coordinates inside the block). Equals reconstruct_block's value at
  // that voxel to float rounding. REQUIRES: 0 <= local[a] < shape[a].
  double value_at(const Coord& local) const;

  int64_t nonzero_count() const { return static_cast<int64_t>(value_.size()); }

 private:
  int rank_ = 0;
  Coord shape_{};
  BlockKind kind_ = BlockKind::kEmpty;
  double mean_ = 0.0;
  std::vector<int32_t> index_;  // rank entries per nonzero coefficient
  std::vector<double> value_;   // the dequantised coefficient
  std::vector<float> raw_;
  std::span<const double> matrix_[kMaxRank];
};

}  // namespace cspz::detail
