#include "mask/mixed_block_context.h"

#include <algorithm>
#include <string>

namespace cspz::detail {

bool mask_offset_is_causal(const MaskOffset& o, int rank) {
  for (int a = 0; a < rank; ++a) {
    if (o[a] != 0) return o[a] < 0;
  }
  return false;
}

Status MaskContextTemplate::validate() const {
  if (rank < 1 || rank > kMaxRank)
    return Status::invalid_argument("mask context template rank " + std::to_string(rank) + " is outside 1..8");
  if (offsets.size() > static_cast<size_t>(kMaskTemplateMax)) {
    return Status::invalid_argument("mask context template has " + std::to_string(offsets.size()) +
                                    " offsets, more than " + std::to_string(kMaskTemplateMax));
  }
  if (primary < 0 || primary > kMaskPrimaryMax || primary > static_cast<int>(offsets.size())) {
    return Status::invalid_argument("mask context template's primary part of " + std::to_string(primary) +
                                    " offsets is outside 0..min(12, " + std::to_string(offsets.size()) + ")");
  }
  for (size_t k = 0; k < offsets.size(); ++k) {
    const MaskOffset& o = offsets[k];
    const std::string where = "mask context offset " + std::to_string(k);
    for (int a = 0; a < kMaxRank; ++a) {
      if (a >= rank && o[a] != 0) return Status::invalid_argument(where + " is non-zero past the rank");
      if (o[a] < -kMaskOffsetReach || o[a] > kMaskOffsetReach)
        return Status::invalid_argument(where + " reaches beyond 2 voxels");
    }
    if (!mask_offset_is_causal(o, rank)) return Status::invalid_argument(where + " does not precede the voxel");
    if (std::find(offsets.begin(), offsets.begin() + static_cast<long>(k), o) !=
        offsets.begin() + static_cast<long>(k)) {
      return Status::invalid_argument(where + " repeats an earlier offset");
    }
  }
  return Status::ok();
}

}  // namespace cspz::detail

namespace cspz::detail {

int64_t mask_neighbour_delta(const MaskOffset& o, const Coord& c, const Coord& shape, int rank) {
  int64_t delta = 0, stride = 1;
  int order = 0;  // sign of the first axis where the clamped neighbour differs from c
  for (int a = rank - 1; a >= 0; --a) {
    const int64_t v = std::clamp<int64_t>(c[a] + o[a], 0, shape[a] - 1);
    delta += (v - c[a]) * stride;
    stride *= shape[a];
    if (v != c[a]) order = v < c[a] ? -1 : 1;
  }
  return order < 0 ? delta : 0;
}

}  // namespace cspz::detail
