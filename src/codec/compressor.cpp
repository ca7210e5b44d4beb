// The compress API: options, the streaming compressor and the in-memory front end.
#include "cspz/compressor.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "codec/block_pipeline.h"
#include "codec/dct_field_decoder.h"
#include "codec/log_bisection.h"
#include "codec/rate_control.h"
#include "codec/tt_compress.h"
#include "core/thread_count.h"

namespace cspz {

namespace {

// kTargetBytes: bisection over log(step) from [1e-7, 1e12] x max|field| until the bracket is
// within 1%: about 12 compressions of the field.
constexpr int kTargetBisections = 20;
constexpr double kTargetStepRatio = 1.01;

}  // namespace

Status validate_options(const Grid& grid, const CompressOptions& o) {
  const double v = o.rate.value;
  if (!(v > 0.0) || !std::isfinite(v)) {
    return Status::invalid_argument("CompressOptions::rate: the value must be a positive number, got " +
                                    std::to_string(v));
  }
  if (o.rate.mode == RateMode::kTargetBytes && (v < 1.0 || v != std::floor(v))) {
    return Status::invalid_argument("CompressOptions::rate: target bytes must be a whole number of bytes >= 1");
  }
  const size_t n = o.block_edge.size();
  if (n != 0 && n != 1 && n != static_cast<size_t>(grid.rank())) {
    return Status::invalid_argument("CompressOptions::block_edge needs 1 or " + std::to_string(grid.rank()) +
                                    " edges, got " + std::to_string(n));
  }
  for (size_t i = 0; i < n; ++i) {
    for (int a = 0; a < grid.rank(); ++a) {
      if (n != 1 && static_cast<size_t>(a) != i) continue;
      const int64_t e = o.block_edge[i];
      if (e < 1 || e > grid.axis(a).samples) {
        return Status::invalid_argument("CompressOptions::block_edge " + std::to_string(e) + " on axis " +
                                        std::to_string(a) + " outside [1, " + std::to_string(grid.axis(a).samples) +
                                        "]");
      }
    }
  }
  if (!(o.dead_zone >= 0.5 && o.dead_zone <= 4.0))
    return Status::invalid_argument("CompressOptions::dead_zone outside [0.5, 4]");
  if (!(o.slope >= 0.0 && o.slope <= 1e6)) return Status::invalid_argument("CompressOptions::slope outside [0, 1e6]");
  if (o.threads < 0) return Status::invalid_argument("CompressOptions::threads must be >= 0");
  return Status::ok();
}

Result<BlockTiling> tiling_for(const Grid& grid, const CompressOptions& o) {
  std::vector<int64_t> edge = BlockTiling::halving_edges(grid, kMaxDefaultBlockVoxels);
  for (int a = 0; a < grid.rank() && !o.block_edge.empty(); ++a) {
    int64_t e = o.block_edge[o.block_edge.size() == 1 ? 0 : static_cast<size_t>(a)];
    if (e == kDefaultBlockEdge) e = grid.axis(a).samples;
    edge[static_cast<size_t>(a)] = std::min<int64_t>(e, grid.axis(a).samples);
  }
  CSPZ_ASSIGN_OR_RETURN(BlockTiling tiling, BlockTiling::make(grid, edge));
  CSPZ_RETURN_IF_ERROR(detail::check_dct_edges(tiling, "CompressOptions::block_edge"));
  return tiling;
}

// The block compressor behind StreamingFieldCompressor, also run directly by compress_field.
class FieldBlockStream {
 public:
  FieldBlockStream(const Grid& grid, BlockTiling tiling, const CompressOptions& options, BlockSink& sink,
                   std::optional<double> fixed_normalisation, double fixed_step)
      : tiling_(std::move(tiling)),
        options_(options),
        sink_(sink),
        fixed_normalisation_(fixed_normalisation),
        fixed_step_(fixed_step),
        pipeline_(detail::quantizer_shape(options), options.fill, grid.rank(), detail::threads_to_use(options.threads),
                  [this](int64_t block, const detail::BlockOutcome& o) { return emit(block, o); }) {
    result_.tiling = tiling_;
    result_.params.slope = options.slope;
    result_.params.norm = options.norm;
  }

  const BlockTiling& tiling() const { return tiling_; }

