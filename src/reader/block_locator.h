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

// Calls fn(block) for every block of the tiling that `box` touches, in ascending order, until
// fn returns an error. REQUIRES: box is non-empty and inside the grid.
template <typename Fn>
Status for_each_block_in_box(const BlockTiling& tiling, const IndexBox& box, Fn&& fn) {
  const IndexBox blocks = tiling.block_range(box);
  Coord at = blocks.lo;
  do {
    CSPZ_RETURN_IF_ERROR(fn(tiling.block_id(at)));
  } while (next_coord(tiling.rank(), blocks.lo, blocks.hi, at) >= 0);
  return Status::ok();
}

// Sets the voxels of `part` in a box's dense array (over box) to `value`.
template <typename T>
void fill_block_part(int rank, const IndexBox& part, const IndexBox& box, T value, T* out) {
  for_each_box_run(rank, part, part, box, [&](int64_t, int64_t dst, int64_t run, const Coord&) {
    std::fill(out + dst, out + dst + run, value);
  });
}

}  // namespace cspz::detail
