#include "mask/mask_codec_entries.h"

#include <string>

#include "cspz/mask.h"
#include "mask/mask_section_decoder.h"

namespace cspz::detail {

namespace {

// The section's params must name the scheme its codec name promises.
Result<std::unique_ptr<MaskDecoder>> make_for(MaskScheme scheme, const DecoderContext& ctx) {
  const nlohmann::json params =
      nlohmann::json::parse(ctx.metadata.section(ctx.section).params, nullptr, /*allow_exceptions=*/false);
  CSPZ_ASSIGN_OR_RETURN(auto decoder,
                        MaskSectionDecoder::make(params, ctx.tiling, ctx.metadata.grid, ctx.metadata.robot_json));
  if (decoder->scheme() != scheme) {
    return Status::corruption(std::string(mask_codec_name(scheme)) + " section params do not name scheme '" +
                              std::string(mask_scheme_name(scheme)) + "'");
  }
  return std::unique_ptr<MaskDecoder>(std::move(decoder));
}

}  // namespace

Result<std::unique_ptr<MaskDecoder>> make_lossless_mask_decoder(const DecoderContext& ctx) {
  return make_for(MaskScheme::kLossless, ctx);
}
Result<std::unique_ptr<MaskDecoder>> make_conservative_mask_decoder(const DecoderContext& ctx) {
  return make_for(MaskScheme::kConservative, ctx);
}
Result<std::unique_ptr<MaskDecoder>> make_hull_mask_decoder(const DecoderContext& ctx) {
  return make_for(MaskScheme::kHull, ctx);
}
Result<std::unique_ptr<MaskDecoder>> make_analytic_mask_decoder(const DecoderContext& ctx) {
  return make_for(MaskScheme::kAnalytic, ctx);
}

}  // namespace cspz::detail
