// Codecs give the container's blocks meaning. A decoder is made from its section's metadata and
// tiling by a registry keyed by codec id (checked against the codec name); each codec adds one
// line to src/container/codec_registry.cpp.
//
// A block's voxels are in block-local C order: tiling.block_shape(block) elements.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string_view>

#include "cspz/container.h"
#include "cspz/grid.h"
#include "cspz/status.h"

namespace cspz {

class FieldDecoder {
 public:
  virtual ~FieldDecoder() = default;
  // Decodes block `block` from its stored bytes (empty when the section stores no block) into
  // `out`. REQUIRES: out.size() == tiling.block_voxels(block). Safe to call from many threads.
  virtual Status decode_block(int64_t block, std::span<const uint8_t> bytes, std::span<float> out) const = 0;
};

class MaskDecoder {
 public:
  virtual ~MaskDecoder() = default;
  // As FieldDecoder::decode_block; writes 1 for a forbidden voxel, 0 for a free one.
  virtual Status decode_block(int64_t block, std::span<const uint8_t> bytes, std::span<uint8_t> out) const = 0;
};

// What a decoder factory learns about its section.
struct DecoderContext {
  const ContainerMetadata& metadata;  // the whole metadata (grid, the section's params)
  Section section;
  const BlockTiling& tiling;
  bool stores_blocks;  // false when the section holds no block
};

// A decoder for the section's codec. kUnsupported for a codec id this build does not know;
// kCorruption when the metadata's codec name disagrees with the id, or the codec rejects its
// parameters or the section's shape.
Result<std::unique_ptr<FieldDecoder>> make_field_decoder(const DecoderContext& ctx);
Result<std::unique_ptr<MaskDecoder>> make_mask_decoder(const DecoderContext& ctx);
// The decoders for an open container's sections.
Result<std::unique_ptr<FieldDecoder>> make_field_decoder(const ContainerReader& reader);
Result<std::unique_ptr<MaskDecoder>> make_mask_decoder(const ContainerReader& reader);

// The registered id of a codec name in a section; kNotFound when there is none.
Result<uint32_t> codec_id_of(Section section, std::string_view name);

}  // namespace cspz
