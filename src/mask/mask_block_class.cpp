#include "mask/mask_block_class.h"

#include <algorithm>
#include <string>

namespace cspz::detail {

MaskBlockClass mask_voxels_class(std::span<const uint8_t> voxels) {
  const auto forbidden = std::count(voxels.begin(), voxels.end(), uint8_t{1});
  if (forbidden == 0) return MaskBlockClass::kAllFree;
  if (forbidden == static_cast<long>(voxels.size())) return MaskBlockClass::kAllForbidden;
  return MaskBlockClass::kMixed;
}

Result<MaskBlockClass> read_mask_block_class(int64_t block, int64_t blocks, std::span<const uint8_t> bytes) {
  if (block < 0 || block >= blocks)
    return Status::invalid_argument("mask block " + std::to_string(block) + " does not exist");
  if (bytes.empty() || bytes[0] > 2)
    return Status::corruption("mask block " + std::to_string(block) + " has no valid class byte");
  return static_cast<MaskBlockClass>(bytes[0]);
}

}  // namespace cspz::detail
