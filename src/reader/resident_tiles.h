// A tiled mask held whole, once met: every coded tile that a query decodes is kept for good in its
// codec's compact form (its record, MaskTileAccess::write_record), so that later queries into its
// mixed cells read the record instead of decoding the tile again. The reader holds a mask this
// way when the records of the whole section (MaskTileAccess::records_bytes) fit the mask's share
// of its budget (section_caches.h); a planner's random queries then run at about the speed of a
// plain array once the tiles they meet are held.
//
// Memory, taken once at construction: the records' arena, records_bytes() long; one word per
// tile (1 + where its record starts, or 0 while it is not held); one staging record.
// Concurrency: a tile's word is written once, with release, after its record; record() loads it
// with acquire, so a reader that sees the word sees the record. hold() takes a mutex (once per
// tile over the reader's life).
#pragma once

#include <atomic>
#include <cstdint>
#include <memory_resource>
#include <mutex>
#include <span>
#include <vector>

#include "cspz/codec.h"
#include "cspz/status.h"

namespace cspz::detail {

class ResidentTiles {
 public:
  // What a ResidentTiles over these tiles takes from its memory resource; 0 when the codec has no
  // records or they would not fit the words' offsets.
  static size_t memory_bytes(const MaskTileAccess& tiles);

  // REQUIRES: memory_bytes(tiles) > 0; tiles outlives this.
  ResidentTiles(const MaskTileAccess& tiles, std::pmr::memory_resource* memory);
  ResidentTiles(const ResidentTiles&) = delete;
  ResidentTiles& operator=(const ResidentTiles&) = delete;

  // Tile's record, or nullptr while it is not held.
  const uint8_t* record(int64_t tile) const {
    const uint32_t at = where_[static_cast<size_t>(tile)].load(std::memory_order_acquire);
    return at == 0 ? nullptr : arena_.data() + (at - 1);
  }
  // Holds tile's record, written from its voxels as decode_tile_with wrote them, unless it is
  // held already. Corruption when the records outgrow records_bytes() (the section's counts of its
  // mixed cells and groups were false); the tile is then not held.
  Status hold(int64_t tile, std::span<const uint8_t> decoded);
  // The tiles held so far.
  int64_t held() const { return held_.load(std::memory_order_relaxed); }

 private:
  const MaskTileAccess& tiles_;
  std::pmr::vector<uint8_t> arena_;
  std::pmr::vector<std::atomic<uint32_t>> where_;
  std::pmr::vector<uint8_t> staging_;
  std::mutex mu_;
  size_t used_ = 0;  // guarded by mu_
  std::atomic<int64_t> held_{0};
};

}  // namespace cspz::detail
