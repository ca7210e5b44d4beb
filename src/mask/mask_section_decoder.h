// Reads one mask section of any scheme: the decoder the codec registry hands out for the mask
// codecs, also used by the encoders to measure what they wrote.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string_view>

#include <nlohmann/json.hpp>

#include "cspz/codec.h"
#include "cspz/grid.h"
#include "cspz/mask.h"
#include "cspz/status.h"

namespace cspz::detail {

// Safe to share between threads: decode_block keeps no state.
class MaskSectionDecoder : public MaskDecoder, public MaskBlockClassifier {
 public:
  // `grid` and `robot_json` are the file's (analytic rebuilds the robot from robot_json).
  // Corruption or unsupported when the metadata is malformed or from a newer codec.
  static Result<std::unique_ptr<MaskSectionDecoder>> make(const nlohmann::json& metadata, const BlockTiling& tiling,
                                                          const Grid& grid, std::string_view robot_json);
  // The same from the metadata's JSON text (EncodedMask::metadata).
  static Result<std::unique_ptr<MaskSectionDecoder>> from_text(std::string_view metadata, const BlockTiling& tiling,
                                                               const Grid& grid, std::string_view robot_json);

  const MaskBlockClassifier* classifier() const override { return this; }

  virtual MaskScheme scheme() const = 0;
  // The block's class without decoding it (analytic: always kMixed).
  Result<MaskBlockClass> block_class(int64_t block, std::span<const uint8_t> bytes) const override = 0;
  // Writes the block's voxels into `out` (C order over the block's shape, 1 = forbidden).
  // REQUIRES: out.size() >= tiling.block_voxels(block). Corruption when the bytes are bad.
  Status decode_block(int64_t block, std::span<const uint8_t> bytes, std::span<uint8_t> out) const override = 0;
};

}  // namespace cspz::detail
