// A secondary estimation stage (an "APM"/SSE, as in PAQ-family coders): refines a probability
// by what was actually seen at that probability in a small context.
//
// Per context, 33 knots over the stretched probability (entropy/logistic_mixer.h: knot i at
// logit (i - 16) * 256, units of 1/256), each holding a P(1) that starts at squash(knot). A
// probability p is refined to the linear interpolation between the two knots around
// stretch(p); after the bit, the nearer of the two moves towards it by 2^-kRateShift of the
// difference. Integer arithmetic only, so encoder and decoder refine identically.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>

#include "entropy/logistic_mixer.h"

namespace cspz::detail {

// kContexts contexts, held inline (no allocation: a predictor lives in caller scratch memory).
template <uint32_t kContexts>
class ProbabilityRefiner {
 public:
  static constexpr int kKnots = 33;
  static constexpr int kRateShift = 6;

  // Resets every context to the identity map.
  void reset() {
    std::array<int32_t, kKnots> identity;
    for (int i = 0; i < kKnots; ++i) identity[static_cast<size_t>(i)] = squash16(i * 256 - 4096);
    for (size_t c = 0; c < kContexts; ++c)
      std::copy(identity.begin(), identity.end(), knots_.begin() + static_cast<ptrdiff_t>(c * kKnots));
  }
  // The refined P(1) (units of 2^-16, in [1, 65535]) of p1 in context `ctx`; remembers where for
  // update(). REQUIRES: reset() was called; ctx < kContexts; p1 in [1, 65535].
  uint32_t refine(uint32_t p1, uint32_t ctx) {
    const int32_t st = stretch16(p1) + 4096;  // 1 .. 8191
    index_ = ctx * kKnots + static_cast<uint32_t>(st >> 8);
    weight_ = st & 255;
    const int32_t p = (knots_[index_] * (256 - weight_) + knots_[index_ + 1] * weight_) >> 8;
    return static_cast<uint32_t>(std::clamp(p, 1, 65535));
  }
  // REQUIRES: refine() was called for this bit.
  void update(int bit) {
    int32_t& k = knots_[index_ + (weight_ >= 128 ? 1 : 0)];
    k += ((bit ? 65535 : 0) - k) >> kRateShift;
  }

 private:
  std::array<int32_t, size_t{kContexts} * kKnots> knots_;
  uint32_t index_ = 0;
  int32_t weight_ = 0;
};

}  // namespace cspz::detail
