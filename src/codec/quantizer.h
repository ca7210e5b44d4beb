// The quantisation matrix Q(k) = step * (1 + slope * ||k||_p) over a block's frequency indices k,
// and the rounding of coefficients to integers with a dead zone.
#pragma once

#include <cstdint>
#include <span>

#include "cspz/grid.h"

namespace cspz::detail {

enum class FrequencyNorm : uint8_t { kL1 = 1, kL2 = 2, kLInf = 0 };

// How Q(k) grows with frequency; the same for every block of a field (section metadata).
struct QuantizerShape {
  double slope = 0.0;  // 0: the same step for every coefficient
  FrequencyNorm norm = FrequencyNorm::kL2;
};

// 1 + slope * ||k||_p for the frequency index k (rank entries).
double frequency_weight(const QuantizerShape& shape, int rank, const Coord& k);

// Calls fn(flat, k, weight) for every element of the dense C-order box of shape `box`, in
// order, where k is its frequency index and weight = frequency_weight(k).
template <typename Fn>
void for_each_weight(const QuantizerShape& qs, int rank, const Coord& box, Fn&& fn) {
  int64_t n = 1;
  for (int a = 0; a < rank; ++a) n *= box[a];
  Coord k{};
  for (int64_t i = 0; i < n; ++i) {
    fn(i, k, frequency_weight(qs, rank, k));
    next_coord(rank, Coord{}, box, k);
  }
}

// Rounds coefs[k] / (step * weight(k)) to the nearest integer, or to 0 when its magnitude is
// below `dead_zone` (0.5 is plain rounding). Writes q (same shape as coefs: `shape`) and returns
// the box of nonzero coefficients: box[a] = 1 + the largest k[a] with a nonzero q (box is all
// zeros when every q is 0). Returns false when a quotient does not fit in int32 (step too
// small for these coefficients).
bool quantize(const QuantizerShape& qs, int rank, const Coord& shape, std::span<const double> coefs, double step,
              double dead_zone, std::span<int32_t> q, Coord* box);

// The decoder's value of one quantised coefficient, in float.
inline float dequantized_value(int32_t q, float step, double weight) {
  return q == 0 ? 0.0f : static_cast<float>(q) * (step * static_cast<float>(weight));
}

}  // namespace cspz::detail
