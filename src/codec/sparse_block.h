// Values of single voxels straight from a block's nonzero coefficients, without decoding the
// block: value(x) = mean + sum over nonzero q(k) of Q(k) q(k) prod_a C_a[k_a][x_a]. For a reader
// whose query touches a few voxels of a large block. The sums are the decoder's own, for one
// voxel, in its order and in float, so a value equals the decoded one bit for bit: what the
// encoder verified on the decode is what the sparse form serves.
//
// The terms live in a flat "sparse form" that caller memory can hold (a reader's cache slot, no
// allocation): a SparseFormHeader, then `terms` float coefficients (dequantised, as the decoder
// computes them), then `terms` x rank frequency indices (uint8, or uint32 when an axis of the
// block exceeds 256 samples). 8-byte aligned.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "codec/block_payload.h"
#include "codec/quantizer.h"
#include "cspz/grid.h"

namespace cspz::detail {

struct SparseFormHeader {
  uint64_t terms = 0;
  double mean = 0.0;  // the block's float mean
  int32_t rank = 0;
  int32_t index_bytes = 1;  // 1 or 4
  int32_t shape[kMaxRank] = {};
};

// Whether `block` has a sparse form (raw blocks have none), its terms (nonzero coefficients),
// and the bytes a form of `terms` terms takes.
bool has_sparse_form(const QuantizedBlock& block);
uint64_t sparse_form_terms(const QuantizedBlock& block);
size_t sparse_form_bytes(int rank, const Coord& shape, uint64_t terms);
// Writes the sparse form of `block` (parsed for `shape`).
// REQUIRES: has_sparse_form(block); out.size() >= sparse_form_bytes(rank, shape, sparse_form_terms(block));
// out 8-byte aligned.
void write_sparse_form(const QuantizerShape& qs, int rank, const Coord& shape, const QuantizedBlock& block,
                       std::span<uint8_t> out);
const SparseFormHeader& sparse_form_header(const uint8_t* form);
// The value at block-local voxel `local`: reconstruct_block's value there, bit for bit (its
// sign of zero aside). REQUIRES: form written by write_sparse_form; matrices[a] =
// dct_matrix_float of the form's shape[a]; 0 <= local[a] < shape[a].
float sparse_form_value(const uint8_t* form, const float* const* matrices, const Coord& local);

// A block's sparse form in storage of its own, or a raw block's values.
class SparseBlock {
 public:
  // Keeps the nonzero coefficients of `block` (parsed for `shape`).
  void assign(const QuantizerShape& qs, int rank, const Coord& shape, const QuantizedBlock& block);

  // The value at `local` (coordinates inside the block): reconstruct_block's value at that
  // voxel. REQUIRES: 0 <= local[a] < shape[a].
  float value_at(const Coord& local) const;

  int64_t nonzero_count() const;

 private:
  int rank_ = 0;
  Coord shape_{};
  std::vector<uint64_t> form_;  // the sparse form (uint64_t for its alignment); empty for raw
  std::vector<float> raw_;
  const float* matrix_[kMaxRank] = {};
};

}  // namespace cspz::detail
