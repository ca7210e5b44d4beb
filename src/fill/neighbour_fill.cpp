// The paper's neighbour fill, as Jacobi-style passes computed by one breadth-first search.
#include <cstddef>

#include "fill/fill_buffers.h"

namespace cspz::detail {

// The rule: pass p (p = 1, 2, ...) gives every forbidden voxel that has no value yet, but has
// an axis neighbour valued before pass p, the mean of those neighbours; values given in pass p
// are not seen until pass p + 1, so the result does not depend on the scan order. A voxel is
// valued in pass p exactly when its axis distance to the free set is p, and its neighbours
// valued before pass p are then exactly those at distance p - 1. A breadth-first search from the
// free set visits voxels by increasing distance, so valuing each voxel as it leaves the queue
// from its neighbours with label p - 1 follows the rule. label[] holds the distance (0 for free
// voxels, -1 for not yet reached).
int64_t fill_neighbour(std::span<float> values, std::span<const uint8_t> forbidden, FillBuffers& buffers) {
  const BlockStencil& stencil = buffers.stencil;
  const size_t n = values.size();
  buffers.label.resize(n);
  buffers.queue.resize(n);
  int32_t* label = buffers.label.data();
  int32_t* queue = buffers.queue.data();
  for (size_t i = 0; i < n; ++i) label[i] = forbidden[i] ? -1 : 0;
  int64_t tail = 0;
  for (size_t i = 0; i < n; ++i) {
    if (!forbidden[i]) continue;
    bool touches_free = false;
    stencil.for_each_neighbour(static_cast<int64_t>(i), [&](int64_t u) { touches_free |= label[u] == 0; });
    if (touches_free) {
      label[i] = 1;
      queue[tail++] = static_cast<int32_t>(i);
    }
  }
  for (int64_t head = 0; head < tail; ++head) {
    const int32_t v = queue[head];
    const int32_t before = label[v] - 1;
    double sum = 0.0;
    int count = 0;
    stencil.for_each_neighbour(v, [&](int64_t u) {
      if (label[u] == before) {
        sum += values[u];
        ++count;
      } else if (label[u] < 0) {
        label[u] = before + 2;
        queue[tail++] = static_cast<int32_t>(u);
      }
    });
    values[v] = static_cast<float>(sum / count);
  }
  return tail;
}

}  // namespace cspz::detail
