#include <algorithm>

#include "cspz/sampler.h"

namespace cspz {

BlockTiling sampling_tiling(const Grid& grid, int64_t target_voxels) {
  std::vector<int64_t> edge(static_cast<size_t>(grid.rank()), 1);
  int64_t voxels = 1;
  for (int a = grid.rank() - 1; a >= 0; --a) {
    const int64_t samples = grid.axis(a).samples;
    if (voxels * samples <= target_voxels) {
      edge[a] = samples;
      voxels *= samples;
      continue;
    }
    edge[a] = std::clamp<int64_t>(target_voxels / voxels, 1, samples);
    break;
  }
  // Every edge lies in [1, samples], which is all BlockTiling::make asks.
  return BlockTiling::make(grid, edge).value();
}

}  // namespace cspz
