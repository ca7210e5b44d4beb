#include "block_input.h"

#include <string_view>

#include "container/limits.h"

namespace cspz::fuzz {

namespace {

uint32_t le32(std::span<const uint8_t> b) {
  return static_cast<uint32_t>(b[0]) | static_cast<uint32_t>(b[1]) << 8 | static_cast<uint32_t>(b[2]) << 16 |
         static_cast<uint32_t>(b[3]) << 24;
}

}  // namespace

std::optional<BlockInput> parse_block_input(std::span<const uint8_t> data, Section s) {
  if (data.size() < 8) return std::nullopt;
  const uint32_t meta_size = le32(data);
  if (meta_size > data.size() - 8) return std::nullopt;
  const std::string_view text(reinterpret_cast<const char*>(data.data() + 4), meta_size);
  auto metadata = ContainerMetadata::from_json(text);
  if (!metadata || !detail::check_grid_limits(metadata->grid)) return std::nullopt;
  auto tiling = metadata->tiling(s);
  if (!tiling || !detail::check_tiling_limits(*tiling, detail::decoded_voxel_bytes(s), section_name(s)) ||
      tiling->max_block_voxels() > kMaxFuzzBlockVoxels) {
    return std::nullopt;
  }
  const int64_t block = le32(data.subspan(4 + meta_size)) % tiling->block_count();
  return BlockInput{std::move(*metadata), s, *tiling, block, data.subspan(8 + meta_size)};
}

}  // namespace cspz::fuzz
