#include "codec/tt_encoder.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "codec/tt_decompose.h"
#include "codec/tt_payload.h"
#include "codec/tt_quantize.h"
#include "codec/tt_round.h"
#include "core/parallel_for.h"

namespace cspz::detail {

namespace {

struct Input {
  int rank;
  Coord shape;
  std::span<const float> values;
  std::span<const uint8_t> forbidden;
  int64_t free_voxels;
};

// The correction step: a corrected voxel lands within step / 2 of its value, 0.95 of the bound.
constexpr double kCorrectionStepOfBound = 1.9;
// How many times the correction step may halve when float rounding defeats it.
constexpr int kCorrectionRetries = 60;
// The step search: u = (most sensitive core's step) x (its sensitivity) = bound x 2^(j / 4).
constexpr int kStepSearchLimit = 48;
// How far below j = 0 a candidate looks for a first feasible (or not abandoned) trial.
constexpr int kFeasibleSearchLimit = 6;

// The corrections that bring every free voxel of `tt` (its products, as decoded) within
// `bound` of its value, for a max-abs bound; for an rmse bound, the corrections of voxels
// beyond `bound` and the resulting sum of squared errors. nullopt when an integer overflows.
struct Corrected {
  TtCorrections corrections;
  double sum_sq = 0.0;
  bool met = true;  // every free voxel within the bound (max-abs), as decoded
};

// Gives up (nullopt) past max_corrections too. Walks the grid's slabs on `threads` threads
// (tt_slab_count) and joins them in order: the corrections and figures are the same for any
// number of threads.
Result<std::optional<Corrected>> correct(const TtView& tt, const Input& in, double bound, float step,
                                         size_t max_corrections, int threads) {
  struct Slab {
    Corrected part;
    bool overflow = false;
  };
  std::vector<Slab> slabs(static_cast<size_t>(tt_slab_count(tt)));
  const double cs = step;
  CSPZ_RETURN_IF_ERROR(parallel_for(static_cast<int64_t>(slabs.size()), threads, [&](int64_t s) {
    Slab& slab = slabs[static_cast<size_t>(s)];
    Corrected& out = slab.part;
    for_each_tt_run_in_slab(tt, s, [&](int64_t first, const double* products, int64_t n) {
      for (int64_t c = 0; c < n && !slab.overflow; ++c) {
        const int64_t flat = first + c;
        const auto i = static_cast<size_t>(flat);
        if (in.forbidden[i]) continue;
        const double product = products[c];
        const double f = in.values[i];
        const double plain = static_cast<float>(product);
        if (std::abs(plain - f) <= bound) {
          out.sum_sq += (plain - f) * (plain - f);
          continue;
        }
        double q = std::nearbyint((f - product) / cs);
        if (q == 0.0) q = f > product ? 1.0 : -1.0;
        if (!(std::abs(q) <= static_cast<double>(kMaxTtQuantum))) {
          slab.overflow = true;
          break;
        }
        const double decoded = static_cast<float>(product + q * cs);
        if (std::abs(decoded - f) > bound) out.met = false;
        out.sum_sq += (decoded - f) * (decoded - f);
        out.corrections.index.push_back(flat);
        out.corrections.q.push_back(static_cast<int32_t>(q));
        // The whole grid has at least this slab's corrections.
        if (out.corrections.index.size() > max_corrections) slab.overflow = true;
      }
    });
    return Status::ok();
  }));
  Corrected out;
  out.corrections.step = step;
  for (Slab& slab : slabs) {
    if (slab.overflow) return std::optional<Corrected>();
    const TtCorrections& c = slab.part.corrections;
    out.corrections.index.insert(out.corrections.index.end(), c.index.begin(), c.index.end());
    out.corrections.q.insert(out.corrections.q.end(), c.q.begin(), c.q.end());
    if (out.corrections.index.size() > max_corrections) return std::optional<Corrected>();
    out.sum_sq += slab.part.sum_sq;
    out.met = out.met && slab.part.met;
  }
  return std::optional<Corrected>(std::move(out));
}

// One rank candidate's cores with their per-core exponents.
struct RankCandidate {
  TtCores tt;
  std::vector<int8_t> exponents;
  double top_sensitivity = 1.0;
};

struct Trial {
  std::vector<uint8_t> payload;  // empty: infeasible
  int64_t corrections = 0;
  size_t size() const { return payload.empty() ? std::numeric_limits<size_t>::max() : payload.size(); }
};

// The payload of one candidate at search position j; infeasible when the bound cannot be met.
// A correction costs at least this many bits; a trial with more corrections than the best
// payload so far could hold at that rate is abandoned.
constexpr double kMinBitsPerCorrection = 2.0;

Result<Trial> trial(const RankCandidate& c, const Input& in, const TtBound& bound, int j, size_t best_size,
                    int threads) {
  const size_t max_corrections =
      best_size == std::numeric_limits<size_t>::max()
          ? best_size
          : static_cast<size_t>(8.0 * static_cast<double>(best_size) / kMinBitsPerCorrection);
  Trial t;
  const double u = bound.value * std::exp2(0.25 * j);
  const double base = std::clamp(u / c.top_sensitivity, 1e-30, 1e30);
  auto q = tt_quantize(c.tt, static_cast<float>(base), c.exponents);
  if (!q.is_ok()) return t;
  const TtCores dq = q->dequantize();
  const TtView view = dq.view();
  // max-abs: correct every voxel beyond the bound. rmse: correct voxels beyond 3x the bound,
  // then the sum of squares decides.
  const double threshold = bound.kind == TtBoundKind::kMaxAbs ? bound.value : 3.0 * bound.value;
  float step = static_cast<float>(kCorrectionStepOfBound * threshold);
  for (int retry = 0; retry < kCorrectionRetries; ++retry, step *= 0.5f) {
    if (!(step > 0.0f)) return t;
    CSPZ_ASSIGN_OR_RETURN(const std::optional<Corrected> corrected,
                          correct(view, in, threshold, step, max_corrections, threads));
    if (!corrected) return t;
    if (bound.kind == TtBoundKind::kMaxAbs && !corrected->met) continue;
    if (bound.kind == TtBoundKind::kRmse) {
      const double n = static_cast<double>(std::max<int64_t>(in.free_voxels, 1));
      if (!(std::sqrt(corrected->sum_sq / n) <= bound.value)) return t;
    }
    t.corrections = static_cast<int64_t>(corrected->corrections.index.size());
    write_tt_payload(*q, corrected->corrections, &t.payload);
    return t;
  }
  return t;
}

// The smallest payload of one candidate over the step positions: from j = 0 down until a trial
// is feasible, then down or up while the payload shrinks. Trials are abandoned once they
// cannot beat best_so_far.
Result<Trial> best_step(const RankCandidate& c, const Input& in, const TtBound& bound, size_t best_so_far,
                        int threads) {
  int j = 0;
  CSPZ_ASSIGN_OR_RETURN(Trial best, trial(c, in, bound, j, best_so_far, threads));
  while (best.payload.empty() && j > -kFeasibleSearchLimit) {
    CSPZ_ASSIGN_OR_RETURN(best, trial(c, in, bound, --j, best_so_far, threads));
  }
  if (best.payload.empty()) return best;
  for (int direction : {+1, -1}) {
    int k = j;
    for (int s = 0; s < kStepSearchLimit; ++s) {
      k += direction;
      CSPZ_ASSIGN_OR_RETURN(Trial t, trial(c, in, bound, k, std::min(best_so_far, best.size()), threads));
      if (t.size() >= best.size()) break;
      best = std::move(t);
      j = k;
    }
  }
  return best;
}

RankCandidate candidate_of(TtCores tt) {
  RankCandidate c;
  const std::vector<double> sensitivity = tt_core_sensitivities(tt);
  c.exponents = tt_exponents_for(sensitivity);
  double top = 0.0;
  for (double s : sensitivity) top = std::max(top, s);
  c.top_sensitivity = top > 0.0 ? top : 1.0;
  c.tt = std::move(tt);
  return c;
}

// Whether some voxel is forbidden and every forbidden voxel's value is finite.
bool defined_where_forbidden(std::span<const float> values, std::span<const uint8_t> forbidden) {
  bool any = false;
  for (size_t i = 0; i < values.size(); ++i) {
    if (!forbidden[i]) continue;
    if (!std::isfinite(values[i])) return false;
    any = true;
  }
  return any;
}

}  // namespace

Result<TtEncoding> encode_tt_field(int rank, const Coord& shape, std::span<const float> values,
                                   std::span<const uint8_t> forbidden, const TtBound& bound,
                                   const TtEncodeOptions& options) {
  if (!(bound.value > 0.0) || !std::isfinite(bound.value)) return Status::invalid_argument("tt: the bound must be > 0");
  if (rank < 1 || rank > kMaxRank) return Status::invalid_argument("tt: rank outside [1, 8]");
  int64_t voxels = 1;
  for (int a = 0; a < rank; ++a) voxels *= shape[a];
  if (values.size() != static_cast<size_t>(voxels) || forbidden.size() != values.size()) {
    return Status::invalid_argument("tt: field and mask sizes differ from the grid");
  }
  Input in{rank, shape, values, forbidden, 0};
  for (size_t i = 0; i < values.size(); ++i) {
    if (forbidden[i]) continue;
    if (!std::isfinite(values[i])) return Status::invalid_argument("tt: a free voxel is not finite");
    ++in.free_voxels;
  }
  TtEncoding out;
  out.free_voxels = in.free_voxels;
  if (in.free_voxels == 0) return out;

  const double scale = bound.value * std::sqrt(static_cast<double>(voxels));
  std::vector<double> factors = options.drop_factors;
  std::sort(factors.begin(), factors.end());
  if (factors.empty()) factors.push_back(1.0);
  TtSvdOptions svd;
  svd.drop_below = factors.front() * scale;
  svd.max_bond = options.max_bond;
  svd.fill_rounds = options.fill_rounds;
  svd.threads = options.threads;
  CSPZ_ASSIGN_OR_RETURN(const TtCores fine, tt_svd(rank, shape, values, forbidden, svd));

  Trial best;
  // The candidates rounded from one fine TT, until two in a row do not improve on the best.
  const auto search = [&](const TtCores& from) -> Status {
    int worse_in_a_row = 0;
    int last_bond[kMaxRank + 1] = {};
    for (size_t f = 0; f < factors.size(); ++f) {
      TtCores tt = f == 0 ? from : tt_round(from, factors[f] * scale, options.max_bond);
      // A candidate with the bonds of the one before gives the same payloads: skip it.
      if (f > 0 && std::equal(tt.bond, tt.bond + rank + 1, last_bond)) continue;
      std::copy(tt.bond, tt.bond + rank + 1, last_bond);
      CSPZ_ASSIGN_OR_RETURN(Trial t, best_step(candidate_of(std::move(tt)), in, bound, best.size(), options.threads));
      if (t.size() < best.size()) {
        best = std::move(t);
        worse_in_a_row = 0;
      } else if (++worse_in_a_row >= 2) {
        break;
      }
    }
    return Status::ok();
  };
  CSPZ_RETURN_IF_ERROR(search(fine));
  // Where the field is defined at the forbidden voxels too, its own values there may be what
  // makes it low-rank: imputation at a loose bound's thresholds replaces them by a coarse TT's
  // and can raise the ranks. So the TT of the field as given competes as well.
  if (defined_where_forbidden(values, forbidden)) {
    svd.fill_rounds = 0;
    CSPZ_ASSIGN_OR_RETURN(const TtCores given, tt_svd(rank, shape, values, forbidden, svd));
    CSPZ_RETURN_IF_ERROR(search(given));
  }
  if (best.payload.empty()) return Status::internal("tt: no candidate met the bound");

  // The figures, from the payload as a decoder reads it.
  TtDecoded decoded;
  CSPZ_RETURN_IF_ERROR(decode_tt_payload(best.payload, rank, shape, &decoded));
  double max_abs = 0.0, sum_sq = 0.0;
  for_each_tt_value(decoded.view(), [&](int64_t flat, double value) {
    const auto i = static_cast<size_t>(flat);
    if (forbidden[i]) return;
    const double e = static_cast<double>(static_cast<float>(value)) - values[i];
    max_abs = std::max(max_abs, std::abs(e));
    sum_sq += e * e;
  });
  out.payload = std::move(best.payload);
  for (int k = 0; k <= rank; ++k) out.bond[k] = decoded.header.bond[k];
  out.parameters = decoded.header.total_core_entries();
  out.corrections = decoded.header.corrections;
  out.max_abs_error = max_abs;
  out.rmse = std::sqrt(sum_sq / static_cast<double>(in.free_voxels));
  const bool met = bound.kind == TtBoundKind::kMaxAbs ? max_abs <= bound.value : out.rmse <= bound.value;
  if (!met) return Status::internal("tt: the decoded payload misses the bound the search met");
  return out;
}

}  // namespace cspz::detail
