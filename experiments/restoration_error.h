// How far restored data lies from the raw data, on free voxels only (doc/design.md, "Error
// figures"): errors are divided by max |raw| over the free voxels.
#pragma once

#include <cstdint>
#include <span>

#include "cspz/field.h"

namespace cspz::experiments {

struct RestorationError {
  int64_t free_voxels = 0;
  double normalisation = 0.0;  // max |raw| over free voxels
  // mean over free voxels of (restored - raw)^2 / normalisation^2 (0 when no voxel is free or
  // the free field is 0 everywhere)
  double normalised_mse = 0.0;
  double normalised_max_error = 0.0;  // max over free voxels of |restored - raw| / normalisation
};

// The same figures summed over parts of a space handed over one by one (a space streamed block
// by block: the normalisation is only known at the end).
class RestorationErrorSum {
 public:
  // Adds voxels: raw values, their forbidden flags (1 = forbidden) and the restored values.
  // REQUIRES: the three spans have the same size.
  void add(std::span<const float> raw, std::span<const uint8_t> forbidden, std::span<const float> restored);
  RestorationError result() const;

 private:
  int64_t free_voxels_ = 0;
  double max_abs_raw_ = 0.0;
  double sum_sq_ = 0.0;
  double max_abs_ = 0.0;
};

// REQUIRES: restored.size() == raw.grid.size() (restored in the raw arrays' C order).
RestorationError restoration_error(const SampledSpace& raw, std::span<const float> restored);

}  // namespace cspz::experiments
