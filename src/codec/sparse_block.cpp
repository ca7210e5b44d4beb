#include "codec/sparse_block.h"

#include <cstring>

#include "codec/dct.h"

namespace cspz::detail {

namespace {

size_t round_up8(size_t n) { return (n + 7) / 8 * 8; }

float* coefficients_of(uint8_t* form) { return reinterpret_cast<float*>(form + sizeof(SparseFormHeader)); }
const float* coefficients_of(const uint8_t* form) {
  return reinterpret_cast<const float*>(form + sizeof(SparseFormHeader));
}
size_t indices_offset(uint64_t terms) { return sizeof(SparseFormHeader) + round_up8(terms * sizeof(float)); }

// One byte per frequency index when every axis of the block has at most 256 samples.
int index_bytes_for(int rank, const Coord& shape) {
  for (int a = 0; a < rank; ++a) {
    if (shape[a] > 256) return 4;
  }
  return 1;
}

template <typename Index>
void write_indices(const QuantizerShape& qs, int rank, const QuantizedBlock& block, uint8_t* form,
                   SparseFormHeader* h) {
  float* coef = coefficients_of(form);
  auto* index = reinterpret_cast<Index*>(form + indices_offset(h->terms));
  block.q.for_each_nonzero([&](const Coord& k, int32_t v) {
    *coef++ = dequantized_value(v, block.step, frequency_weight(qs, rank, k));
    for (int a = 0; a < rank; ++a) *index++ = static_cast<Index>(k[a]);
  });
}

// The decoder's sums for one voxel (tree_inverse.cpp), in its order and in float: a node of
// depth d sums, from 0 (the root from the mean), C_d[k_d][x_d] times each child's value in
// ascending k_d, and a line sums its coefficients times C_last[k][x]. The terms come in C order
// of k, so the nodes on the current term's path are open, one partial sum per depth; when a
// term's digits first differ from the previous term's at axis p, the nodes deeper than p are
// complete and each is added into its parent.
template <typename Index>
float sum_tree(const SparseFormHeader& h, const uint8_t* form, const float* const* column, const int64_t* stride) {
  const int last = h.rank - 1;
  const float* coef = coefficients_of(form);
  const Index* k = reinterpret_cast<const Index*>(form + indices_offset(h.terms));
  float acc[kMaxRank] = {};
  acc[0] = static_cast<float>(h.mean);
  auto close_to = [&](const Index* prev, int p) {
    for (int d = last; d > p; --d) {
      acc[d - 1] += column[d - 1][prev[d - 1] * stride[d - 1]] * acc[d];
      acc[d] = 0.0f;
    }
  };
  const Index* prev = nullptr;
  for (uint64_t t = 0; t < h.terms; ++t, k += h.rank) {
    if (prev != nullptr) {
      int p = 0;
      while (p < last && k[p] == prev[p]) ++p;
      close_to(prev, p);
    }
    acc[last] += coef[t] * column[last][k[last] * stride[last]];
    prev = k;
  }
  if (prev != nullptr) close_to(prev, 0);
  return acc[0];
}

}  // namespace

bool has_sparse_form(const QuantizedBlock& block) { return block.kind != BlockKind::kRaw; }

uint64_t sparse_form_terms(const QuantizedBlock& block) {
  if (block.kind != BlockKind::kCoefficients) return 0;
  uint64_t n = 0;
  for (const int32_t v : block.q.values()) n += v != 0;
  return n;
}

size_t sparse_form_bytes(int rank, const Coord& shape, uint64_t terms) {
  const auto index_bytes = static_cast<size_t>(index_bytes_for(rank, shape));
  return indices_offset(terms) + round_up8(terms * static_cast<size_t>(rank) * index_bytes);
}

void write_sparse_form(const QuantizerShape& qs, int rank, const Coord& shape, const QuantizedBlock& block,
                       std::span<uint8_t> out) {
  SparseFormHeader h;
  h.terms = sparse_form_terms(block);
  h.mean = block.kind == BlockKind::kEmpty ? 0.0 : block.mean;
  h.rank = rank;
  for (int a = 0; a < rank; ++a) h.shape[a] = static_cast<int32_t>(shape[a]);
  h.index_bytes = index_bytes_for(rank, shape);
  if (block.kind == BlockKind::kCoefficients) {
    if (h.index_bytes == 1) {
      write_indices<uint8_t>(qs, rank, block, out.data(), &h);
    } else {
      write_indices<uint32_t>(qs, rank, block, out.data(), &h);
    }
  }
  std::memcpy(out.data(), &h, sizeof h);
}

const SparseFormHeader& sparse_form_header(const uint8_t* form) {
  return *reinterpret_cast<const SparseFormHeader*>(form);
}

float sparse_form_value(const uint8_t* form, const float* const* matrices, const Coord& local) {
  const SparseFormHeader& h = sparse_form_header(form);
  // Row k of axis a's matrix at column local[a] is matrices[a][k * n_a + local[a]]: point each
  // axis at its column once, so a term costs one load and multiply-add, and a closed node one
  // more.
  const float* column[kMaxRank];
  int64_t stride[kMaxRank];
  for (int a = 0; a < h.rank; ++a) {
    column[a] = matrices[a] + local[a];
    stride[a] = h.shape[a];
  }
  return h.index_bytes == 1 ? sum_tree<uint8_t>(h, form, column, stride) : sum_tree<uint32_t>(h, form, column, stride);
}

void SparseBlock::assign(const QuantizerShape& qs, int rank, const Coord& shape, const QuantizedBlock& block) {
  rank_ = rank;
  shape_ = shape;
  form_.clear();
  raw_.clear();
  if (block.kind == BlockKind::kRaw) {
    raw_.assign(block.raw.begin(), block.raw.end());
    return;
  }
  form_.resize(sparse_form_bytes(rank, shape, sparse_form_terms(block)) / sizeof(uint64_t));
  write_sparse_form(qs, rank, shape, block,
                    std::span<uint8_t>(reinterpret_cast<uint8_t*>(form_.data()), form_.size() * sizeof(uint64_t)));
  for (int a = 0; a < rank; ++a) matrix_[a] = dct_matrix_float(shape[a]).data();
}

float SparseBlock::value_at(const Coord& local) const {
  if (form_.empty()) {
    int64_t flat = 0;
    for (int a = 0; a < rank_; ++a) flat = flat * shape_[a] + local[a];
    return raw_[static_cast<size_t>(flat)];
  }
  return sparse_form_value(reinterpret_cast<const uint8_t*>(form_.data()), matrix_, local);
}

int64_t SparseBlock::nonzero_count() const {
  return form_.empty() ? 0
                       : static_cast<int64_t>(sparse_form_header(reinterpret_cast<const uint8_t*>(form_.data())).terms);
}

}  // namespace cspz::detail
