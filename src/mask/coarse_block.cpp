#include "mask/coarse_block.h"

namespace cspz::detail {

namespace {
int64_t voxels_of(int rank, const Coord& shape) {
  int64_t n = 1;
  for (int a = 0; a < rank; ++a) n *= shape[a];
  return n;
}

// Calls fn(fine_index, coarse_index) for every voxel of the block, in C order.
template <typename Fn>
void for_each_fine_voxel(int rank, const Coord& shape, int level, Fn&& fn) {
  const Coord cshape = coarse_shape(rank, shape, level);
  Coord c{};
  const int64_t n = voxels_of(rank, shape);
  for (int64_t f = 0; f < n; ++f) {
    int64_t coarse = 0;
    for (int a = 0; a < rank; ++a) coarse = coarse * cshape[a] + (c[a] >> level);
    fn(f, coarse);
    next_coord(rank, Coord{}, shape, c);
  }
}
}  // namespace

Coord coarse_shape(int rank, const Coord& shape, int level) {
  Coord out = shape;
  for (int a = 0; a < rank; ++a) out[a] = (shape[a] + (int64_t{1} << level) - 1) >> level;
  return out;
}

std::vector<uint8_t> coarsen_block(int rank, const Coord& shape, std::span<const uint8_t> voxels, int level) {
  std::vector<uint8_t> coarse(static_cast<size_t>(voxels_of(rank, coarse_shape(rank, shape, level))), 0);
  for_each_fine_voxel(rank, shape, level,
                      [&](int64_t f, int64_t c) { coarse[static_cast<size_t>(c)] |= voxels[static_cast<size_t>(f)]; });
  return coarse;
}

void expand_block(int rank, const Coord& shape, int level, std::span<const uint8_t> coarse, std::span<uint8_t> fine) {
  for_each_fine_voxel(rank, shape, level,
                      [&](int64_t f, int64_t c) { fine[static_cast<size_t>(f)] = coarse[static_cast<size_t>(c)]; });
}

int coarsest_level(int rank, const Coord& shape) {
  int level = 0;
  for (int a = 0; a < rank; ++a) {
    while ((int64_t{1} << level) < shape[a]) ++level;
  }
  return level;
}

}  // namespace cspz::detail
