// The integer logistic functions against their closed forms, and the mixer against what a
// mixer must do: reproduce a single input at unit weight and learn which input to trust.
#include "entropy/logistic_mixer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace cspz::detail {
namespace {

double logistic(double x) { return 65536.0 / (1.0 + std::exp(-x / 256.0)); }

TEST(LogisticMixer, SquashFollowsTheLogisticCurve) {
  for (int x = -4095; x <= 4095; x += 37) {
    const double want = std::clamp(logistic(x), 1.0, 65535.0);
    // Linear interpolation between knots 128 apart: the error is below 1/8 of the curve's
    // second derivative times 128^2: in the tails about 3% of the tail probability, plus rounding.
    const double tol = 2.0 + 0.04 * std::min(want, 65536.0 - want);
    EXPECT_NEAR(squash16(x), want, tol) << "x=" << x;
  }
  for (int x = -4095; x < 4095; ++x) EXPECT_LE(squash16(x), squash16(x + 1)) << "monotone at " << x;
}

TEST(LogisticMixer, StretchInvertsSquash) {
  for (uint32_t p1 = 8; p1 < 65536; p1 += 16) {
    const int32_t x = stretch16(p1);
    ASSERT_GE(x, -kStretchMax);
    ASSERT_LE(x, kStretchMax);
    // The smallest x whose squash reaches p1's step centre (or the domain's end).
    const auto centre = static_cast<int32_t>((p1 & ~15u) + 8);
    if (x > -kStretchMax) {
      EXPECT_LT(squash16(x - 1), centre) << "p1=" << p1;
    }
    if (x < kStretchMax) {
      EXPECT_GE(squash16(x), centre) << "p1=" << p1;
    }
  }
  EXPECT_NEAR(stretch16(32768), 0, 1);
}

TEST(LogisticMixer, UnitWeightOnOneInputReproducesIt) {
  LogisticMixer<2, 1> mixer({65536, 0}, 30);
  for (int x = -4000; x <= 4000; x += 250) EXPECT_EQ(mixer.mix({x, 1234}, 0), squash16(x));
}

// Input 0 carries the truth, input 1 noise: the mixer must end up coding the bits far better
// than its starting point (equal weights) and than the noisy input alone.
TEST(LogisticMixer, LearnsToTrustTheInformativeInput) {
  std::mt19937 rng(3);
  LogisticMixer<2, 1> mixer({32768, 32768}, 14);
  double late_bits = 0;
  const int n = 40000;
  for (int i = 0; i < n; ++i) {
    const int bit = static_cast<int>(rng() % 2);
    const int32_t good = bit ? 1500 : -1500;  // P(truth) about 0.997
    const int32_t noise = static_cast<int32_t>(rng() % 3001) - 1500;
    const int32_t p1 = mixer.mix({good, noise}, 0);
    if (i >= n / 2) late_bits -= std::log2((bit ? p1 : 65536 - p1) / 65536.0);
    mixer.update(bit);
  }
  const double per_bit = late_bits / (n / 2);
  EXPECT_LT(per_bit, 0.05);
}

}  // namespace
}  // namespace cspz::detail
