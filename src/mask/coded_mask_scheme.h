// The block-coded schemes, lossless and conservative (doc/mask.md, "Lossless" and "Conservative").
//
// Lossless block:      [class]                    class 0 all free, 1 all forbidden
//                      [2][range code]            mixed
// Conservative block:  [class]                    as above
//                      [2][level][range code]     mixed, coded at coarsening level `level`
// The range code is encode_mixed_block's output for the (coarse) block with the section's
// context model; its length is the rest of the block's bytes.
#pragma once

#include <memory>

#include "cspz/mask.h"
#include "mask/mask_section_decoder.h"

namespace cspz::detail {

// REQUIRES: options.scheme is kLossless or kConservative; tiling is over space.grid.
Result<EncodedMask> encode_coded_mask(const SampledSpace& space, const BlockTiling& tiling, const MaskOptions& options);

Result<std::unique_ptr<MaskSectionDecoder>> make_coded_mask_decoder(MaskScheme scheme, const nlohmann::json& metadata,
                                                                    const BlockTiling& tiling);

}  // namespace cspz::detail
