// Logistic mixing of binary predictions (as in PAQ-family context-mixing coders), in integers
// only, so that encoder and decoder compute identical probabilities on every platform.
//
// Probabilities are P(bit = 1) in units of 2^-16; "stretched" values are logits ln(p / (1-p))
// in units of 1/256, clamped to [-kStretchMax, kStretchMax] (|logit| <= 16).
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>

namespace cspz::detail {

inline constexpr int kStretchMax = 4095;

// round(65536 / (1 + e^(-x/256))) at x = -4096 + 128 i.
inline constexpr int32_t kSquashKnots[65] = {
    0,     0,     0,     0,     0,     0,     0,     0,     0,     1,     1,     2,     3,
    5,     8,     13,    22,    36,    60,    98,    162,   267,   439,   720,   1179,  1921,
    3108,  4971,  7812,  11955, 17625, 24743, 32768, 40793, 47911, 53581, 57724, 60565, 62428,
    63615, 64357, 64816, 65097, 65269, 65374, 65438, 65476, 65500, 65514, 65523, 65528, 65531,
    65533, 65534, 65535, 65535, 65536, 65536, 65536, 65536, 65536, 65536, 65536, 65536, 65536};

// 65536 / (1 + e^(-x/256)), linearly interpolated between the knots; in [1, 65535].
constexpr int32_t squash16(int32_t x) {
  x = std::clamp(x, -4096, 4095);
  const int32_t k = (x + 4096) >> 7, f = (x + 4096) & 127;
  const int32_t p = kSquashKnots[k] + (((kSquashKnots[k + 1] - kSquashKnots[k]) * f) >> 7);
  return std::clamp(p, 1, 65535);
}

// stretch16 at p1 >> 4, built from squash16 by search (integers only, at compile time).
constexpr std::array<int16_t, 4096> make_stretch_table() {
  std::array<int16_t, 4096> table{};
  int32_t v = -kStretchMax;
  for (int i = 0; i < 4096; ++i) {
    const int32_t target = i * 16 + 8;
    while (v < kStretchMax && squash16(v) < target) ++v;
    table[static_cast<size_t>(i)] = static_cast<int16_t>(v);
  }
  return table;
}
inline constexpr std::array<int16_t, 4096> kStretchTable = make_stretch_table();

// The inverse of squash16 on p1 >> 4 (4096 steps): the smallest x with squash16(x) >= the
// step's centre. REQUIRES: p1 in [0, 65535].
inline int32_t stretch16(uint32_t p1) { return kStretchTable[p1 >> 4]; }

// Mixes kInputs stretched predictions with one of kSets weight vectors (the caller picks the
// set from a small context), then moves that set's weights along the coding-cost gradient.
// Weights are 16.16 fixed point.
template <int kInputs, int kSets>
class LogisticMixer {
 public:
  // Every set starts at `initial` (16.16). `rate_shift`: the learning rate is 2^-rate_shift / 256
  // per unit of error and input.
  LogisticMixer(const std::array<int32_t, kInputs>& initial, int rate_shift) : rate_shift_(rate_shift) {
    for (auto& w : weights_) w = initial;
  }

  // P(bit = 1) in units of 2^-16, in [1, 65535]. Remembers the inputs and set for update().
  // REQUIRES: every input in [-kStretchMax, kStretchMax]; set in [0, kSets).
  int32_t mix(const std::array<int32_t, kInputs>& stretched, int set) {
    inputs_ = stretched;
    set_ = set;
    int64_t dot = 0;
    for (int i = 0; i < kInputs; ++i) dot += int64_t{weights_[set][i]} * inputs_[i];
    p1_ = squash16(static_cast<int32_t>(std::clamp<int64_t>(dot >> 16, -kStretchMax, kStretchMax)));
    return p1_;
  }
  // REQUIRES: mix() was called for this bit.
  void update(int bit) {
    const int32_t err = (bit << 16) - p1_;
    for (int i = 0; i < kInputs; ++i)
      weights_[set_][i] += static_cast<int32_t>((int64_t{inputs_[i]} * err) >> rate_shift_);
  }

 private:
  std::array<std::array<int32_t, kInputs>, kSets> weights_;
  std::array<int32_t, kInputs> inputs_{};
  int set_ = 0;
  int32_t p1_ = 32768;
  int rate_shift_;
};

}  // namespace cspz::detail
