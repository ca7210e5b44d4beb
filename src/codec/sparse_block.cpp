#include "codec/sparse_block.h"

#include "codec/dct.h"

namespace cspz::detail {

void SparseBlock::assign(const QuantizerShape& qs, int rank, const Coord& shape, const QuantizedBlock& block) {
  rank_ = rank;
  shape_ = shape;
  kind_ = block.kind;
  mean_ = block.mean;
  index_.clear();
  value_.clear();
  raw_.clear();
  if (kind_ == BlockKind::kRaw) raw_ = block.raw;
  if (kind_ != BlockKind::kCoefficients) return;
  for (int a = 0; a < rank; ++a) matrix_[a] = dct_matrix_double(shape[a]);
  block.q.for_each_nonzero([&](const Coord& k, int32_t v) {
    for (int a = 0; a < rank; ++a) index_.push_back(static_cast<int32_t>(k[a]));
    value_.push_back(dequantized_value(v, block.step, frequency_weight(qs, rank, k)));
  });
}

double SparseBlock::value_at(const Coord& local) const {
  switch (kind_) {
    case BlockKind::kEmpty:
      return 0.0;
    case BlockKind::kMeanOnly:
      return mean_;
    case BlockKind::kRaw: {
      int64_t flat = 0;
      for (int a = 0; a < rank_; ++a) flat = flat * shape_[a] + local[a];
      return raw_[static_cast<size_t>(flat)];
    }
    case BlockKind::kCoefficients:
      break;
  }
  double sum = 0.0;
  const int32_t* k = index_.data();
  for (double v : value_) {
    double p = v;
    for (int a = 0; a < rank_; ++a) p *= matrix_[a][static_cast<size_t>(k[a] * shape_[a] + local[a])];
    sum += p;
    k += rank_;
  }
  return mean_ + sum;
}

}  // namespace cspz::detail
