// The analytic scheme: the section stores no blocks; a block is decoded by asking the installed
// ForbiddenOracle (cspz/forbidden_oracle.h), rebuilt from the robot JSON in the file's metadata,
// about every voxel of the block. The robot models' oracle runs the same collision check as the
// sampler, so the answer is the sampled mask by construction.
#pragma once

#include <memory>
#include <string_view>

#include <nlohmann/json.hpp>

#include "mask/mask_section_decoder.h"

namespace cspz::detail {

// Invalid argument when the space carries no robot JSON or its robot does not match the grid;
// unsupported when no oracle factory is installed.
Result<EncodedMask> encode_analytic_mask(const Grid& grid, std::string_view robot_json, const BlockTiling& tiling);

Result<std::unique_ptr<MaskSectionDecoder>> make_analytic_mask_decoder(const nlohmann::json& metadata,
                                                                       const BlockTiling& tiling, const Grid& grid,
                                                                       std::string_view robot_json);

}  // namespace cspz::detail
