// Section-wide starting probabilities for the mixed-block coder's contexts.
//
// Blocks are coded independently, so each would otherwise learn every context from P = 1/2,
// which costs several bits per context per block: far more than a smooth block's boundary
// needs. The encoder counts every context over all mixed blocks of the section, quantises each
// probability to one byte (the "prior code") and stores the codes in the section metadata; both
// sides then start every block's primary models at those probabilities (mixed_block_predictor.h).
//
// Prior code c, for P(bit = 1) in units of 2^-16:
//   c in [0, 120]:   q1 = floor(2^(c/8))            (1 .. 32768)
//   c in [121, 240]: q1 = 65536 - floor(2^((240-c)/8))
//   c = 255:         the context never occurred; its model starts at P = 1/2 untouched.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace cspz::detail {

inline constexpr uint8_t kPriorUnused = 255;
inline constexpr uint8_t kPriorCodeMax = 240;

// P(bit = 1) in units of 2^-16 for prior code c. REQUIRES: c <= kPriorCodeMax.
uint32_t prior_code_q1(uint8_t code);

// The prior code nearest (in log odds) to the counts' estimate (n1 + 1/2) / (n0 + n1 + 1);
// kPriorUnused when both are 0.
uint8_t prior_code_from_counts(uint64_t n0, uint64_t n1);

// P(bit = 0) in units of 2^-16 for each code, 65536 - q1 clamped to [1, 65535]; 0 for
// kPriorUnused (the predictor then starts that context at 1/2 with a fresh rate).
// REQUIRES: every code is <= kPriorCodeMax or kPriorUnused.
std::vector<uint16_t> prior_p0_of_codes(std::span<const uint8_t> codes);

}  // namespace cspz::detail
