#include "container/limits.h"

#include "cspz/limits.h"

namespace cspz::detail {

namespace {

std::string limit_text(const std::string& what, uint64_t value, const char* unit, uint64_t limit) {
  return what + " has " + std::to_string(value) + " " + unit + ", more than the " + std::to_string(limit) +
         " this cspz reads (doc/format.md, \"Limits\")";
}

}  // namespace

Status check_grid_limits(const Grid& grid) {
  if (grid.size() <= kMaxGridVoxels) return Status::ok();
  return Status::unsupported(limit_text("the grid", static_cast<uint64_t>(grid.size()), "voxels", kMaxGridVoxels));
}

Status check_tiling_limits(const BlockTiling& tiling, size_t decoded_bytes_per_voxel, const std::string& what) {
  if (tiling.block_count() > kMaxSectionBlocks) {
    return Status::unsupported(
        limit_text(what, static_cast<uint64_t>(tiling.block_count()), "blocks", kMaxSectionBlocks));
  }
  const int64_t voxels = tiling.max_block_voxels();
  if (voxels > kMaxBlockVoxels) {
    return Status::unsupported(
        limit_text(what + "'s largest block", static_cast<uint64_t>(voxels), "voxels", kMaxBlockVoxels));
  }
  const uint64_t bytes = static_cast<uint64_t>(voxels) * decoded_bytes_per_voxel;
  if (bytes > kMaxDecodedBlockBytes) {
    return Status::unsupported(limit_text(what + "'s largest block", bytes, "bytes decoded", kMaxDecodedBlockBytes));
  }
  return Status::ok();
}

}  // namespace cspz::detail
