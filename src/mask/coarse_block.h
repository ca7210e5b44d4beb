// Coarsening of a block's mask for the conservative scheme: at level L a coarse voxel covers
// 2^L voxels along every axis (fewer at the block's upper faces) and is forbidden when any voxel
// it covers is forbidden, so expanding it back never calls a forbidden voxel free.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "cspz/grid.h"

namespace cspz::detail {

// ceil(shape / 2^level) on each of the first `rank` axes.
Coord coarse_shape(int rank, const Coord& shape, int level);

// The coarse block (C order over coarse_shape) of `voxels` (C order over `shape`).
std::vector<uint8_t> coarsen_block(int rank, const Coord& shape, std::span<const uint8_t> voxels, int level);

// Writes the fine block: each voxel takes its coarse voxel's value.
// REQUIRES: coarse holds coarse_shape(rank, shape, level) voxels, fine holds shape's.
void expand_block(int rank, const Coord& shape, int level, std::span<const uint8_t> coarse, std::span<uint8_t> fine);

// The level at which the coarse block is a single voxel.
int coarsest_level(int rank, const Coord& shape);

}  // namespace cspz::detail
