// The probability model of the mixed-block coder: for each voxel, P(forbidden) from its
// context (mixed_block_context.h), by logistic mixing of three adaptive models and a refining
// stage.
//
//   fast:      one model per primary context, adaptation limit 2^-4 (tracks the block locally);
//   slow:      one model per primary context, adaptation limit 2^-7;
//   secondary: one model per secondary context (all template offsets, up to 20, and the face
//              bit), created at its first use with the fast model's probability and a fresh
//              rate, limit 2^-4.
// Both primary models start from the section's prior for their context (settled), or at 1/2
// with a fresh rate for a context the section never saw. The mixer (entropy/logistic_mixer.h)
// weighs the three stretched probabilities and a constant; its weight set is chosen by how many
// bits the secondary model has seen (0, 1, 2-3, 4+). The mix is then refined
// (probability_refiner.h) in the context of the first kRefinerContextBits neighbours, and the
// voxel is coded at the mean of the mix and its refinement. Voxels whose primary context is all
// free or all forbidden (the block's interior), or where both primary models are confident,
// skip the secondary model, the mixer and the refiner and are coded with the fast model's
// probability: most voxels are such, and this keeps decoding fast.
//
// Encoder and decoder run the same integer arithmetic, so they predict identically.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <span>
#include <vector>

#include "entropy/binary_range_coder.h"
#include "entropy/logistic_mixer.h"
#include "mask/mixed_block_context.h"
#include "mask/probability_refiner.h"

namespace cspz::detail {

inline constexpr int kMaskFastShift = 4;
inline constexpr int kMaskSlowShift = 7;
inline constexpr int kRefinerContextBits = 6;

class MixedBlockPredictor {
 public:
  // Bytes of the secondary tables for templates of up to `offsets` offsets: 2^(offsets + 1)
  // models, each with the number of the block that last wrote it (24 MiB at 20 offsets, 768 KiB
  // at 15).
  static size_t table_bytes(int offsets);
  // `tables`: table_bytes(n) bytes, 8-byte aligned, that outlive the predictor, for templates of
  // at most n offsets. The constructor clears their block numbers; a block then touches only
  // the models it uses.
  explicit MixedBlockPredictor(std::span<uint8_t> tables);

  // A predictor placed in a decoder's scratch, its tables after it, for templates of up to
  // `offsets` offsets: the bytes it takes (a multiple of 64), placing it (once, before its first
  // use), and the placed predictor.
  static size_t placed_bytes(int offsets);
  static void place(std::span<uint8_t> scratch, int offsets);
  static MixedBlockPredictor* placed(std::span<uint8_t> scratch);

  // Resets every model to the start of a block. `primary_p0[c]`: the prior P(0) of primary
  // context c in units of 2^-16, or 0 for a context the section never saw.
  // REQUIRES: tmpl.validate() is ok; primary_p0 has tmpl.primary_contexts() entries; the
  // template has no more offsets than the tables were sized for.
  void start_block(const MaskContextTemplate& tmpl, std::span<const uint16_t> primary_p0);

  // P(voxel = 0) in units of 2^-16, in [1, 65535], for a voxel with context `ctx` (as the walk
  // gives it: the neighbours and the face bit).
  uint32_t p0(uint32_t ctx) {
    primary_ = ctx & primary_mask_;
    PrimarySlot& primary = primary_slots_[primary_];
    if (primary.block != block_) start_primary(primary);
    const uint32_t fast = primary.fast.p0();
    const uint32_t slow = primary.slow.p0();
    interior_ = primary_ == 0 || primary_ == primary_mask_ || (fast < kConfident && slow < kConfident) ||
                (fast > 65536u - kConfident && slow > 65536u - kConfident);
    if (interior_) return fast;
    return mixed_p0(ctx);
  }
  // REQUIRES: p0() was called for this voxel.
  void update(int bit) {
    primary_slots_[primary_].fast.update(bit);
    primary_slots_[primary_].slow.update(bit);
    if (interior_) return;
    secondary_[secondary_ctx_].bit.update(bit);
    mixer_.update(bit);
    refiner_.update(bit);
  }

 private:
  static constexpr int32_t kBiasInput = 64;  // a logit of 1/4
  static constexpr uint32_t kConfident = 64;

  __attribute__((always_inline)) uint32_t mixed_p0(uint32_t ctx) {
    secondary_ctx_ = ctx;
    const PrimarySlot& primary = primary_slots_[primary_];
    SecondarySlot& slot = secondary_[ctx];
    if (slot.block != block_) {
      slot.block = block_;
      slot.bit = AdaptiveBit(kMaskFastShift, primary.fast.p0(), 0);
    }
    const AdaptiveBit& secondary = slot.bit;
    const int set = std::min(3, static_cast<int>(std::bit_width(static_cast<unsigned>(secondary.seen()))));
    const std::array<int32_t, 4> inputs = {stretch16(65536u - primary.fast.p0()), stretch16(65536u - primary.slow.p0()),
                                           stretch16(65536u - secondary.p0()), kBiasInput};
    const auto mixed = static_cast<uint32_t>(mixer_.mix(inputs, set));
    const uint32_t refined = refiner_.refine(mixed, ctx & ((1u << kRefinerContextBits) - 1));
    return 65536u - ((mixed + refined) >> 1);
  }

  // Models are written at their context's first use in a block, when their block number is not
  // the block's (block_), so that starting a block costs nothing per context: a tile of a few
  // thousand voxels would otherwise pay for clearing tens of thousands of models.
  struct PrimarySlot {
    AdaptiveBit fast, slow;
    uint32_t block = 0;
  };
  struct SecondarySlot {
    AdaptiveBit bit;
    uint32_t block;
  };

  // The block's primary models from the section's prior (settled), or at 1/2 with a fresh rate
  // for a context the section never saw.
  void start_primary(PrimarySlot& slot);

  std::array<PrimarySlot, kMaskPrimaryContextsMax> primary_slots_;
  std::span<const uint16_t> primary_p0_;  // the block's priors
  SecondarySlot* secondary_;              // one per secondary context: the neighbours and the face bit
  size_t secondary_capacity_;             // contexts the tables hold
  uint32_t block_ = 0;                    // the number of the current block, from 1
  LogisticMixer<4, 4> mixer_;
  ProbabilityRefiner<1u << kRefinerContextBits> refiner_;
  uint32_t primary_mask_ = 0;
  uint32_t primary_ = 0, secondary_ctx_ = 0;
  bool interior_ = true;
};

}  // namespace cspz::detail
