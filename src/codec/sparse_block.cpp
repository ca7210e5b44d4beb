#include "codec/sparse_block.h"

#include <cmath>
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
    *coef = dequantized_value(v, block.step, frequency_weight(qs, rank, k));
    h->abs_sum += std::abs(static_cast<double>(*coef));
    ++coef;
    for (int a = 0; a < rank; ++a) *index++ = static_cast<Index>(k[a]);
  });
}

template <typename Index>
double sum_terms(const SparseFormHeader& h, const uint8_t* form, const double* const* column, const int64_t* stride) {
  const int rank = h.rank;
  const float* coef = coefficients_of(form);
  const Index* k = reinterpret_cast<const Index*>(form + indices_offset(h.terms));
  double sum = 0.0;
  for (uint64_t t = 0; t < h.terms; ++t) {
    double p = coef[t];
    for (int a = 0; a < rank; ++a) p *= column[a][k[a] * stride[a]];
    sum += p;
    k += rank;
  }
  return sum;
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
  h.abs_sum = std::abs(h.mean);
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

double sparse_form_value(const uint8_t* form, const double* const* matrices, const Coord& local) {
  const SparseFormHeader& h = sparse_form_header(form);
  // Row k of axis a's matrix at column local[a] is matrices[a][k * n_a + local[a]]: point each
  // axis at its column once, so a term costs rank loads and multiplies.
  const double* column[kMaxRank];
  int64_t stride[kMaxRank];
  for (int a = 0; a < h.rank; ++a) {
    column[a] = matrices[a] + local[a];
    stride[a] = h.shape[a];
  }
  const double sum =
      h.index_bytes == 1 ? sum_terms<uint8_t>(h, form, column, stride) : sum_terms<uint32_t>(h, form, column, stride);
  return h.mean + sum;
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
  for (int a = 0; a < rank; ++a) matrix_[a] = dct_matrix_double(shape[a]).data();
}

double SparseBlock::value_at(const Coord& local) const {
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
