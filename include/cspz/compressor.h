// Compressing a field with the block DCT codec (doc/codec.md): the options, the rate control
// modes, and the two ways in: a whole SampledSpace in memory, or a stream of blocks in
// ascending order (from the sampler or a raw file) with memory bounded by the blocks in flight.
//
// Output goes to a BlockSink one block at a time, in ascending block order, and is
// byte-identical for any thread count. The section parameters a decoder needs travel as
// FieldCodecParams (stored as JSON in the container's section metadata).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "cspz/container.h"
#include "cspz/field.h"
#include "cspz/fill.h"
#include "cspz/grid.h"
#include "cspz/status.h"

namespace cspz {

// The field codec's name and bitstream version, kept apart from the library version.
inline constexpr const char* kDctCodecName = "dct";
// 2: mirror contexts in the coefficient stream, and blocks decoded through the coefficient tree
// (whose float sums differ from version 1's dense passes in rounding). doc/codec.md.
inline constexpr int kDctCodecVersion = 2;

enum class RateMode {
  kThreshold,    // value T: the paper's knob, in 1/255ths of max|field| (doc/codec.md)
  kMaxError,     // value E: max |error| / max|field| <= E on every free voxel (a guarantee)
  kMaxAbsError,  // value A: max |error| <= A on every free voxel, in field units (a guarantee)
  kRmse,         // value R: sqrt(mean error^2 over free voxels) / max|field| <= R (a guarantee)
  kTargetBytes,  // value N: the largest uniform step whose blocks fit in N bytes (in memory only)
};

struct RateControl {
  RateMode mode = RateMode::kMaxError;
  double value = 1e-3;
};

enum class QuantizerNorm { kL1, kL2, kLInf };

// The frequency norm's name on the command line: "1", "2", "inf".
Result<QuantizerNorm> parse_quantizer_norm(const std::string& name);
const char* quantizer_norm_name(QuantizerNorm norm);

// What a decoder needs besides the tiling: fixed for the whole field.
struct FieldCodecParams {
  int codec_version = kDctCodecVersion;
  double slope = 0.0;  // Q(k) = step * (1 + slope * ||k||_p)
  QuantizerNorm norm = QuantizerNorm::kL2;
  double normalisation = 0.0;  // max |field| over free voxels (errors are relative to it)

  // {"codec_version":2,"slope":0,"norm":"2","normalisation":12.5}
  std::string to_json() const;
  static Result<FieldCodecParams> from_json(const std::string& json);
};

// Which codec writes the field.
enum class FieldCodec {
  kDct,   // the block DCT (doc/codec.md)
  kTt,    // the tensor train, the whole grid as one block (doc/tt.md); every rate mode but kThreshold
  kAuto,  // both, keeping the smaller field section (tt on a tie); the DCT alone where tt cannot
          // serve the options (kThreshold, block edges other than the whole axes)
};

// "dct", "tt", "auto".
Result<FieldCodec> parse_field_codec(std::string_view name);
const char* field_codec_name(FieldCodec codec);

// Block edges used when none is given (chosen from bench/codec_vs_zfp's block-edge table).
// 0 means "the whole axis".
inline constexpr int64_t kDefaultBlockEdge = 0;
// The default layout (no block edge given) makes every axis whole while the grid holds at most
// this many voxels (the 6-joint inchworm's 47 million); a larger grid is cut as
// BlockTiling::halving_edges cuts it, because the encoder of a block takes about 25 bytes a voxel
// while it searches (a whole-axis 7-joint block, 894 million voxels, would take 22 GB).
inline constexpr int64_t kMaxDefaultBlockVoxels = int64_t{1} << 26;

struct CompressOptions {
  // One edge per axis, or one edge for every axis, each in [1, samples]. Empty: the default
  // (whole axes, kDefaultBlockEdge, up to kMaxDefaultBlockVoxels).
  std::vector<int64_t> block_edge;
  double slope = 0.0;
  QuantizerNorm norm = QuantizerNorm::kL2;
  // A coefficient whose |c| / Q(k) is below this rounds to 0 (0.5: plain rounding).
  double dead_zone = 0.5;
  RateControl rate;
  // How forbidden voxels of mixed blocks are filled before the transform (cspz/fill.h).
  // Biharmonic: fewer bytes than harmonic on the sampled maps (BENCHMARKS.md, "Fill choice").
  // Empty ("--fill keep"): the values the source gave at forbidden voxels are coded as they
  // are (a sampled robot's field is defined there, and is smoother than any fill); a block
  // with a non-finite forbidden value is filled biharmonically instead.
  std::optional<FillMethod> fill = FillMethod::kBiharmonic;
  int threads = 0;  // 0: every core
  // compress_field only: the streaming compressor is the DCT's.
  FieldCodec codec = FieldCodec::kDct;
};

// Checks the options against a grid: rate value > 0 (an integer >= 1 for target bytes), block
// edges in [1, samples] and one or rank of them, dead zone in [0.5, 4], slope
// in [0, 1e6]. The message names the bad option.
Status validate_options(const Grid& grid, const CompressOptions& options);
// The tiling the options ask for. REQUIRES: validate_options(grid, options) is ok.
Result<BlockTiling> tiling_for(const Grid& grid, const CompressOptions& options);

class BlockSink {
 public:
  virtual ~BlockSink() = default;
  // Receives each block's bytes once, in ascending block order (empty for a block without a
  // free voxel).
  virtual Status put_block(int64_t block, std::span<const uint8_t> bytes) = 0;
};

// A BlockSink that appends each block to a container's field section.
// REQUIRES: the writer outlives the sink.
class FieldSectionSink final : public BlockSink {
 public:
  explicit FieldSectionSink(ContainerWriter& writer) : writer_(writer) {}
  Status put_block(int64_t block, std::span<const uint8_t> bytes) override {
    return writer_.append_block(Section::kField, block, bytes);
  }

