// The paper's mean fill, per connected forbidden region.
#include <cstddef>

#include "fill/fill_buffers.h"

namespace cspz::detail {

// Regions are connected through axis neighbours (2 * rank per voxel). Each region is found by
// a breadth-first search from its first voxel in C order; the free voxels it touches are its
// bounding voxels, each counted once per region (label[] holds the id of the last region that
// counted a free voxel, or that a forbidden voxel belongs to). Every region touches a free voxel
// because the block holds one and the block's voxels are connected.
void fill_mean(std::span<float> values, std::span<const uint8_t> forbidden, FillBuffers& buffers) {
  const BlockStencil& stencil = buffers.stencil;
  const size_t n = values.size();
  buffers.label.resize(n);
  buffers.queue.resize(n);
  std::fill(buffers.label.begin(), buffers.label.begin() + static_cast<ptrdiff_t>(n), -1);
  int32_t* label = buffers.label.data();
  int32_t* queue = buffers.queue.data();
  int32_t region = 0;
  for (size_t seed = 0; seed < n; ++seed) {
    if (!forbidden[seed] || label[seed] >= 0) continue;
    int64_t head = 0, tail = 0;
    queue[tail++] = static_cast<int32_t>(seed);
    label[seed] = region;
    double sum = 0.0;
    int64_t count = 0;
    while (head < tail) {
      const int32_t v = queue[head++];
      stencil.for_each_neighbour(v, [&](int64_t u) {
        if (label[u] == region) return;
        label[u] = region;
        if (forbidden[u]) {
          queue[tail++] = static_cast<int32_t>(u);
        } else {
          sum += values[u];
          ++count;
        }
      });
    }
    const float mean = static_cast<float>(sum / static_cast<double>(count));
    for (int64_t k = 0; k < tail; ++k) values[queue[k]] = mean;
    ++region;
  }
}

}  // namespace cspz::detail
