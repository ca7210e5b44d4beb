#include "codec/tt_compress.h"

#include <cmath>

#include "codec/log_bisection.h"
#include "codec/tt_encoder.h"

namespace cspz {

namespace {

// kTargetBytes: the max-abs bound is bisected in log space over [1e-7, 1] x max|field| until
// the bracket is within this ratio.
constexpr double kTargetBoundRatio = 1.02;
constexpr int kTargetBisections = 24;

Result<detail::TtEncoding> encode(const SampledSpace& s, const detail::TtBound& bound, int threads) {
  const Grid& g = s.grid;
  detail::TtEncodeOptions options;
  options.threads = threads;
  return detail::encode_tt_field(g.rank(), g.shape(), s.field, s.forbidden, bound, options);
}

Result<detail::TtEncoding> encode_for_target(const SampledSpace& s, double target, double scale, int threads) {
  auto at = [&](double bound) { return encode(s, {detail::TtBoundKind::kMaxAbs, bound}, threads); };
  const double hi = scale;
  CSPZ_ASSIGN_OR_RETURN(detail::TtEncoding coarsest, at(hi));
  if (static_cast<double>(coarsest.payload.size()) > target) {
    return Status::invalid_argument(
        "CompressOptions::rate: target bytes " + std::to_string(static_cast<int64_t>(target)) +
        " is below the smallest tt encoding of this field (" + std::to_string(coarsest.payload.size()) + " bytes)");
  }
  const double lo = scale * 1e-7;
  CSPZ_ASSIGN_OR_RETURN(detail::TtEncoding finest, at(lo));
  if (static_cast<double>(finest.payload.size()) <= target) return finest;
  // The encoding at lo exceeds the target; `best` is the one at the search's hi, which fits.
  detail::TtEncoding best = std::move(coarsest);
  const auto fits = [&](double bound) -> Result<bool> {
    CSPZ_ASSIGN_OR_RETURN(detail::TtEncoding e, at(bound));
    if (static_cast<double>(e.payload.size()) > target) return false;
    best = std::move(e);
    return true;
  };
  CSPZ_RETURN_IF_ERROR(detail::bisect_log(lo, hi, kTargetBisections, kTargetBoundRatio, fits).status());
  return best;
}

}  // namespace

Status tt_serves(const Grid& grid, const CompressOptions& options) {
  if (options.rate.mode == RateMode::kThreshold) {
    return Status::invalid_argument(
        "CompressOptions::rate: the threshold mode is the dct codec's (CompressOptions::codec)");
  }
  for (size_t i = 0; i < options.block_edge.size(); ++i) {
    for (int a = 0; a < grid.rank(); ++a) {
      if (options.block_edge.size() != 1 && static_cast<size_t>(a) != i) continue;
      const int64_t e = options.block_edge[i];
      if (e != kDefaultBlockEdge && e != grid.axis(a).samples) {
        return Status::invalid_argument(
            "CompressOptions::block_edge: the tt codec stores the whole grid as one block (CompressOptions::codec)");
      }
    }
  }
  return Status::ok();
}

Result<TtCompressResult> compress_field_tt(const SampledSpace& space, const CompressOptions& options, BlockSink& sink) {
  CSPZ_RETURN_IF_ERROR(space.validate());
  CSPZ_RETURN_IF_ERROR(validate_options(space.grid, options));
  CSPZ_RETURN_IF_ERROR(tt_serves(space.grid, options));
  const Grid& g = space.grid;
  std::vector<int64_t> edges(g.shape().begin(), g.shape().begin() + g.rank());
  CSPZ_ASSIGN_OR_RETURN(BlockTiling tiling, BlockTiling::make(g, edges));
  const double normalisation = space.max_abs_free();
  const double scale = normalisation > 0.0 ? normalisation : 1.0;
  const double v = options.rate.value;
  detail::TtEncoding enc;
  switch (options.rate.mode) {
    case RateMode::kMaxError: {
      CSPZ_ASSIGN_OR_RETURN(enc, encode(space, {detail::TtBoundKind::kMaxAbs, v * scale}, options.threads));
      break;
    }
    case RateMode::kMaxAbsError: {
      CSPZ_ASSIGN_OR_RETURN(enc, encode(space, {detail::TtBoundKind::kMaxAbs, v}, options.threads));
      break;
    }
    case RateMode::kRmse: {
      CSPZ_ASSIGN_OR_RETURN(enc, encode(space, {detail::TtBoundKind::kRmse, v * scale}, options.threads));
      break;
    }
    case RateMode::kTargetBytes: {
      CSPZ_ASSIGN_OR_RETURN(enc, encode_for_target(space, v, scale, options.threads));
      break;
    }
    case RateMode::kThreshold:
      break;
  }
  CSPZ_RETURN_IF_ERROR(sink.put_block(0, enc.payload));
  TtCompressResult r;
  r.tiling = tiling;
  r.params.normalisation = normalisation;
  r.params.ranks.assign(enc.bond + 1, enc.bond + g.rank());
  CompressStats& s = r.stats;
  s.blocks = 1;
  s.empty_blocks = enc.payload.empty() ? 1 : 0;
  s.payload_bytes = static_cast<int64_t>(enc.payload.size());
  s.free_voxels = enc.free_voxels;
  s.max_abs_error = enc.max_abs_error;
  s.rmse = enc.rmse;
  s.max_abs_free = normalisation;
  for (int k = 0; k <= g.rank(); ++k) r.bond[k] = enc.bond[k];
  r.parameters = enc.parameters;
  r.corrections = enc.corrections;
  return r;
}

CompressResult compress_result_of(const TtCompressResult& tt) {
  CompressResult r;
  r.tiling = tt.tiling;
  r.params.normalisation = tt.params.normalisation;
  r.stats = tt.stats;
  r.codec = detail::kTtCodecName;
  r.codec_params = tt.params.to_json();
  r.ranks = tt.params.ranks;
  return r;
}

}  // namespace cspz
