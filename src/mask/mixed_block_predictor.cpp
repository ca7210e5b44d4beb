#include "mask/mixed_block_predictor.h"

#include <algorithm>

namespace cspz::detail {

namespace {

constexpr std::array<int32_t, 4> kInitialWeights = {26214, 26214, 19661, 0};  // 0.4, 0.4, 0.3, 0
constexpr int kMixerRateShift = 14;

AdaptiveBit prior_model(int max_shift, uint16_t p0) {
  return p0 == 0 ? AdaptiveBit(max_shift) : AdaptiveBit(max_shift, p0, 255);
}

}  // namespace

MixedBlockPredictor::MixedBlockPredictor() : mixer_(kInitialWeights, kMixerRateShift) {}

void MixedBlockPredictor::start_block(const MaskContextTemplate& tmpl, std::span<const uint16_t> primary_p0) {
  for (size_t c = 0; c < primary_p0.size(); ++c) {
    fast_[c] = prior_model(kMaskFastShift, primary_p0[c]);
    slow_[c] = prior_model(kMaskSlowShift, primary_p0[c]);
  }
  // The secondary context: the neighbours and the face bit.
  std::fill(secondary_used_.begin(), secondary_used_.begin() + (ptrdiff_t{2} << tmpl.offsets.size()), uint8_t{0});
  mixer_ = LogisticMixer<4, 4>(kInitialWeights, kMixerRateShift);
  refiner_.reset();
  primary_mask_ = static_cast<uint32_t>(tmpl.primary_contexts() - 1);
  primary_ = 0;
  interior_ = true;
}

}  // namespace cspz::detail
