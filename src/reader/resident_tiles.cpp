#include "reader/resident_tiles.h"

#include <cstring>
#include <limits>
#include <string>

namespace cspz::detail {

size_t ResidentTiles::memory_bytes(const MaskTileAccess& tiles) {
  const size_t arena = tiles.records_bytes();
  if (arena == 0 || arena >= std::numeric_limits<uint32_t>::max()) return 0;
  constexpr size_t kAlignSlack = 3 * alignof(std::max_align_t);
  return arena + static_cast<size_t>(tiles.tiles().block_count()) * sizeof(std::atomic<uint32_t>) +
         tiles.max_record_bytes() + kAlignSlack;
}

ResidentTiles::ResidentTiles(const MaskTileAccess& tiles, std::pmr::memory_resource* memory)
    : tiles_(tiles),
      arena_(tiles.records_bytes(), memory),
      where_(static_cast<size_t>(tiles.tiles().block_count()), memory),
      staging_(tiles.max_record_bytes(), memory) {
  for (auto& w : where_) w.store(0, std::memory_order_relaxed);
}

Status ResidentTiles::hold(int64_t tile, std::span<const uint8_t> decoded) {
  const std::lock_guard<std::mutex> lock(mu_);
  auto& where = where_[static_cast<size_t>(tile)];
  if (where.load(std::memory_order_relaxed) != 0) return Status::ok();
  const size_t n = tiles_.write_record(tile, decoded, staging_.data());
  if (n > arena_.size() - used_) {
    return Status::corruption("mask tile " + std::to_string(tile) + ": the decoded tiles take more than the " +
                              std::to_string(arena_.size()) + " bytes that the mask's counts of mixed cells give");
  }
  std::memcpy(arena_.data() + used_, staging_.data(), n);
  where.store(static_cast<uint32_t>(used_ + 1), std::memory_order_release);
  used_ += n;
  held_.fetch_add(1, std::memory_order_relaxed);
  return Status::ok();
}

}  // namespace cspz::detail
