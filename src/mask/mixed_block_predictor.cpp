#include "mask/mixed_block_predictor.h"

#include <algorithm>
#include <cstdlib>
#include <new>
#include <type_traits>

namespace cspz::detail {

namespace {

constexpr std::array<int32_t, 4> kInitialWeights = {26214, 26214, 19661, 0};  // 0.4, 0.4, 0.3, 0
constexpr int kMixerRateShift = 14;

AdaptiveBit prior_model(int max_shift, uint16_t p0) {
  return p0 == 0 ? AdaptiveBit(max_shift) : AdaptiveBit(max_shift, p0, 255);
}

}  // namespace

size_t MixedBlockPredictor::table_bytes(int offsets) {
  return (size_t{2} << offsets) * (sizeof(SecondarySlot) + sizeof(uint8_t));
}

MixedBlockPredictor::MixedBlockPredictor(std::span<uint8_t> tables)
    : secondary_(reinterpret_cast<SecondarySlot*>(tables.data())),
      secondary_capacity_(tables.size() / (sizeof(SecondarySlot) + sizeof(uint8_t))),
      mixer_(kInitialWeights, kMixerRateShift) {
  static_assert(alignof(SecondarySlot) <= 8);
  secondary_used_ = tables.data() + secondary_capacity_ * sizeof(SecondarySlot);
}

namespace {
size_t round_up_64(size_t n) { return (n + 63) / 64 * 64; }
}  // namespace

size_t MixedBlockPredictor::placed_bytes(int offsets) {
  return round_up_64(sizeof(MixedBlockPredictor)) + round_up_64(table_bytes(offsets));
}

void MixedBlockPredictor::place(std::span<uint8_t> scratch, int offsets) {
  static_assert(std::is_trivially_destructible_v<MixedBlockPredictor>);
  const size_t head = round_up_64(sizeof(MixedBlockPredictor));
  new (scratch.data()) MixedBlockPredictor(scratch.subspan(head, round_up_64(table_bytes(offsets))));
}

MixedBlockPredictor* MixedBlockPredictor::placed(std::span<uint8_t> scratch) {
  return std::launder(reinterpret_cast<MixedBlockPredictor*>(scratch.data()));
}

void MixedBlockPredictor::start_block(const MaskContextTemplate& tmpl, std::span<const uint16_t> primary_p0) {
  for (size_t c = 0; c < primary_p0.size(); ++c) {
    fast_[c] = prior_model(kMaskFastShift, primary_p0[c]);
    slow_[c] = prior_model(kMaskSlowShift, primary_p0[c]);
  }
  // The secondary context: the neighbours and the face bit.
  const size_t contexts = size_t{2} << tmpl.offsets.size();
  if (contexts > secondary_capacity_) std::abort();  // the caller sized the tables for a smaller template
  std::fill(secondary_used_, secondary_used_ + contexts, uint8_t{0});
  mixer_ = LogisticMixer<4, 4>(kInitialWeights, kMixerRateShift);
  refiner_.reset();
  primary_mask_ = static_cast<uint32_t>(tmpl.primary_contexts() - 1);
  primary_ = 0;
  interior_ = true;
}

}  // namespace cspz::detail
