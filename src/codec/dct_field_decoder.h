// The field decoder of the "dct" codec for the container's registry, with sparse evaluation:
// values at a few voxels of a block straight from its nonzero coefficients, for a reader whose
// query is small against the block.
#pragma once

#include <cstdint>
#include <memory>
#include <span>

#include "codec/quantizer.h"
#include "codec/sparse_block.h"
#include "cspz/codec.h"
#include "cspz/compressor.h"

namespace cspz::detail {

inline constexpr uint32_t kDctFieldCodecId = 2;

class DctFieldDecoder final : public FieldDecoder, public SparseFieldForm {
 public:
  DctFieldDecoder(const FieldCodecParams& params, const BlockTiling& tiling);

  // Sizes this thread's decode scratch for the largest block (the raw-block buffer; the
  // coefficient tree grows with a block's nonzeros and keeps its capacity).
  void reserve_thread_scratch() const override;
  // Safe from many threads; allocates only the first time a thread sees a block this large.
  Status decode_block(int64_t block, std::span<const uint8_t> bytes, std::span<float> out) const override;

  const SparseFieldForm* sparse_form() const override { return this; }
  // SparseFieldForm: the sparse form is sparse_block.h's (raw blocks have none, and decode).
  Status load_block(int64_t block, std::span<const uint8_t> bytes, uint64_t max_sparse_terms, std::span<uint8_t> slot,
                    BlockForm* form) const override;
  double sparse_value(const uint8_t* slot, const Coord& local) const override;
  uint64_t sparse_terms(const uint8_t* slot) const override;

  // Parses block `block` into *sparse, whose value_at(local) then gives single voxels.
  Status sparse_block(int64_t block, std::span<const uint8_t> bytes, SparseBlock* sparse) const;
  // values[i] = the decoded value at block-local voxel local[i] (sparse_block + value_at).
  Status evaluate(int64_t block, std::span<const uint8_t> bytes, std::span<const Coord> local,
                  std::span<double> values) const;

  const FieldCodecParams& params() const { return params_; }

 private:
  FieldCodecParams params_;
  QuantizerShape qs_;
  BlockTiling tiling_;
  // The DCT matrices of axis a's full blocks ([a][0]) and of its last, partial block ([a][1]),
  // fetched once so that sparse_value takes no lock.
  const double* matrix_[kMaxRank][2] = {};
};

// The registry's factory: parses the section's params (FieldCodecParams JSON) and checks the
// tiling's rank.
Result<std::unique_ptr<FieldDecoder>> make_dct_field_decoder(const DecoderContext& ctx);

}  // namespace cspz::detail
