#include "mask/context_prior.h"

#include <algorithm>
#include <cmath>

namespace cspz::detail {

namespace {

// 2^(k/8) in units of 2^-16.
constexpr uint32_t kEighthOctave[8] = {65536, 71468, 77936, 84990, 92682, 101070, 110218, 120194};

uint32_t low_q1(int c) { return static_cast<uint32_t>((uint64_t{kEighthOctave[c % 8]} << (c / 8)) >> 16); }

}  // namespace

uint32_t prior_code_q1(uint8_t code) { return code <= 120 ? low_q1(code) : 65536u - low_q1(kPriorCodeMax - code); }

uint8_t prior_code_from_counts(uint64_t n0, uint64_t n1) {
  if (n0 == 0 && n1 == 0) return kPriorUnused;
  const double p1 = (static_cast<double>(n1) + 0.5) / (static_cast<double>(n0 + n1) + 1.0);
  const double target = std::log(p1 / (1.0 - p1));
  uint8_t best = 0;
  double best_err = 1e300;
  for (int c = 0; c <= kPriorCodeMax; ++c) {
    const double q = prior_code_q1(static_cast<uint8_t>(c)) / 65536.0;
    const double err = std::fabs(std::log(q / (1.0 - q)) - target);
    if (err < best_err) {
      best_err = err;
      best = static_cast<uint8_t>(c);
    }
  }
  return best;
}

std::vector<uint16_t> prior_p0_of_codes(std::span<const uint8_t> codes) {
  std::vector<uint16_t> p0;
  p0.reserve(codes.size());
  for (uint8_t c : codes)
    p0.push_back(c == kPriorUnused ? 0 : static_cast<uint16_t>(std::clamp(65536u - prior_code_q1(c), 1u, 65535u)));
  return p0;
}

}  // namespace cspz::detail
