#include "codec/quantizer.h"

#include <algorithm>
#include <cmath>

namespace cspz::detail {

double frequency_weight(const QuantizerShape& qs, int rank, const Coord& k) {
  if (qs.slope == 0.0) return 1.0;
  double norm = 0.0;
  switch (qs.norm) {
    case FrequencyNorm::kL1:
      for (int a = 0; a < rank; ++a) norm += static_cast<double>(k[a]);
      break;
    case FrequencyNorm::kL2:
      for (int a = 0; a < rank; ++a) norm += static_cast<double>(k[a] * k[a]);
      norm = std::sqrt(norm);
      break;
    case FrequencyNorm::kLInf:
      for (int a = 0; a < rank; ++a) norm = std::max(norm, static_cast<double>(k[a]));
      break;
  }
  return 1.0 + qs.slope * norm;
}

bool quantize(const QuantizerShape& qs, int rank, const Coord& shape, std::span<const double> coefs, double step,
              double dead_zone, std::span<int32_t> q, Coord* box) {
  Coord hi{};
  bool fits = true;
  const double inv_step = 1.0 / step;
  for_each_weight(qs, rank, shape, [&](int64_t i, const Coord& k, double w) {
    const double x = coefs[static_cast<size_t>(i)] * inv_step / w;
    int32_t v = 0;
    if (std::abs(x) >= dead_zone) {
      const double r = std::nearbyint(x);
      if (std::abs(r) > 1073741823.0) {
        fits = false;
      } else {
        v = static_cast<int32_t>(r);
      }
    }
    q[static_cast<size_t>(i)] = v;
    if (v != 0) {
      for (int a = 0; a < rank; ++a) hi[a] = std::max(hi[a], k[a] + 1);
    }
  });
  *box = hi;
  return fits;
}

}  // namespace cspz::detail
