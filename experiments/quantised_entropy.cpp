#include "experiments/quantised_entropy.h"

#include <cmath>
#include <vector>

namespace cspz::experiments {
namespace {

// Shannon entropy in bits of a histogram holding `total` counts.
double entropy_bits(const std::vector<int64_t>& histogram, int64_t total) {
  double h = 0.0;
  for (const int64_t c : histogram) {
    if (c == 0) continue;
    const double p = static_cast<double>(c) / static_cast<double>(total);
    h -= p * std::log2(p);
  }
  return h;
}

}  // namespace

QuantisedEntropy quantised_entropy(const SampledSpace& space) {
  constexpr int kLevels = 2 * kEntropyHalfLevels + 1;
  const double scale = space.max_abs_free();
  const auto level = [&](float v) {
    return scale > 0.0 ? static_cast<int>(std::lround(kEntropyHalfLevels * static_cast<double>(v) / scale)) : 0;
  };
  std::vector<int64_t> values(kLevels, 0);
  std::vector<int64_t> differences(2 * kLevels - 1, 0);
  QuantisedEntropy e;
  const int rank = space.grid.rank();
  const int64_t run = space.grid.shape()[rank - 1];
  for (size_t i = 0; i < space.field.size(); ++i) {
    if (space.forbidden[i] != 0) continue;
    const int q = level(space.field[i]);
    ++values[static_cast<size_t>(q + kEntropyHalfLevels)];
    ++e.values;
    const bool last_in_run = static_cast<int64_t>(i % static_cast<size_t>(run)) == run - 1;
    if (last_in_run || space.forbidden[i + 1] != 0) continue;
    const int d = level(space.field[i + 1]) - q;
    ++differences[static_cast<size_t>(d + kLevels - 1)];
    ++e.differences;
  }
  if (e.values > 0) e.value_bits = entropy_bits(values, e.values);
  if (e.differences > 0) e.difference_bits = entropy_bits(differences, e.differences);
  return e;
}

}  // namespace cspz::experiments
