#include "mask/context_prior.h"

#include <cmath>

namespace cspz::detail {

namespace {

// 2^(k/8) in units of 2^-16.
constexpr uint32_t kEighthOctave[8] = {65536, 71468, 77936, 84990, 92682, 101070, 110218, 120194};

uint32_t low_q1(int c) { return static_cast<uint32_t>((uint64_t{kEighthOctave[c % 8]} << (c / 8)) >> 16); }

uint32_t q1_of(const AdaptiveBit& m) { return 65536u - m.p0(); }

// True when a is closer to t than b, measured as the ratio max/min. All values are >= 1.
bool closer(uint32_t a, uint32_t b, uint32_t t) {
  const uint64_t amax = std::max(a, t), amin = std::min(a, t);
  const uint64_t bmax = std::max(b, t), bmin = std::min(b, t);
  return amax * bmin < bmax * amin;
}

constexpr int kMinPrimingSteps = 300;  // past the 255 updates after which the rate settles
constexpr int kMaxPrimingSteps = 4000;

}  // namespace

uint32_t prior_code_q1(uint8_t code) {
  return code <= 120 ? low_q1(code) : 65536u - low_q1(kPriorCodeMax - code);
}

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

AdaptiveBit primed_model(uint8_t code) {
  AdaptiveBit m(kMaskModelShift);
  if (code == kPriorUnused) return m;
  const uint32_t t = prior_code_q1(code);
  for (int step = 0; step < kMaxPrimingSteps; ++step) {
    const uint32_t q = q1_of(m);
    if (step >= kMinPrimingSteps && 50 * uint64_t{std::max(q, t)} <= 51 * uint64_t{std::min(q, t)}) break;
    AdaptiveBit after0 = m, after1 = m;
    after0.update(0);
    after1.update(1);
    m = closer(q1_of(after0), q1_of(after1), t) ? after0 : after1;
  }
  return m;
}

std::vector<AdaptiveBit> primed_models(std::span<const uint8_t> codes) {
  std::vector<AdaptiveBit> models;
  models.reserve(codes.size());
  for (uint8_t c : codes) models.push_back(primed_model(c));
  return models;
}

}  // namespace cspz::detail
