#include "mask/cell_tile_coder.h"

#include <memory>
#include <optional>

#include "entropy/binary_range_coder.h"
#include "mask/mixed_block_coder.h"

namespace cspz::detail {

namespace {

// The calling thread's walk for `tmpl` over `tiles`: made again when either changes.
const CellTileWalk& thread_walk(const CellTiles& tiles, const MaskContextTemplate& tmpl) {
  struct Held {
    const CellTiles* tiles = nullptr;
    Coord tile_edge{}, cell_edge{};
    std::vector<MaskOffset> offsets;
    std::optional<CellTileWalk> walk;
  };
  thread_local Held held;
  if (!held.walk || held.tiles != &tiles || held.tile_edge != tiles.tile_edge() ||
      held.cell_edge != tiles.cells().edge() || held.offsets != tmpl.offsets) {
    held.walk.reset();
    held.walk.emplace(tiles, tmpl);
    held.tiles = &tiles;
    held.tile_edge = tiles.tile_edge();
    held.cell_edge = tiles.cells().edge();
    held.offsets = tmpl.offsets;
  }
  return *held.walk;
}

}  // namespace

void count_cell_tile_contexts(const MaskContextTemplate& tmpl, const CellTileSample& tile, std::span<uint64_t> counts) {
  std::vector<uint8_t> comb(tile.comb.begin(), tile.comb.end());
  const uint32_t primary_mask = static_cast<uint32_t>(tmpl.primary_contexts() - 1);
  thread_walk(*tile.tiles, tmpl).walk(comb.data(), tile.coded.data(), [&](uint32_t ctx, int64_t i) {
    const int bit = tile.comb[static_cast<size_t>(i)];
    ++counts[2 * (ctx & primary_mask) + static_cast<uint32_t>(bit)];
    return bit;
  });
}

void encode_cell_tile(const MaskContextTemplate& tmpl, const CellTileSample& tile, std::span<const uint16_t> primary_p0,
                      std::vector<uint8_t>* out) {
  MixedBlockPredictor& predictor = thread_mask_predictor(static_cast<int>(tmpl.offsets.size()));
  predictor.start_block(tmpl, primary_p0);
  std::vector<uint8_t> comb(tile.comb.begin(), tile.comb.end());
  const size_t start = out->size();
  BinaryRangeEncoder enc(out);
  thread_walk(*tile.tiles, tmpl).walk(comb.data(), tile.coded.data(), [&](uint32_t ctx, int64_t i) {
    const int bit = tile.comb[static_cast<size_t>(i)];
    enc.encode_with_p0(predictor.p0(ctx), bit);
    predictor.update(bit);
    return bit;
  });
  enc.finish();
  trim_mask_code(out, start);
}

Status decode_cell_tile(const CellTileWalk& walk, const MaskContextTemplate& tmpl, std::span<const uint8_t> bytes,
                        std::span<const uint16_t> primary_p0, uint8_t* comb, const uint8_t* coded,
                        MixedBlockPredictor* predictor) {
  predictor->start_block(tmpl, primary_p0);
  BinaryRangeDecoder dec(bytes);
  walk.walk(
      comb, coded, [&](uint32_t ctx, int64_t) __attribute__((always_inline)) {
        const int bit = dec.decode_with_p0(predictor->p0(ctx));
        predictor->update(bit);
        return bit;
      });
  if (dec.overrun()) return Status::corruption("mask tile code ends before the tile");
  return Status::ok();
}

}  // namespace cspz::detail
