// The field decoder of the "tt" codec (doc/tt.md) for the container's registry: the whole grid
// is one block; decode_block contracts the cores at every voxel, and the sparse form keeps the
// decoded cores and corrections in a reader's slot and evaluates single voxels from them.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "codec/tt_payload.h"
#include "cspz/codec.h"

namespace cspz::detail {

inline constexpr uint32_t kTtFieldCodecId = 3;
inline constexpr const char* kTtCodecName = "tt";
// 2: the payload of tt_payload.h, each core coded as predictor residuals (1, the cores' entries
// themselves, is no longer read).
inline constexpr int kTtCodecVersion = 2;

// The section parameters: {"codec_version":2,"normalisation":12.5,"ranks":[2,3,3,3,3]}.
struct TtCodecParams {
  int codec_version = kTtCodecVersion;
  double normalisation = 0.0;  // max |field| over free voxels
  std::vector<int> ranks;      // bond ranks r_1 .. r_{n-1}; a payload with other ranks is corrupt

  std::string to_json() const;
  static Result<TtCodecParams> from_json(const std::string& json);
};

class TtFieldDecoder final : public FieldDecoder, public SparseFieldForm {
 public:
  // REQUIRES: tiling has one block (every edge the whole axis).
  TtFieldDecoder(const TtCodecParams& params, const BlockTiling& tiling);

  Status decode_block(int64_t block, std::span<const uint8_t> bytes, std::span<float> out) const override;
  // The scratch holds the cores of the section's bond ranks (without them, the largest cores a
  // payload of this grid may have, bond ranks capped as read_tt_header caps them); corrections
  // are read as the walk reaches them.
  size_t scratch_bytes() const override;
  Status decode_block_with(int64_t block, std::span<const uint8_t> bytes, std::span<float> out,
                           std::span<uint8_t> scratch) const override;

  const SparseFieldForm* sparse_form() const override { return this; }
  // The sparse form: a header, the dequantised cores and the corrections, in the slot.
  Status load_block(int64_t block, std::span<const uint8_t> bytes, uint64_t max_sparse_terms, std::span<uint8_t> slot,
                    std::span<uint8_t> scratch, BlockForm* form) const override;
  // tt_value at `local`: the same bits as decode_block's value there, before the float cast.
  double sparse_value(const uint8_t* slot, const Coord& local) const override;
  // Multiplies per voxel: sum_k r_k r_{k+1}.
  uint64_t sparse_terms(const uint8_t* slot) const override;
  // sparse_form_bytes of the payload's header (0 for an empty payload: it has no sparse form).
  Result<size_t> sparse_bytes(int64_t block, std::span<const uint8_t> bytes) const override;

  // The view of a slot that load_block left in sparse form (for interpolation and tests).
  TtView slot_view(const uint8_t* slot) const;
  // Bytes of the sparse form of a payload with this header.
  static size_t sparse_form_bytes(const TtPayloadHeader& header);

 private:
  Status check_block(int64_t block) const;
  // read_tt_header, and the payload's bond ranks against params_.ranks.
  Status read_header(std::span<const uint8_t> bytes, TtPayloadHeader* h) const;
  TtCodecParams params_;
  BlockTiling tiling_;
};

// The registry's factory: parses the params and checks that the tiling is one block.
Result<std::unique_ptr<FieldDecoder>> make_tt_field_decoder(const DecoderContext& ctx);

}  // namespace cspz::detail
