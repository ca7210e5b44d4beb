// The field decoder of the "dct" codec for the container's registry, with sparse evaluation:
// values at a few voxels of a block straight from its nonzero coefficients, for a reader whose
// query is small against the block.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "codec/quantizer.h"
#include "codec/sparse_block.h"
#include "cspz/codec.h"
#include "cspz/compressor.h"

namespace cspz::detail {

inline constexpr uint32_t kDctFieldCodecId = 2;
// The longest block edge a DCT block may have (doc/format.md, "Limits"): the transform keeps an
// n x n matrix per edge n (12 bytes an entry: 12 MiB at 1024); a whole-axis block of an axis
// sampled every 0.2 degrees over 180 (901 samples) fits.
inline constexpr int64_t kMaxDctEdge = 1024;

class DctFieldDecoder final : public FieldDecoder, public SparseFieldForm {
 public:
  DctFieldDecoder(const FieldCodecParams& params, const BlockTiling& tiling);

  // Safe from many threads: decode_block_with in a scratch of the calling thread's, allocated
  // the first time a thread decodes a block of this decoder's size.
  Status decode_block(int64_t block, std::span<const uint8_t> bytes, std::span<float> out) const override;
  // The scratch: the coefficient models, then an arena for the parsed block and the inverse
  // transform's buffers, sized for the largest block whatever its coefficients (up to
  // kMaxScratchBytes; a block that needs more takes the rest from the heap).
  size_t scratch_bytes() const override;
  Status decode_block_with(int64_t block, std::span<const uint8_t> bytes, std::span<float> out,
                           std::span<uint8_t> scratch) const override;

  const SparseFieldForm* sparse_form() const override { return this; }
  // SparseFieldForm: the sparse form is sparse_block.h's (raw blocks have none, and decode).
  Status load_block(int64_t block, std::span<const uint8_t> bytes, uint64_t max_sparse_terms, std::span<uint8_t> slot,
                    std::span<uint8_t> scratch, BlockForm* form) const override;
  double sparse_value(const uint8_t* slot, const Coord& local) const override;
  uint64_t sparse_terms(const uint8_t* slot) const override;

  // Parses block `block` into *sparse, whose value_at(local) then gives single voxels.
  Status sparse_block(int64_t block, std::span<const uint8_t> bytes, SparseBlock* sparse) const;
  // values[i] = the decoded value at block-local voxel local[i] (sparse_block + value_at).
  Status evaluate(int64_t block, std::span<const uint8_t> bytes, std::span<const Coord> local,
                  std::span<double> values) const;

  const FieldCodecParams& params() const { return params_; }

  // The most scratch_bytes() asks; blocks of more than about 1.5 M voxels (a whole-axis file)
  // would need more in the worst case, and then grow their arrays on demand instead.
  static constexpr size_t kMaxScratchBytes = size_t{32} << 20;

 private:
  // Bytes of the arena part of the scratch, and whether the parsed tree reserves its full box.
  size_t arena_bytes() const;
  bool reserves_full_box() const;
  // The calling thread's scratch for the calls that are given none.
  std::span<uint8_t> thread_scratch() const;

  FieldCodecParams params_;
  QuantizerShape qs_;
  BlockTiling tiling_;
  // The DCT matrices of axis a's full blocks ([a][0]) and of its last, partial block ([a][1]),
  // fetched once so that sparse_value takes no lock.
  const float* matrix_[kMaxRank][2] = {};
};

// kUnsupported when an edge of `tiling` (named `what`) exceeds kMaxDctEdge.
Status check_dct_edges(const BlockTiling& tiling, const std::string& what);

// The registry's factory: parses the section's params (FieldCodecParams JSON) and checks the
// tiling's rank and edges (kUnsupported beyond kMaxDctEdge).
Result<std::unique_ptr<FieldDecoder>> make_dct_field_decoder(const DecoderContext& ctx);

}  // namespace cspz::detail
