// The analytic scheme: the section stores no blocks; a block is decoded by evaluating the
// file's robot model (rebuilt from the robot JSON in the file's metadata) at every voxel of the
// block, through the same ConfigEvaluator::evaluate_box the sampler uses, so the answer is
// the sampled mask by construction.
#pragma once

#include <memory>
#include <string_view>

#include "cspz/mask.h"

namespace cspz::detail {

// Invalid argument when the space carries no robot JSON or its robot does not match the grid.
Result<EncodedMask> encode_analytic_mask(const Grid& grid, std::string_view robot_json, const BlockTiling& tiling);

Result<std::unique_ptr<MaskSectionDecoder>> make_analytic_mask_decoder(const nlohmann::json& metadata, const BlockTiling& tiling,
                                                                       const Grid& grid, std::string_view robot_json);

}  // namespace cspz::detail