  Status consume(int64_t block, std::span<const float> values, std::span<const uint8_t> forbidden) {
    if (block != next_block_) {
      return Status::invalid_argument("field block " + std::to_string(block) + " arrived; expected block " +
                                      std::to_string(next_block_));
    }
    const int64_t n = tiling_.block_voxels(block);
    if (values.size() != static_cast<size_t>(n) || forbidden.size() != static_cast<size_t>(n)) {
      return Status::invalid_argument("field block " + std::to_string(block) + " has the wrong voxel count");
    }
    ++next_block_;
    double block_max = 0.0;
    for (size_t i = 0; i < values.size(); ++i) {
      if (!forbidden[i]) block_max = std::max(block_max, std::abs(static_cast<double>(values[i])));
    }
    running_max_ = std::max(running_max_, block_max);
    detail::BlockJob job;
    job.block = block;
    job.shape = tiling_.block_shape(block);
    job.values.assign(values.begin(), values.end());
    job.forbidden.assign(forbidden.begin(), forbidden.end());
    job.target = detail::block_target(options_, fixed_normalisation_.value_or(running_max_), n, fixed_step_);
    return pipeline_.submit(std::move(job));
  }

  Result<CompressResult> finish() {
    CSPZ_RETURN_IF_ERROR(pipeline_.finish());
    if (next_block_ != tiling_.block_count()) {
      return Status::invalid_argument("the field stream ended after " + std::to_string(next_block_) + " of " +
                                      std::to_string(tiling_.block_count()) + " blocks");
    }
    CompressStats& s = result_.stats;
    s.blocks = tiling_.block_count();
    s.rmse = s.free_voxels > 0 ? std::sqrt(sum_sq_ / static_cast<double>(s.free_voxels)) : 0.0;
    s.max_abs_free = running_max_;
    result_.params.normalisation = fixed_normalisation_.value_or(running_max_);
    result_.codec_params = result_.params.to_json();
    return result_;
  }

 private:
  Status emit(int64_t block, const detail::BlockOutcome& o) {
    CompressStats& s = result_.stats;
    if (o.bytes.empty()) ++s.empty_blocks;
    if (!o.bytes.empty() && o.bytes[0] == static_cast<uint8_t>(detail::BlockKind::kRaw)) ++s.raw_blocks;
    s.payload_bytes += static_cast<int64_t>(o.bytes.size());
    s.free_voxels += o.stats.free_voxels;
    s.max_abs_error = std::max(s.max_abs_error, o.stats.max_abs_error);
    sum_sq_ += o.stats.sum_sq_error;
    return sink_.put_block(block, o.bytes);
  }

