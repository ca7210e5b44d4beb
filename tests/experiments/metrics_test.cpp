// The error and entropy measures against direct computations on small hand-made spaces.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "experiments/quantised_entropy.h"
#include "experiments/restoration_error.h"

namespace cspz::experiments {
namespace {

SampledSpace random_space(uint64_t seed, std::vector<Axis> axes) {
  SampledSpace s;
  s.grid = Grid::make(std::move(axes)).value();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> value(-3.0f, 2.0f);
  for (int64_t i = 0; i < s.grid.size(); ++i) {
    s.field.push_back(value(rng));
    s.forbidden.push_back(rng() % 4 == 0 ? 1 : 0);
  }
  return s;
}

double entropy_of(const std::map<int64_t, int64_t>& counts) {
  int64_t total = 0;
  for (const auto& [k, c] : counts) total += c;
  double h = 0;
  for (const auto& [k, c] : counts) h -= (double(c) / total) * std::log2(double(c) / total);
  return h;
}

TEST(RestorationError, MatchesDirectSumOverFreeVoxels) {
  const SampledSpace raw = random_space(7, {{0, 10, 5}, {0, 20, 7}});
  std::vector<float> restored = raw.field;
  double max_abs = 0, sum = 0, worst = 0;
  int64_t free = 0;
  for (size_t i = 0; i < restored.size(); ++i) {
    restored[i] += raw.forbidden[i] ? 100.0f : 0.01f * float(i % 5);  // forbidden errors must not count
    if (raw.forbidden[i]) continue;
    max_abs = std::max(max_abs, std::abs(double(raw.field[i])));
  }
  for (size_t i = 0; i < restored.size(); ++i) {
    if (raw.forbidden[i]) continue;
    const double d = double(restored[i]) - double(raw.field[i]);
    sum += d * d;
    worst = std::max(worst, std::abs(d));
    ++free;
  }
  const RestorationError e = restoration_error(raw, restored);
  EXPECT_EQ(e.free_voxels, free);
  EXPECT_DOUBLE_EQ(e.normalisation, max_abs);
  EXPECT_NEAR(e.normalised_mse, sum / free / (max_abs * max_abs), 1e-15);
  EXPECT_NEAR(e.normalised_max_error, worst / max_abs, 1e-15);
}

TEST(RestorationError, ExactCopyHasNoError) {
  const SampledSpace raw = random_space(3, {{0, 10, 6}, {0, 10, 4}, {0, 10, 3}});
  const RestorationError e = restoration_error(raw, raw.field);
  EXPECT_EQ(e.normalised_mse, 0.0);
  EXPECT_EQ(e.normalised_max_error, 0.0);
}

TEST(QuantisedEntropy, MatchesADirectHistogram) {
  const SampledSpace s = random_space(11, {{0, 10, 4}, {0, 10, 9}, {0, 10, 13}});
  double scale = 0;
  for (size_t i = 0; i < s.field.size(); ++i)
    if (!s.forbidden[i]) scale = std::max(scale, std::abs(double(s.field[i])));
  std::map<int64_t, int64_t> values, diffs;
  const int64_t run = 13;
  for (size_t i = 0; i < s.field.size(); ++i) {
    if (s.forbidden[i]) continue;
    const int64_t q = std::lround(127.0 * s.field[i] / scale);
    ++values[q];
    if (int64_t(i) % run != run - 1 && !s.forbidden[i + 1]) ++diffs[std::lround(127.0 * s.field[i + 1] / scale) - q];
  }
  const QuantisedEntropy e = quantised_entropy(s);
  EXPECT_NEAR(e.value_bits, entropy_of(values), 1e-12);
  EXPECT_NEAR(e.difference_bits, entropy_of(diffs), 1e-12);
  int64_t pairs = 0;
  for (const auto& [k, c] : diffs) pairs += c;
  EXPECT_EQ(e.differences, pairs);
}

TEST(QuantisedEntropy, ConstantFieldHasNone) {
  SampledSpace s = random_space(5, {{0, 10, 8}, {0, 10, 8}});
  for (float& v : s.field) v = 1.5f;
  const QuantisedEntropy e = quantised_entropy(s);
  EXPECT_EQ(e.value_bits, 0.0);
  EXPECT_EQ(e.difference_bits, 0.0);
}

TEST(QuantisedEntropy, TwoEqualLevelsGiveOneBit) {
  // Along the last axis: -1, 1, -1, 1, ... all free: values split evenly (1 bit) and every
  // difference is +-254, split evenly too (1 bit).
  SampledSpace s;
  s.grid = Grid::make({{0, 10, 3}, {0, 10, 8}}).value();
  for (int64_t i = 0; i < 24; ++i) s.field.push_back(i % 2 ? 1.0f : -1.0f);
  s.forbidden.assign(24, 0);
  const QuantisedEntropy e = quantised_entropy(s);
  EXPECT_NEAR(e.value_bits, 1.0, 1e-12);
  EXPECT_EQ(e.differences, 3 * 7);
  EXPECT_NEAR(e.difference_bits, -(12.0 / 21) * std::log2(12.0 / 21) - (9.0 / 21) * std::log2(9.0 / 21), 1e-12);
}

}  // namespace
}  // namespace cspz::experiments
