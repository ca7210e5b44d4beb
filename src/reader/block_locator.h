// Where a voxel sits in a tiling: its block and its offset inside that block's decoded array
// (block-local C order over the block's true shape).
#pragma once

#include <algorithm>
#include <cstdint>

#include "cspz/grid.h"

namespace cspz::detail {

struct BlockSpot {
  int64_t block;
  int64_t offset;
};

// REQUIRES: the voxel lies inside the tiling's grid.
inline BlockSpot locate_voxel(const BlockTiling& tiling, const Coord& voxel) {
  const int rank = tiling.rank();
  const Coord& edge = tiling.edge();
  const Coord& blocks = tiling.blocks_per_axis();
  const Coord& grid = tiling.grid_shape();
  int64_t block = 0, offset = 0;
  for (int a = 0; a < rank; ++a) {
    const int64_t b = voxel[a] / edge[a];
    const int64_t origin = b * edge[a];
    const int64_t extent = grid[a] - origin < edge[a] ? grid[a] - origin : edge[a];
    block = block * blocks[a] + b;
    offset = offset * extent + (voxel[a] - origin);
  }
  return {block, offset};
}

// Calls fn(block) for every block of the tiling that `box` touches, in ascending order.
// REQUIRES: box is non-empty and inside the grid.
template <typename Fn>
Status for_each_block_in_box(const BlockTiling& tiling, const IndexBox& box, Fn&& fn) {
  const int rank = tiling.rank();
  Coord lo{}, hi{}, at{};
  for (int a = 0; a < rank; ++a) {
    lo[a] = box.lo[a] / tiling.edge()[a];
    hi[a] = (box.hi[a] - 1) / tiling.edge()[a] + 1;
  }
  at = lo;
  for (;;) {
    CSPZ_RETURN_IF_ERROR(fn(tiling.block_id(at)));
    int a = rank - 1;
    for (; a >= 0; --a) {
      if (++at[a] < hi[a]) break;
      at[a] = lo[a];
    }
    if (a < 0) return Status::ok();
  }
}

// Calls fn(src, dst, run, at) for every run of `part` along the last axis, where src is the run's
// offset in a block's dense array (over block_box), dst its offset in a box's dense array (over
// box), and `at` the grid coordinates of its first voxel. REQUIRES: part lies inside both and is
// non-empty.
template <typename Fn>
void for_each_part_run(int rank, const IndexBox& part, const IndexBox& block_box, const IndexBox& box, Fn&& fn) {
  Coord block_strides{}, box_strides{};
  int64_t sb = 1, sx = 1;
  for (int a = rank - 1; a >= 0; --a) {
    block_strides[a] = sb;
    box_strides[a] = sx;
    sb *= block_box.hi[a] - block_box.lo[a];
    sx *= box.hi[a] - box.lo[a];
  }
  const int last = rank - 1;
  const int64_t run = part.hi[last] - part.lo[last];
  Coord at = part.lo;
  for (;;) {
    int64_t src = 0, dst = 0;
    for (int a = 0; a < rank; ++a) {
      src += (at[a] - block_box.lo[a]) * block_strides[a];
      dst += (at[a] - box.lo[a]) * box_strides[a];
    }
    fn(src, dst, run, at);
    int a = last - 1;
    for (; a >= 0; --a) {
      if (++at[a] < part.hi[a]) break;
      at[a] = part.lo[a];
    }
    if (a < 0) return;
  }
}

// Copies the voxels of `part` from a block's dense array (over block_box) into a box's dense
// array (over box). REQUIRES: part lies inside both and is non-empty.
template <typename T>
void copy_block_part(int rank, const IndexBox& part, const IndexBox& block_box, const T* block, const IndexBox& box,
                     T* out) {
  for_each_part_run(rank, part, block_box, box, [&](int64_t src, int64_t dst, int64_t run, const Coord&) {
    std::copy(block + src, block + src + run, out + dst);
  });
}

// Sets the voxels of `part` in a box's dense array (over box) to `value`.
template <typename T>
void fill_block_part(int rank, const IndexBox& part, const IndexBox& box, T value, T* out) {
  for_each_part_run(rank, part, part, box, [&](int64_t, int64_t dst, int64_t run, const Coord&) {
    std::fill(out + dst, out + dst + run, value);
  });
}

}  // namespace cspz::detail
