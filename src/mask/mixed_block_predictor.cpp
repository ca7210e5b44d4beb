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

size_t MixedBlockPredictor::table_bytes(int offsets) { return (size_t{2} << offsets) * sizeof(SecondarySlot); }

MixedBlockPredictor::MixedBlockPredictor(std::span<uint8_t> tables)
    : secondary_(reinterpret_cast<SecondarySlot*>(tables.data())),
      secondary_capacity_(tables.size() / sizeof(SecondarySlot)),
      mixer_(kInitialWeights, kMixerRateShift) {
  static_assert(alignof(SecondarySlot) <= 8 && std::is_trivially_copyable_v<SecondarySlot>);
  for (size_t c = 0; c < secondary_capacity_; ++c) new (&secondary_[c]) SecondarySlot{AdaptiveBit(), 0};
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

void MixedBlockPredictor::start_primary(PrimarySlot& slot) {
  const uint16_t p0 = primary_p0_[static_cast<size_t>(&slot - primary_slots_.data())];
  slot.fast = prior_model(kMaskFastShift, p0);
  slot.slow = prior_model(kMaskSlowShift, p0);
  slot.block = block_;
}

void MixedBlockPredictor::start_block(const MaskContextTemplate& tmpl, std::span<const uint16_t> primary_p0) {
  primary_p0_ = primary_p0;
  // The secondary context: the neighbours and the face bit.
  const size_t contexts = size_t{2} << tmpl.offsets.size();
  if (contexts > secondary_capacity_) std::abort();  // the caller sized the tables for a smaller template
  if (++block_ == 0) {
    // The block numbers wrapped (after 2^32 blocks): no model may look current.
    for (PrimarySlot& p : primary_slots_) p.block = 0;
    for (size_t c = 0; c < secondary_capacity_; ++c) secondary_[c].block = 0;
    block_ = 1;
  }
  mixer_ = LogisticMixer<4, 4>(kInitialWeights, kMixerRateShift);
  refiner_.reset();
  primary_mask_ = static_cast<uint32_t>(tmpl.primary_contexts() - 1);
  primary_ = 0;
  interior_ = true;
}

}  // namespace cspz::detail
