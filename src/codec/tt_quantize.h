// Uniform quantisation of TT cores (doc/tt.md, "Quantisation"): core k's step is
// base * 2^(e_k / 4), e_k a small integer stored per core, chosen so that each core's rounding
// moves a voxel by about the same amount.
#pragma once

#include <cstdint>
#include <vector>

#include "codec/tt_decompose.h"

namespace cspz::detail {

// The largest |q| a core or correction integer may have (the decoder rejects more).
inline constexpr int64_t kMaxTtQuantum = (int64_t{1} << 30) - 1;

// Core k's step from the stored base and exponent; the encoder and decoder both call it, so the
// dequantised cores are the same bits (no libm: a table of 2^(j/4) and ldexp).
double tt_core_step(float base_step, int exponent);

struct TtQuantized {
  int rank = 0;
  Coord shape{};
  int bond[kMaxRank + 1] = {};
  float base_step = 1.0f;
  int8_t exponent[kMaxRank] = {};
  std::vector<std::vector<int32_t>> q;  // per core, in the cores' layout

  // q times the steps, as a TT.
  TtCores dequantize() const;
};

// For each core k, max over prefixes of the L1 norm of the row G_0..G_{k-1} times max over
// suffixes of the L1 norm of the column G_{k+1}..G_{d-1}: an entry of core k that moves by
// delta moves no voxel by more than sensitivity[k] * |delta|.
std::vector<double> tt_core_sensitivities(const TtCores& tt);

// The per-core exponents that make step_k proportional to 1 / sensitivity_k, relative to the
// most sensitive core (exponent 0 there, >= 0 elsewhere, at most 127).
std::vector<int8_t> tt_exponents_for(const std::vector<double>& sensitivity);

// Rounds every core entry to its step. Fails (invalid_argument) when an integer would exceed
// kMaxTtQuantum. REQUIRES: base_step > 0 and finite; exponents.size() == tt.rank.
Result<TtQuantized> tt_quantize(const TtCores& tt, float base_step, const std::vector<int8_t>& exponents);

}  // namespace cspz::detail
