#include "codec/block_encoder.h"

#include <algorithm>
#include <cmath>

#include "codec/dct.h"

namespace cspz::detail {

namespace {

constexpr int kBisections = 7;        // the step ends within 2^(1/128) of the largest passing one
constexpr int kMaxBracketSteps = 60;  // factor 2 each: from any start to any float step
}  // namespace

void BlockEncoder::measure(const QuantizedBlock& block, BlockErrorStats* stats) {
  const size_t n = values_.size();
  decoded_.resize(n);
  reconstruct_block(qs_, rank_, shape_, block, decoded_, &reconstruct_);
  double max_err = 0.0, sse = 0.0, max_val = 0.0;
  int64_t free = 0;
  for (size_t i = 0; i < n; ++i) {
    if (forbidden_[i]) continue;
    const double e = static_cast<double>(decoded_[i]) - static_cast<double>(values_[i]);
    max_err = std::max(max_err, std::abs(e));
    sse += e * e;
    max_val = std::max(max_val, std::abs(static_cast<double>(values_[i])));
    ++free;
  }
  *stats = {free, max_err, sse, max_val};
}

bool BlockEncoder::try_step(double step, double dead_zone) {
  Coord box{};
  if (!quantize(qs_, rank_, shape_, coefs_, step, dead_zone, q_full_, &box)) return false;
  const bool any = box[0] != 0;
  trial_.step = static_cast<float>(step);
  if (!any) {
    trial_.kind = BlockKind::kMeanOnly;
  } else {
    trial_.kind = BlockKind::kCoefficients;
    for (int a = rank_; a < kMaxRank; ++a) box[a] = 1;
    trial_.box = box;
    trial_.q.assign_dense(rank_, box, shape_, q_full_);
  }
  measure(trial_, &trial_stats_);
  return true;
}

bool BlockEncoder::meets(const BlockTarget& target) const {
  switch (target.bound) {
    case BlockBound::kMaxAbsError:
      return trial_stats_.max_abs_error <= target.value;
    case BlockBound::kMeanSquare:
      return trial_stats_.sum_sq_error <= target.value * static_cast<double>(trial_stats_.free_voxels);
    case BlockBound::kFixedStep:
      return true;
  }
  return false;
}

Status BlockEncoder::encode(const QuantizerShape& qs, int rank, const Coord& shape, std::span<const float> values,
                            std::span<const uint8_t> forbidden, const BlockTarget& target, std::vector<uint8_t>* bytes,
                            BlockErrorStats* stats) {
  qs_ = qs;
  rank_ = rank;
  shape_ = shape;
  for (int a = rank; a < kMaxRank; ++a) shape_[a] = 1;
  values_ = values;
  forbidden_ = forbidden;
  const size_t n = values.size();
  bytes->clear();

  double sum = 0.0;
  int64_t free = 0;
  for (size_t i = 0; i < n; ++i) {
    if (forbidden[i]) continue;
    sum += values[i];
    ++free;
  }
  if (free == 0) {
    *stats = {};
    return Status::ok();
  }
  const float mean = static_cast<float>(sum / static_cast<double>(free));
  trial_.mean = mean;
  coefs_.resize(n);
  pass_.resize(n);
  q_full_.resize(n);
  for (size_t i = 0; i < n; ++i) coefs_[i] = static_cast<double>(values[i]) - static_cast<double>(mean);
  dct_forward<double>(rank, shape_, coefs_, pass_);

  // Steps are float in the payload: every trial uses a step that is exactly a float.
  auto as_float = [](double s) { return static_cast<double>(static_cast<float>(s)); };
  bool found = false;
  if (target.bound == BlockBound::kFixedStep) {
    found = try_step(as_float(target.value), target.dead_zone);
    best_ = trial_;
  } else {
    // Start where plain rounding of every coefficient would just meet the bound.
    double lo = 0.0, hi = 0.0;
    double s = as_float(target.bound == BlockBound::kMaxAbsError ? target.value : std::sqrt(12.0 * target.value));
    if (!(s > 0.0)) s = 1.0;  // a zero bound: only an exact block passes, whatever the step
    for (int i = 0; i < kMaxBracketSteps && s > 0.0 && std::isfinite(s); ++i) {
      const bool ok = try_step(s, target.dead_zone) && meets(target);
      if (ok) {
        lo = s;
        best_ = trial_;
        found = true;
        if (hi > 0.0 || trial_.kind == BlockKind::kMeanOnly) break;  // a larger step only drops more
        s = as_float(s * 2.0);
      } else {
        hi = s;
        if (found) break;
        s = as_float(s * 0.5);
      }
    }
    for (int i = 0; found && hi > 0.0 && i < kBisections; ++i) {
      const double mid = as_float(std::sqrt(lo * hi));
      if (mid <= lo || mid >= hi) break;
      if (try_step(mid, target.dead_zone) && meets(target)) {
        lo = mid;
        best_ = trial_;
      } else {
        hi = mid;
      }
    }
  }
  if (!found) {
    best_.kind = BlockKind::kRaw;
    best_.raw.assign(values.begin(), values.end());
  }

  write_block_payload(rank, best_, bytes);
  if (found && bytes->size() > 1 + 4 * n) {  // raw is exact and, here, smaller
    best_.kind = BlockKind::kRaw;
    best_.raw.assign(values.begin(), values.end());
    bytes->clear();
    write_block_payload(rank, best_, bytes);
  }
  // Decode what will be stored, and measure that.
  QuantizedBlock parsed;
  CSPZ_RETURN_IF_ERROR(
      read_block_payload(rank, shape_, *bytes, &parsed).with_context("internal: re-reading a block just encoded"));
  measure(parsed, stats);
  const bool bounded = target.bound != BlockBound::kFixedStep;
  if (bounded && found) {
    trial_stats_ = *stats;
    if (!meets(target)) return Status::internal("a block's decoded payload misses the bound its trial met");
  }
  return Status::ok();
}

}  // namespace cspz::detail
