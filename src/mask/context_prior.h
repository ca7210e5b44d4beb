// Section-wide starting probabilities for the mixed-block coder's contexts.
//
// Blocks are coded independently, so each would otherwise learn every context from P = 1/2,
// which costs several bits per context per block: far more than a smooth block's boundary
// needs. The encoder counts every context over all mixed blocks of the section, quantises each
// probability to one byte (the "prior code") and stores the codes in the section metadata; both
// sides then start every block from models primed to those probabilities.
//
// Prior code c, for P(bit = 1) in units of 2^-16:
//   c in [0, 120]:   q1 = floor(2^(c/8))            (1 .. 32768)
//   c in [121, 240]: q1 = 65536 - floor(2^((240-c)/8))
//   c = 255:         the context never occurred; its model starts at P = 1/2 untouched.
// Priming is integer-only, so encoder and decoder build identical models on every platform.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "entropy/binary_range_coder.h"

namespace cspz::detail {

inline constexpr uint8_t kPriorUnused = 255;
inline constexpr uint8_t kPriorCodeMax = 240;
// The adaptation limit of every mask context model.
inline constexpr int kMaskModelShift = 7;

// P(bit = 1) in units of 2^-16 for prior code c. REQUIRES: c <= kPriorCodeMax.
uint32_t prior_code_q1(uint8_t code);

// The prior code nearest (in log odds) to the counts' estimate (n1 + 1/2) / (n0 + n1 + 1);
// kPriorUnused when both are 0.
uint8_t prior_code_from_counts(uint64_t n0, uint64_t n1);

// A model whose P(bit = 1) is within 2% of the code's q1 (or the extreme the model reaches)
// and whose adaptation rate has settled: the state after a deterministic run of bits.
AdaptiveBit primed_model(uint8_t code);

// One primed model per prior code.
std::vector<AdaptiveBit> primed_models(std::span<const uint8_t> codes);

}  // namespace cspz::detail
