// The axis neighbours of the voxels of one block: which of the 2 * rank neighbours lie inside
// the block, and their offsets in the block's dense C-order array.
#pragma once

#include <cstdint>
#include <type_traits>
#include <vector>

#include "cspz/grid.h"

namespace cspz::detail {

// Bit 2a of a neighbour mask: the voxel has a neighbour at -1 along axis a; bit 2a + 1: at +1.
using NeighbourMask = uint16_t;
static_assert(sizeof(NeighbourMask) * 8 >= 2 * kMaxRank);

class BlockStencil {
 public:
  // Recomputes the masks only when rank or shape differ from the last call.
  // REQUIRES: 1 <= rank <= kMaxRank, shape[a] >= 1 for a < rank.
  void reset(int rank, const Coord& shape);

  int rank() const { return rank_; }
  int64_t voxels() const { return voxels_; }
  int64_t extent(int axis) const { return shape_[axis]; }
  int64_t stride(int axis) const { return strides_[axis]; }
  NeighbourMask mask(int64_t voxel) const { return masks_[voxel]; }
  // The number of in-block axis neighbours of `voxel` (the bits set in its mask).
  int degree(int64_t voxel) const { return degrees_[voxel]; }

  // The sum of x over the 2 * rank axis neighbours of `voxel`, where a neighbour beyond a block
  // face is the mirror image of `voxel` across it (x[voxel] itself). So the Laplacian with
  // reflective faces is mirrored_neighbour_sum(x, v) - 2 * rank * x[v]. Branch-free: faces
  // are common in small blocks. R, when not 0, is rank() known at compile time.
  template <int R = 0, typename T>
  double mirrored_neighbour_sum(const T* x, int64_t voxel) const {
    const uint32_t m = masks_[voxel];
    const int rank = R > 0 ? R : rank_;
    double sum = 0.0;
#pragma GCC unroll 8
    for (int a = 0; a < rank; ++a) {
      const int64_t down = strides_[a] & -static_cast<int64_t>((m >> (2 * a)) & 1u);
      const int64_t up = strides_[a] & -static_cast<int64_t>((m >> (2 * a + 1)) & 1u);
      sum += static_cast<double>(x[voxel - down]) + static_cast<double>(x[voxel + up]);
    }
    return sum;
  }
  // The Laplacian with reflective faces at `voxel`.
  template <int R = 0, typename T>
  double laplacian(const T* x, int64_t voxel) const {
    return mirrored_neighbour_sum<R>(x, voxel) - 2.0 * (R > 0 ? R : rank_) * static_cast<double>(x[voxel]);
  }

  // Calls fn(neighbour) for each axis neighbour of `voxel` inside the block, in a fixed order:
  // axis 0 first, on each axis the lower neighbour before the upper.
  template <typename Fn>
  void for_each_neighbour(int64_t voxel, Fn&& fn) const {
    const NeighbourMask m = masks_[voxel];
    for (int a = 0; a < rank_; ++a) {
      if (m & (1u << (2 * a))) fn(voxel - strides_[a]);
      if (m & (2u << (2 * a))) fn(voxel + strides_[a]);
    }
  }

 private:
  int rank_ = 0;
  Coord shape_{};
  Coord strides_{};
  int64_t voxels_ = 0;
  std::vector<NeighbourMask> masks_;
  std::vector<uint8_t> degrees_;
};

// Calls fn(std::integral_constant<int, rank>{}), so that fn can hand the rank to the stencil's
// templates as a compile-time constant (the loops over axes unroll).
// REQUIRES: 1 <= rank <= kMaxRank.
template <typename Fn>
decltype(auto) with_static_rank(int rank, Fn&& fn) {
  static_assert(kMaxRank == 8);
  switch (rank) {
    case 1:
      return fn(std::integral_constant<int, 1>{});
    case 2:
      return fn(std::integral_constant<int, 2>{});
    case 3:
      return fn(std::integral_constant<int, 3>{});
    case 4:
      return fn(std::integral_constant<int, 4>{});
    case 5:
      return fn(std::integral_constant<int, 5>{});
    case 6:
      return fn(std::integral_constant<int, 6>{});
    case 7:
      return fn(std::integral_constant<int, 7>{});
    default:
      return fn(std::integral_constant<int, 8>{});
  }
}

}  // namespace cspz::detail
