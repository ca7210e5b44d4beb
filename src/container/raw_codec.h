// The `raw` codecs of format v1 (doc/format.md, "Codecs of version 1"): float32 little-endian
// field blocks and bit-packed mask blocks, uncompressed. They make the container testable end
// to end and are the reference the real codecs are measured against.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "cspz/codec.h"

namespace cspz::detail {

inline constexpr const char* kRawCodecName = "raw";
inline constexpr uint32_t kRawFieldCodecId = 1;
inline constexpr uint32_t kRawMaskCodecId = 1;

// Replaces *out with the raw encoding of a block's voxels.
void encode_raw_field_block(std::span<const float> voxels, std::vector<uint8_t>* out);
// REQUIRES: every voxel is 0 or 1.
void encode_raw_mask_block(std::span<const uint8_t> voxels, std::vector<uint8_t>* out);

Result<std::unique_ptr<FieldDecoder>> make_raw_field_decoder(const DecoderContext& ctx);
Result<std::unique_ptr<MaskDecoder>> make_raw_mask_decoder(const DecoderContext& ctx);

}  // namespace cspz::detail
