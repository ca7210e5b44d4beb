#include "experiments/restoration_error.h"

#include <algorithm>
#include <cmath>

namespace cspz::experiments {

void RestorationErrorSum::add(std::span<const float> raw, std::span<const uint8_t> forbidden,
                              std::span<const float> restored) {
  for (size_t i = 0; i < raw.size(); ++i) {
    if (forbidden[i] != 0) continue;
    const double d = static_cast<double>(restored[i]) - static_cast<double>(raw[i]);
    sum_sq_ += d * d;
    max_abs_ = std::max(max_abs_, std::abs(d));
    max_abs_raw_ = std::max(max_abs_raw_, std::abs(static_cast<double>(raw[i])));
    ++free_voxels_;
  }
}

RestorationError RestorationErrorSum::result() const {
  RestorationError e;
  e.free_voxels = free_voxels_;
  e.normalisation = max_abs_raw_;
  if (e.free_voxels > 0 && e.normalisation > 0.0) {
    e.normalised_mse = sum_sq_ / static_cast<double>(e.free_voxels) / (e.normalisation * e.normalisation);
    e.normalised_max_error = max_abs_ / e.normalisation;
  }
  return e;
}

RestorationError restoration_error(const SampledSpace& raw, std::span<const float> restored) {
  RestorationErrorSum sum;
  sum.add(raw.field, raw.forbidden, restored);
  return sum.result();
}

}  // namespace cspz::experiments
