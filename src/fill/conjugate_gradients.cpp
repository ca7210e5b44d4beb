#include "fill/conjugate_gradients.h"

#include <algorithm>

namespace cspz::detail {

bool solve_limits(std::span<const float> values, std::span<const uint8_t> forbidden, const BlockStencil& stencil,
                  int iterations_per_edge, SolveLimits* limits) {
  double lo = INFINITY, hi = -INFINITY;
  for (size_t i = 0; i < values.size(); ++i) {
    if (forbidden[i]) continue;
    lo = std::min(lo, static_cast<double>(values[i]));
    hi = std::max(hi, static_cast<double>(values[i]));
  }
  limits->range = hi - lo;
  if (!(limits->range <= 1e30)) return false;
  limits->stop = kFillTolerance * limits->range;
  int64_t edge_sum = 0;
  for (int a = 0; a < stencil.rank(); ++a) edge_sum += stencil.extent(a);
  limits->max_iterations = iterations_per_edge * edge_sum;
  return true;
}

}  // namespace cspz::detail