 private:
  ContainerWriter& writer_;
};

// A BlockSink that counts the bytes it is handed and keeps none: for sizing runs.
class CountingBlockSink final : public BlockSink {
 public:
  Status put_block(int64_t, std::span<const uint8_t> bytes) override {
    total += static_cast<int64_t>(bytes.size());
    return Status::ok();
  }
  int64_t total = 0;
};

struct CompressStats {
  int64_t blocks = 0;
  int64_t empty_blocks = 0;   // no free voxel
  int64_t raw_blocks = 0;     // stored as floats: no step met the bound
  int64_t payload_bytes = 0;  // the sum of the blocks' bytes
  int64_t free_voxels = 0;
  double max_abs_error = 0.0;  // over free voxels, measured by decoding every block
  double rmse = 0.0;
  double max_abs_free = 0.0;  // max |field| over free voxels
};

struct CompressResult {
  BlockTiling tiling;
  FieldCodecParams params;  // the DCT's; for tt only the normalisation is set
  CompressStats stats;
  std::string codec = kDctCodecName;  // the field section's codec name
  std::string codec_params;           // the field section's parameters, JSON text (doc/format.md)
  std::vector<int> ranks;             // tt: the bond ranks r_1 .. r_{n-1}; empty for the DCT
};

// Compresses the field of `space` (validated) with options.codec; the forbidden voxels' values
// are don't-care (NaN allowed for tt).
Result<CompressResult> compress_field(const SampledSpace& space, const CompressOptions& options, BlockSink& sink);

// Compresses blocks handed over one by one in ascending order, on `threads` workers.
// Normalisation when streaming: block b's tolerance for kMaxError / kRmse / kThreshold uses the
// largest max|field| over free voxels of blocks 0..b, a lower bound of the global one, so the
// guarantee holds against the global figure (doc/codec.md). kTargetBytes is not available.
class StreamingFieldCompressor {
 public:
  static Result<std::unique_ptr<StreamingFieldCompressor>> make(const Grid& grid, const CompressOptions& options,
                                                                BlockSink& sink);
  ~StreamingFieldCompressor();

  const BlockTiling& tiling() const;
  // One block's voxels (block-local C order) and forbidden flags (1 = forbidden). Blocks must
  // come in ascending order, each once. May wait while `threads` blocks are in flight.
  Status consume(int64_t block, std::span<const float> values, std::span<const uint8_t> forbidden);
  // Waits for every block; an error when a block is missing.
  Result<CompressResult> finish();

 private:
  class Impl;
  explicit StreamingFieldCompressor(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace cspz