  BlockTiling tiling_;
  CompressOptions options_;
  BlockSink& sink_;
  std::optional<double> fixed_normalisation_;
  double fixed_step_;
  CompressResult result_;
  double running_max_ = 0.0;
  double sum_sq_ = 0.0;
  int64_t next_block_ = 0;
  detail::BlockPipeline pipeline_;  // last: its workers stop before the members above go
};

class StreamingFieldCompressor::Impl final : public FieldBlockStream {
 public:
  using FieldBlockStream::FieldBlockStream;
};

StreamingFieldCompressor::StreamingFieldCompressor(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
StreamingFieldCompressor::~StreamingFieldCompressor() = default;

Result<std::unique_ptr<StreamingFieldCompressor>> StreamingFieldCompressor::make(const Grid& grid,
                                                                                 const CompressOptions& options,
                                                                                 BlockSink& sink) {
  CSPZ_RETURN_IF_ERROR(validate_options(grid, options));
  if (options.rate.mode == RateMode::kTargetBytes) {
    return Status::invalid_argument(
        "CompressOptions::rate: target bytes needs the whole field in memory (a raw file), not a stream");
  }
  CSPZ_ASSIGN_OR_RETURN(BlockTiling tiling, tiling_for(grid, options));
  return std::unique_ptr<StreamingFieldCompressor>(
      new StreamingFieldCompressor(std::make_unique<Impl>(grid, std::move(tiling), options, sink, std::nullopt, 0.0)));
}

const BlockTiling& StreamingFieldCompressor::tiling() const { return impl_->tiling(); }

Status StreamingFieldCompressor::consume(int64_t block, std::span<const float> values,
                                         std::span<const uint8_t> forbidden) {
  return impl_->consume(block, values, forbidden);
}

Result<CompressResult> StreamingFieldCompressor::finish() { return impl_->finish(); }

namespace {

// One pass over a space in memory with a known normalisation.
Result<CompressResult> compress_pass(const SampledSpace& space, const BlockTiling& tiling,
                                     const CompressOptions& options, double normalisation, double fixed_step,
                                     BlockSink& sink) {
  FieldBlockStream impl(space.grid, tiling, options, sink, normalisation, fixed_step);
  std::vector<float> values;
  std::vector<uint8_t> forbidden;
  for (int64_t b = 0; b < tiling.block_count(); ++b) {
    const IndexBox box = tiling.block_box(b);
    values.resize(static_cast<size_t>(tiling.block_voxels(b)));
    forbidden.resize(values.size());
    copy_box_out(space.grid, box, space.field.data(), values.data());
    copy_box_out(space.grid, box, space.forbidden.data(), forbidden.data());
    CSPZ_RETURN_IF_ERROR(impl.consume(b, values, forbidden));
  }
  return impl.finish();
}

// Keeps every block's bytes, for compress_field_auto to replay the codec it keeps.
class KeptBlocks final : public BlockSink {
 public:
  Status put_block(int64_t block, std::span<const uint8_t> bytes) override {
    blocks.emplace_back(block, std::vector<uint8_t>(bytes.begin(), bytes.end()));
    return Status::ok();
  }
  Status replay(BlockSink& sink) const {
    for (const auto& [block, bytes] : blocks) CSPZ_RETURN_IF_ERROR(sink.put_block(block, bytes));
    return Status::ok();
  }
  std::vector<std::pair<int64_t, std::vector<uint8_t>>> blocks;
};

// The largest uniform step (as a float) whose blocks fit in `target` bytes.
Result<double> step_for_target(const SampledSpace& space, const BlockTiling& tiling, const CompressOptions& options,
                               double normalisation) {
  const double target = options.rate.value;
  auto bytes_at = [&](double step) -> Result<int64_t> {
    CountingBlockSink count;
    CSPZ_RETURN_IF_ERROR(compress_pass(space, tiling, options, normalisation, step, count).status());
    return count.total;
  };
  const double scale = normalisation > 0.0 ? normalisation : 1.0;
  // Every coefficient rounds to 0 at a step far above the field's largest coefficient.
  const double hi = scale * 1e12;
  CSPZ_ASSIGN_OR_RETURN(int64_t smallest, bytes_at(hi));
  if (static_cast<double>(smallest) > target) {
    return Status::invalid_argument(
        "CompressOptions::rate: target bytes " + std::to_string(static_cast<int64_t>(target)) +
        " is below the smallest encoding of this field (" + std::to_string(smallest) + " bytes of blocks)");
  }
  const double lo = scale * 1e-7;
  CSPZ_ASSIGN_OR_RETURN(int64_t finest, bytes_at(lo));
  if (static_cast<double>(finest) <= target) return lo;
  // bytes_at(lo) > target >= bytes_at(hi).
  return detail::bisect_log(lo, hi, kTargetBisections, kTargetStepRatio, [&](double step) -> Result<bool> {
    CSPZ_ASSIGN_OR_RETURN(const int64_t b, bytes_at(step));
    return static_cast<double>(b) <= target;
  });
}

Result<CompressResult> compress_field_dct(const SampledSpace& space, const CompressOptions& options, BlockSink& sink) {
  CSPZ_ASSIGN_OR_RETURN(BlockTiling tiling, tiling_for(space.grid, options));
  const double normalisation = space.max_abs_free();
  double step = 0.0;
  if (options.rate.mode == RateMode::kTargetBytes) {
    CSPZ_ASSIGN_OR_RETURN(step, step_for_target(space, tiling, options, normalisation));
  }
  return compress_pass(space, tiling, options, normalisation, step, sink);
}

// Both codecs into memory; the smaller field section goes to `sink` (tt on a tie).
Result<CompressResult> compress_field_auto(const SampledSpace& space, const CompressOptions& options, BlockSink& sink) {
  if (!tt_serves(space.grid, options).is_ok()) return compress_field_dct(space, options, sink);
  KeptBlocks tt_blocks, dct_blocks;
  CSPZ_ASSIGN_OR_RETURN(const TtCompressResult tt, compress_field_tt(space, options, tt_blocks));
  CSPZ_ASSIGN_OR_RETURN(CompressResult dct, compress_field_dct(space, options, dct_blocks));
  if (dct.stats.payload_bytes < tt.stats.payload_bytes) {
    CSPZ_RETURN_IF_ERROR(dct_blocks.replay(sink));
    return dct;
  }
  CSPZ_RETURN_IF_ERROR(tt_blocks.replay(sink));
  return compress_result_of(tt);
}

}  // namespace

Result<CompressResult> compress_field(const SampledSpace& space, const CompressOptions& options, BlockSink& sink) {
  CSPZ_RETURN_IF_ERROR(space.validate());
  CSPZ_RETURN_IF_ERROR(validate_options(space.grid, options));
  switch (options.codec) {
    case FieldCodec::kDct:
      return compress_field_dct(space, options, sink);
    case FieldCodec::kTt: {
      CSPZ_ASSIGN_OR_RETURN(const TtCompressResult tt, compress_field_tt(space, options, sink));
      return compress_result_of(tt);
    }
    case FieldCodec::kAuto:
      return compress_field_auto(space, options, sink);
  }
  return Status::internal("field codec not dispatched");
}

}  // namespace cspz
