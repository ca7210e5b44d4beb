// The paper's hull scheme (doc/mask.md, "Hull"): the forbidden region is approximated by the
// union of a few convex hulls of randomly drawn forbidden voxels (in voxel-index coordinates),
// refined by a genetic algorithm. The section metadata holds each hull's vertices; the decoder
// rebuilds the hulls with qhull. A block's bytes are its class byte only (computed from the
// hulls at encode time, so uniform blocks answer without evaluation); a mixed block is decoded
// by testing every voxel against the hulls. Errs both ways.
#pragma once

#include <memory>

#include "cspz/mask.h"
#include "mask/mask_section_decoder.h"

namespace cspz::detail {

Result<EncodedMask> encode_hull_mask(const SampledSpace& space, const BlockTiling& tiling,
                                     const MaskHullOptions& options);

Result<std::unique_ptr<MaskSectionDecoder>> make_hull_mask_decoder(const nlohmann::json& metadata,
                                                                   const BlockTiling& tiling);

}  // namespace cspz::detail
