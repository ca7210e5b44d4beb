// The input of the block decoder targets: a section's codec, described by container metadata
// (doc/format.md), and the bytes of one of its blocks:
//
//   u32 metadata_size | metadata (JSON text) | u32 block number | the block's bytes
//
// The block number is taken modulo the section's block count. tests/fuzz/make_corpus.py writes
// such inputs from the blocks of real files.
#pragma once

#include <cstdint>
#include <optional>
#include <span>

#include "cspz/codec.h"
#include "cspz/container.h"

namespace cspz::fuzz {

struct BlockInput {
  ContainerMetadata metadata;
  Section section;
  BlockTiling tiling;
  int64_t block = 0;
  std::span<const uint8_t> bytes;

  DecoderContext context() const { return {metadata, section, tiling, /*stores_blocks=*/true}; }
};

// Blocks of at most this many voxels are decoded (the format allows 2^31; a fuzzer's memory
// and time do not).
inline constexpr int64_t kMaxFuzzBlockVoxels = int64_t{1} << 18;

// The input of section s's target; nothing when it is too short, its metadata is refused
// (as a reader refuses it at open) or its blocks exceed kMaxFuzzBlockVoxels.
std::optional<BlockInput> parse_block_input(std::span<const uint8_t> data, Section s);

}  // namespace cspz::fuzz
