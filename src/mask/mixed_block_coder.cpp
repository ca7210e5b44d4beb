#include "mask/mixed_block_coder.h"

#include <optional>
#include <vector>

#include "entropy/binary_range_coder.h"

namespace cspz::detail {

namespace {

int64_t voxel_count(int rank, const Coord& shape) {
  int64_t n = 1;
  for (int a = 0; a < rank; ++a) n *= shape[a];
  return n;
}

int offsets_of(const MaskContextTemplate& tmpl) { return static_cast<int>(tmpl.offsets.size()); }

// Walks the block with what its place tells of its surroundings (a version-4 tile), or alone.
template <typename NextBit>
void walk(const MaskContextTemplate& tmpl, const Coord& shape, uint8_t* voxels, NextBit&& next_bit,
          const TilePlace* place) {
  if (place != nullptr) {
    walk_mixed_block(tmpl, shape, voxels, next_bit, NeighbourTiles(*place));
  } else {
    walk_mixed_block(tmpl, shape, voxels, next_bit);
  }
}

}  // namespace

MixedBlockPredictor& thread_mask_predictor(int offsets) {
  struct Held {
    int offsets = -1;
    std::vector<uint8_t> tables;
    std::optional<MixedBlockPredictor> predictor;
  };
  thread_local Held held;
  if (held.offsets < offsets) {
    held.predictor.reset();
    held.tables.assign(MixedBlockPredictor::table_bytes(offsets), 0);
    held.predictor.emplace(held.tables);
    held.offsets = offsets;
  }
  return *held.predictor;
}

void trim_mask_code(std::vector<uint8_t>* out, size_t start) {
  for (int k = 0; k < 4 && out->size() > start && out->back() == 0; ++k) out->pop_back();
}

void count_mixed_block_contexts(const MaskContextTemplate& tmpl, const Coord& shape, std::span<const uint8_t> voxels,
                                std::span<uint64_t> counts) {
  std::vector<uint8_t> scratch(voxels.begin(), voxels.end());
  const uint32_t primary_mask = static_cast<uint32_t>(tmpl.primary_contexts() - 1);
  walk_mixed_block(tmpl, shape, scratch.data(), [&](uint32_t ctx, int64_t i) {
    const int bit = voxels[static_cast<size_t>(i)];
    ++counts[2 * (ctx & primary_mask) + static_cast<uint32_t>(bit)];
    return bit;
  });
}

void encode_mixed_block(const MaskContextTemplate& tmpl, const Coord& shape, std::span<const uint8_t> voxels,
                        std::span<const uint16_t> primary_p0, std::vector<uint8_t>* out) {
  MixedBlockPredictor& predictor = thread_mask_predictor(offsets_of(tmpl));
  predictor.start_block(tmpl, primary_p0);
  std::vector<uint8_t> scratch(voxels.begin(), voxels.end());
  const size_t start = out->size();
  BinaryRangeEncoder enc(out);
  walk_mixed_block(tmpl, shape, scratch.data(), [&](uint32_t ctx, int64_t i) {
    const int bit = voxels[static_cast<size_t>(i)];
    enc.encode_with_p0(predictor.p0(ctx), bit);
    predictor.update(bit);
    return bit;
  });
  enc.finish();
  trim_mask_code(out, start);
}

Status decode_mixed_block(const MaskContextTemplate& tmpl, const Coord& shape, std::span<const uint8_t> bytes,
                          std::span<const uint16_t> primary_p0, std::span<uint8_t> out, const TilePlace* place) {
  return decode_mixed_block(tmpl, shape, bytes, primary_p0, out, &thread_mask_predictor(offsets_of(tmpl)), place);
}

Status decode_mixed_block(const MaskContextTemplate& tmpl, const Coord& shape, std::span<const uint8_t> bytes,
                          std::span<const uint16_t> primary_p0, std::span<uint8_t> out, MixedBlockPredictor* model,
                          const TilePlace* place) {
  if (static_cast<int64_t>(out.size()) < voxel_count(tmpl.rank, shape)) {
    return Status::invalid_argument("mask block output holds fewer voxels than the block");
  }
  MixedBlockPredictor& predictor = *model;
  predictor.start_block(tmpl, primary_p0);
  BinaryRangeDecoder dec(bytes);
  walk(
      tmpl, shape, out.data(),
      [&](uint32_t ctx, int64_t) __attribute__((always_inline)) {
        const int bit = dec.decode_with_p0(predictor.p0(ctx));
        predictor.update(bit);
        return bit;
      },
      place);
  if (dec.overrun()) return Status::corruption("mask block code ends before the block");
  return Status::ok();
}

}  // namespace cspz::detail
