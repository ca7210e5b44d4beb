// A whole .cspz map file: the field through the block DCT codec (compressor.h), the mask through
// a mask scheme (mask.h), and the metadata that names both (doc/format.md). Made from a space in
// memory, or from a stream of blocks (the field through StreamingFieldCompressor, then
// commit_streamed_map), so that a 7-joint space never has to sit in memory whole. `cspz
// compress` and the paper experiment both write this way.
#pragma once

#include <cstdint>

#include "cspz/compressor.h"
#include "cspz/container.h"
#include "cspz/field.h"
#include "cspz/mask.h"
#include "cspz/status.h"

namespace cspz {

// What went into a map file.
struct MapSummary {
  CompressResult field;  // the field's tiling, codec parameters and measured errors
  MaskScheme mask_scheme = MaskScheme::kLossless;
  std::string mask_codec;        // the mask section's codec name
  int64_t mask_bytes = 0;        // the mask section's blocks (0 for analytic)
  MaskErrors mask_errors;        // measured by the mask encoder (zero for lossless and analytic)
  int64_t forbidden_voxels = 0;  // in the true mask
};

// Compresses `space` (validated) into `writer` and commits the file.
Result<MapSummary> write_map(const SampledSpace& space, const CompressOptions& field, const MaskOptions& mask,
                             ContainerWriter& writer);
// The same with the mask already encoded (encode_mask(space, ...)), for one space written at
// several rates. REQUIRES: mask encodes space.forbidden.
Result<MapSummary> write_map(const SampledSpace& space, const CompressOptions& field, const EncodedMask& mask,
                             ContainerWriter& writer);

// Commits a file whose field blocks a StreamingFieldCompressor already wrote to `writer` (its
// result is `field`), with the mask `mask`, of a space with `forbidden_voxels` forbidden
// voxels. write_sampled_map (cspz/sampler.h) streams a robot's space this way.
Result<MapSummary> commit_streamed_map(const Grid& grid, const FieldInfo& info, const std::string& robot_json,
                                       CompressResult field, const EncodedMask& mask, int64_t forbidden_voxels,
                                       ContainerWriter& writer);

}  // namespace cspz
