#include "codec/rate_control.h"

#include <cmath>

namespace cspz::detail {

BlockTarget block_target(const CompressOptions& options, double normalisation, int64_t block_voxels,
                         double fixed_step) {
  BlockTarget t;
  t.dead_zone = options.dead_zone;
  const double v = options.rate.value;
  switch (options.rate.mode) {
    case RateMode::kMaxError:
      t.bound = BlockBound::kMaxAbsError;
      t.value = v * normalisation;
      break;
    case RateMode::kMaxAbsError:
      t.bound = BlockBound::kMaxAbsError;
      t.value = v;
      break;
    case RateMode::kRmse:
      t.bound = BlockBound::kMeanSquare;
      t.value = (v * normalisation) * (v * normalisation);
      break;
    case RateMode::kThreshold:
      // A coefficient whose RMS contribution over the block, |c| / sqrt(voxels), is below
      // T / 255 of max|field| is dropped; the rest are rounded to multiples of that threshold.
      t.bound = BlockBound::kFixedStep;
      t.value = v / 255.0 * normalisation * std::sqrt(static_cast<double>(block_voxels));
      t.dead_zone = 1.0;
      break;
    case RateMode::kTargetBytes:
      t.bound = BlockBound::kFixedStep;
      t.value = fixed_step;
      break;
  }
  // A field that is 0 on every free voxel so far: any step decodes it exactly.
  if (!(t.value > 0.0) && t.bound == BlockBound::kFixedStep) t.value = 1.0;
  return t;
}

QuantizerShape quantizer_shape(const CompressOptions& options) {
  QuantizerShape qs;
  qs.slope = options.slope;
  switch (options.norm) {
    case QuantizerNorm::kL1:
      qs.norm = FrequencyNorm::kL1;
      break;
    case QuantizerNorm::kL2:
      qs.norm = FrequencyNorm::kL2;
      break;
    case QuantizerNorm::kLInf:
      qs.norm = FrequencyNorm::kLInf;
      break;
  }
  return qs;
}

}  // namespace cspz::detail
