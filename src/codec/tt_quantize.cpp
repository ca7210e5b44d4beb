#include "codec/tt_quantize.h"

#include <algorithm>
#include <cmath>

namespace cspz::detail {

namespace {

// 2^(j/4), j = 0..3, as exact decimal literals rounded once to double.
constexpr double kQuarterOctave[4] = {1.0, 1.1892071150027210667, 1.4142135623730950488, 1.6817928305074290861};

double l1(const double* v, int n) {
  double s = 0.0;
  for (int i = 0; i < n; ++i) s += std::abs(v[i]);
  return s;
}

// Depth-first over the prefixes i_0..i_{k-1}: max_l1[k] = the largest L1 norm of the row
// G_0[i_0]..G_{k-1}[i_{k-1}] (1 for k = 0).
void left_norms(const TtView& tt, int k, const double* row, std::vector<double>* max_l1) {
  (*max_l1)[static_cast<size_t>(k)] = std::max((*max_l1)[static_cast<size_t>(k)], l1(row, tt.bond[k]));
  if (k + 1 >= tt.rank) return;
  double next[kMaxTtBondRank];
  for (int64_t i = 0; i < tt.shape[k]; ++i) {
    row_times_slice(row, tt.bond[k], tt_slice(tt, k, i), tt.bond[k + 1], next);
    left_norms(tt, k + 1, next, max_l1);
  }
}

// The mirror image: max_l1[k] = the largest L1 norm of the column G_{k+1}[i_{k+1}]..G_{d-1}[..]
// (1 for k = d - 1). `column` has bond[k + 1] entries.
void right_norms(const TtView& tt, int k, const double* column, std::vector<double>* max_l1) {
  (*max_l1)[static_cast<size_t>(k)] = std::max((*max_l1)[static_cast<size_t>(k)], l1(column, tt.bond[k + 1]));
  if (k == 0) return;
  double next[kMaxTtBondRank];
  const int rows = tt.bond[k], cols = tt.bond[k + 1];
  for (int64_t i = 0; i < tt.shape[k]; ++i) {
    const double* slice = tt_slice(tt, k, i);
    for (int r = 0; r < rows; ++r) {
      double s = 0.0;
      for (int c = 0; c < cols; ++c) s += slice[r * cols + c] * column[c];
      next[r] = s;
    }
    right_norms(tt, k - 1, next, max_l1);
  }
}

}  // namespace

double tt_core_step(float base_step, int exponent) {
  const int whole = exponent >= 0 ? exponent / 4 : -((-exponent + 3) / 4);  // floor(exponent / 4)
  const int quarter = exponent - 4 * whole;
  return std::ldexp(static_cast<double>(base_step) * kQuarterOctave[quarter], whole);
}

TtCores TtQuantized::dequantize() const {
  TtCores tt;
  tt.rank = rank;
  tt.shape = shape;
  for (int k = 0; k <= rank; ++k) tt.bond[k] = bond[k];
  tt.cores.resize(static_cast<size_t>(rank));
  for (int k = 0; k < rank; ++k) {
    const double step = tt_core_step(base_step, exponent[k]);
    const auto& qk = q[static_cast<size_t>(k)];
    auto& core = tt.cores[static_cast<size_t>(k)];
    core.resize(qk.size());
    for (size_t i = 0; i < qk.size(); ++i) core[i] = static_cast<double>(qk[i]) * step;
  }
  return tt;
}

std::vector<double> tt_core_sensitivities(const TtCores& tt) {
  const TtView v = tt.view();
  std::vector<double> left(static_cast<size_t>(tt.rank), 0.0), right(static_cast<size_t>(tt.rank), 0.0);
  double one[kMaxTtBondRank] = {1.0};
  left_norms(v, 0, one, &left);
  right_norms(v, tt.rank - 1, one, &right);
  std::vector<double> s(static_cast<size_t>(tt.rank));
  for (size_t k = 0; k < s.size(); ++k) s[k] = left[k] * right[k];
  return s;
}

std::vector<int8_t> tt_exponents_for(const std::vector<double>& sensitivity) {
  double top = 0.0;
  for (double s : sensitivity) top = std::max(top, s);
  std::vector<int8_t> e(sensitivity.size(), 0);
  for (size_t k = 0; k < e.size(); ++k) {
    const double s = sensitivity[k];
    if (!(s > 0.0) || !(top > 0.0)) {
      e[k] = 127;
      continue;
    }
    e[k] = static_cast<int8_t>(std::clamp(std::lround(4.0 * std::log2(top / s)), 0L, 127L));
  }
  return e;
}

Result<TtQuantized> tt_quantize(const TtCores& tt, float base_step, const std::vector<int8_t>& exponents) {
  TtQuantized out;
  out.rank = tt.rank;
  out.shape = tt.shape;
  for (int k = 0; k <= tt.rank; ++k) out.bond[k] = tt.bond[k];
  out.base_step = base_step;
  out.q.resize(static_cast<size_t>(tt.rank));
  for (int k = 0; k < tt.rank; ++k) {
    out.exponent[k] = exponents[static_cast<size_t>(k)];
    const double step = tt_core_step(base_step, out.exponent[k]);
    const auto& core = tt.cores[static_cast<size_t>(k)];
    auto& qk = out.q[static_cast<size_t>(k)];
    qk.resize(core.size());
    for (size_t i = 0; i < core.size(); ++i) {
      const double r = std::nearbyint(core[i] / step);
      if (!(std::abs(r) <= static_cast<double>(kMaxTtQuantum))) {
        return Status::invalid_argument("tt: a core entry does not fit the quantiser at this step");
      }
      qk[i] = static_cast<int32_t>(r);
    }
  }
  return out;
}

}  // namespace cspz::detail
