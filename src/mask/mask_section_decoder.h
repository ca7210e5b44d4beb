// Reads one mask section of any scheme: the decoder the codec registry hands out for the mask
// codecs, also used by the encoders to measure what they wrote.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string_view>

#include <nlohmann/json.hpp>

#include "container/json_fields.h"
#include "cspz/codec.h"
#include "cspz/grid.h"
#include "cspz/mask.h"
#include "cspz/status.h"

namespace cspz::detail {

// Where the mask section's params sit in a file's metadata, as errors name their keys.
inline constexpr const char* kMaskParamsPath = "sections.mask.params";

// The params' codec_version, checked against the one version a scheme's decoder reads:
// unsupported when it differs ("<scheme> mask codec version V is not supported (this build reads
// R[; compress the space again])", the advice for versions older than `reads`), corruption when
// it is missing. `reads_text` is how the message names what this build reads.
Status check_mask_codec_version(JsonFields& fields, std::string_view scheme, int64_t reads,
                                std::string_view reads_text);
// The params' rank: corruption unless it is the tiling's.
Status check_mask_rank(JsonFields& fields, int rank);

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
