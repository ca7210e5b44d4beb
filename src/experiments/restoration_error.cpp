#include "experiments/restoration_error.h"

#include <algorithm>
#include <cmath>

namespace cspz::detail {

RestorationError restoration_error(const SampledSpace& raw, std::span<const float> restored) {
  RestorationError e;
  e.normalisation = raw.max_abs_free();
  double sum_sq = 0.0;
  double max_abs = 0.0;
  for (size_t i = 0; i < raw.field.size(); ++i) {
    if (raw.forbidden[i] != 0) continue;
    const double d = static_cast<double>(restored[i]) - static_cast<double>(raw.field[i]);
    sum_sq += d * d;
    max_abs = std::max(max_abs, std::abs(d));
    ++e.free_voxels;
  }
  if (e.free_voxels > 0 && e.normalisation > 0.0) {
    e.normalised_mse = sum_sq / static_cast<double>(e.free_voxels) / (e.normalisation * e.normalisation);
    e.normalised_max_error = max_abs / e.normalisation;
  }
  return e;
}

}  // namespace cspz::detail
