// Fuzz target: one block of a mask scheme (raw; lossless, tiled over cells v6 and v5, tiled v4
// and untiled v3; conservative; hull) decoded from (metadata, block bytes) (block_input.h), whole
// and, for a tiled scheme, tile by tile (every block of the section given the same bytes).
// Checks that a decode writes only 0 and 1, that a block's class agrees with its decode, that the
// tiles decode to the block, that a voxel known without a decode (voxel_class) is as decoded,
// and that a tile's record (v6) fits its bound and answers every voxel of its mixed cells as
// decoded.
#include <algorithm>
#include <vector>

#include "aligned_bytes.h"
#include "block_input.h"
#include "fuzz_check.h"

namespace {

// Sections of at most this many blocks are bound for tile access (each block a copy of the
// input's).
constexpr int64_t kMaxBoundBlocks = 64;

void check_class(const cspz::fuzz::BlockInput& in, const cspz::MaskDecoder& decoder, std::span<const uint8_t> mask) {
  if (decoder.classifier() == nullptr) return;
  const auto c = decoder.classifier()->block_class(in.block, in.bytes);
  if (!c) return;
  const bool all_free = std::all_of(mask.begin(), mask.end(), [](uint8_t v) { return v == 0; });
  const bool all_forbidden = std::all_of(mask.begin(), mask.end(), [](uint8_t v) { return v == 1; });
  if (*c == cspz::MaskBlockClass::kAllFree) CSPZ_FUZZ_CHECK(all_free);
  if (*c == cspz::MaskBlockClass::kAllForbidden) CSPZ_FUZZ_CHECK(all_forbidden);
}

// Every tile of the input's block decoded alone against the block's decode `mask`.
void check_tiles(const cspz::fuzz::BlockInput& in, cspz::MaskDecoder& decoder, std::span<const uint8_t> mask,
                 std::span<uint8_t> scratch) {
  cspz::MaskTileAccess* tiles = decoder.tile_access();
  if (tiles == nullptr || in.tiling.block_count() > kMaxBoundBlocks) return;
  const std::vector<std::span<const uint8_t>> blocks(static_cast<size_t>(in.tiling.block_count()), in.bytes);
  if (!tiles->bind(blocks, std::pmr::new_delete_resource())) return;
  const cspz::BlockTiling& t = tiles->tiles();
  const cspz::IndexBox box = in.tiling.block_box(in.block);
  const int rank = in.tiling.rank();
  std::vector<uint8_t> record(tiles->records_bytes() > 0 ? tiles->max_record_bytes() : 0);
  for (const int64_t tile : t.blocks_in_box(box)) {
    std::vector<uint8_t> out(static_cast<size_t>(t.block_voxels(tile)));
    const cspz::MaskBlockClass c = tiles->tile_class(tile);
    if (!tiles->decode_tile_with(tile, out, scratch)) continue;
    if (!record.empty()) CSPZ_FUZZ_CHECK(tiles->write_record(tile, out, record.data()) <= record.size());
    // The tile's voxels against the block's, in C order over the tile.
    const cspz::IndexBox tb = t.block_box(tile);
    cspz::Coord v = tb.lo;
    for (size_t i = 0; i < out.size(); ++i) {
      int64_t flat = 0;
      for (int a = 0; a < rank; ++a) flat = flat * (box.hi[a] - box.lo[a]) + (v[a] - box.lo[a]);
      CSPZ_FUZZ_CHECK(out[i] == mask[static_cast<size_t>(flat)]);
      if (c != cspz::MaskBlockClass::kMixed) CSPZ_FUZZ_CHECK(out[i] == (c == cspz::MaskBlockClass::kAllForbidden));
      const cspz::MaskBlockClass vc = tiles->voxel_class(v);
      if (vc != cspz::MaskBlockClass::kMixed) CSPZ_FUZZ_CHECK(out[i] == (vc == cspz::MaskBlockClass::kAllForbidden));
      if (vc == cspz::MaskBlockClass::kMixed && !record.empty())
        CSPZ_FUZZ_CHECK(tiles->record_forbidden(tile, record.data(), v) == (out[i] != 0));
      int a = rank - 1;
      while (a >= 0 && ++v[a] == tb.hi[a]) v[a] = tb.lo[a], --a;
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto in = cspz::fuzz::parse_block_input(std::span(data, size), cspz::Section::kMask);
  if (!in) return 0;
  auto decoder = cspz::make_mask_decoder(in->context());
  if (!decoder) return 0;
  const cspz::fuzz::AlignedBytes scratch((*decoder)->scratch_bytes());
  (*decoder)->prepare_scratch(scratch.span());
  std::vector<uint8_t> mask(static_cast<size_t>(in->tiling.block_voxels(in->block)));
  if (!(*decoder)->decode_block_with(in->block, in->bytes, mask, scratch.span())) return 0;
  CSPZ_FUZZ_CHECK(std::all_of(mask.begin(), mask.end(), [](uint8_t v) { return v <= 1; }));
  check_class(*in, **decoder, mask);
  check_tiles(*in, **decoder, mask, scratch.span());
  return 0;
}
