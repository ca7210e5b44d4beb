// The mask schemes' entries in the container's codec registry (src/container/codec_registry.cpp):
// codec ids within the mask section (1 is "raw") and the factories that build a scheme's
// decoder from its section.
#pragma once

#include <cstdint>
#include <memory>

#include "cspz/codec.h"

namespace cspz::detail {

inline constexpr uint32_t kLosslessMaskCodecId = 2;
inline constexpr uint32_t kConservativeMaskCodecId = 3;
inline constexpr uint32_t kHullMaskCodecId = 4;
inline constexpr uint32_t kAnalyticMaskCodecId = 5;

Result<std::unique_ptr<MaskDecoder>> make_lossless_mask_decoder(const DecoderContext& ctx);
Result<std::unique_ptr<MaskDecoder>> make_conservative_mask_decoder(const DecoderContext& ctx);
Result<std::unique_ptr<MaskDecoder>> make_hull_mask_decoder(const DecoderContext& ctx);
Result<std::unique_ptr<MaskDecoder>> make_analytic_mask_decoder(const DecoderContext& ctx);

}  // namespace cspz::detail
