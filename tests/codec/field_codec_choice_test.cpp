// CompressOptions::codec: tt, dct and auto through compress_field and write_map, read back by the
// Reader and checked against the closed form the field was made from; auto keeps the smaller
// field; the tt section's ranks are held to its payload.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "../container/temp_dir.h"
#include "codec/tt_compress.h"
#include "codec/tt_field_decoder.h"
#include "cspz/compressor.h"
#include "cspz/map_file.h"
#include "cspz/reader.h"

namespace cspz {
namespace {

class KeepBlocks final : public BlockSink {
 public:
  Status put_block(int64_t, std::span<const uint8_t> bytes) override {
    blocks.emplace_back(bytes.begin(), bytes.end());
    return Status::ok();
  }
  int64_t bytes() const {
    int64_t n = 0;
    for (const auto& b : blocks) n += static_cast<int64_t>(b.size());
    return n;
  }
  std::vector<std::vector<uint8_t>> blocks;
};

// sin(q1 + q2) + 0.5 cos(q3) sin(q4): a sum of products of one-joint functions (TT ranks <= 3).
double closed_form(const std::vector<double>& deg) {
  const double r = std::numbers::pi / 180.0;
  return std::sin((deg[0] + deg[1]) * r) + 0.5 * std::cos(deg[2] * r) * std::sin(deg[3] * r);
}

SampledSpace trig_space(int64_t samples, bool noisy) {
  SampledSpace s;
  s.grid = Grid::make(std::vector<Axis>(4, Axis{-90, 90, samples})).value();
  s.field.resize(static_cast<size_t>(s.grid.size()));
  s.forbidden.resize(s.field.size());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> noise(-0.05, 0.05);
  std::vector<double> deg(4);
  for (int64_t i = 0; i < s.grid.size(); ++i) {
    s.grid.angles_of(s.grid.voxel_of(i), deg);
    s.field[static_cast<size_t>(i)] = static_cast<float>(closed_form(deg) + (noisy ? noise(rng) : 0.0));
    s.forbidden[static_cast<size_t>(i)] = deg[0] + deg[3] > 100.0 ? 1 : 0;
  }
  return s;
}

CompressOptions options(FieldCodec codec, RateControl rate) {
  CompressOptions o;
  o.codec = codec;
  o.rate = rate;
  o.fill.reset();
  return o;
}

TEST(FieldCodecChoice, NamesRoundTrip) {
  for (FieldCodec c : {FieldCodec::kDct, FieldCodec::kTt, FieldCodec::kAuto}) {
    EXPECT_EQ(parse_field_codec(field_codec_name(c)).value(), c);
  }
  EXPECT_EQ(parse_field_codec("zfp").status().code(), StatusCode::kInvalidArgument);
}

TEST(FieldCodecChoice, AutoKeepsTheSmallerFieldOfTheTwo) {
  for (bool noisy : {false, true}) {
    const SampledSpace s = trig_space(11, noisy);
    const RateControl rate{RateMode::kMaxAbsError, noisy ? 2e-2 : 1e-4};
    KeepBlocks tt, dct, chosen;
    const CompressResult t = compress_field(s, options(FieldCodec::kTt, rate), tt).value();
    const CompressResult d = compress_field(s, options(FieldCodec::kDct, rate), dct).value();
    const CompressResult a = compress_field(s, options(FieldCodec::kAuto, rate), chosen).value();
    EXPECT_EQ(t.codec, "tt");
    EXPECT_EQ(t.ranks.size(), 3u);
    EXPECT_EQ(d.codec, "dct");
    EXPECT_TRUE(d.ranks.empty());
    const bool tt_wins = t.stats.payload_bytes <= d.stats.payload_bytes;
    EXPECT_EQ(a.codec, tt_wins ? "tt" : "dct") << "noisy " << noisy;
    EXPECT_EQ(chosen.bytes(), std::min(tt.bytes(), dct.bytes()));
    EXPECT_EQ(chosen.blocks, tt_wins ? tt.blocks : dct.blocks);
  }
}

TEST(FieldCodecChoice, ThresholdAndBlocksAreTheDcts) {
  const SampledSpace s = trig_space(7, false);
  KeepBlocks sink;
  EXPECT_EQ(compress_field(s, options(FieldCodec::kAuto, {RateMode::kThreshold, 1.0}), sink).value().codec, "dct");
  CompressOptions blocks = options(FieldCodec::kAuto, {RateMode::kMaxError, 1e-3});
  blocks.block_edge = {4};
  EXPECT_EQ(compress_field(s, blocks, sink).value().codec, "dct");
  const auto tt = compress_field(s, options(FieldCodec::kTt, {RateMode::kThreshold, 1.0}), sink);
  EXPECT_EQ(tt.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(tt.status().message().find("CompressOptions::codec"), std::string::npos);
  blocks.codec = FieldCodec::kTt;
  EXPECT_EQ(compress_field(s, blocks, sink).status().code(), StatusCode::kInvalidArgument);
}

// Every free voxel the reader serves from a tt map, against the closed form, within the bound.
TEST(FieldCodecChoice, ATtMapReadsBackWithinTheBoundOnEveryFreeVoxel) {
  const SampledSpace s = trig_space(13, false);
  testing::TempDir dir;
  const double bound = 1e-4;
  auto writer = ContainerWriter::create(dir.file("tt.cspz")).value();
  const MapSummary map =
      write_map(s, options(FieldCodec::kTt, {RateMode::kMaxAbsError, bound}), MaskOptions{}, *writer).value();
  EXPECT_EQ(map.field.codec, "tt");
  const auto reader = Reader::open(dir.file("tt.cspz")).value();
  std::vector<double> deg(4);
  int64_t checked = 0;
  for (int64_t i = 0; i < s.grid.size(); ++i) {
    if (s.forbidden[static_cast<size_t>(i)]) continue;
    s.grid.angles_of(s.grid.voxel_of(i), deg);
    float v = 0;
    ASSERT_TRUE(reader->value(deg, Interpolation::kNearest, &v).is_ok());
    // The bound holds against the float field the codec saw; the closed form adds its rounding.
    ASSERT_LE(std::abs(v - closed_form(deg)), bound + 1e-6) << i;
    ++checked;
  }
  EXPECT_GT(checked, s.grid.size() / 2);
}

TEST(FieldCodecChoice, APayloadWhoseRanksDisagreeWithTheSectionIsCorrupt) {
  const SampledSpace s = trig_space(7, false);
  KeepBlocks sink;
  const CompressResult r = compress_field(s, options(FieldCodec::kTt, {RateMode::kMaxAbsError, 1e-4}), sink).value();
  detail::TtCodecParams params = detail::TtCodecParams::from_json(r.codec_params).value();
  ASSERT_EQ(params.ranks, r.ranks);
  std::vector<float> out(static_cast<size_t>(s.grid.size()));
  ASSERT_TRUE(detail::TtFieldDecoder(params, r.tiling).decode_block(0, sink.blocks[0], out).is_ok());
  params.ranks[1] += 1;
  const Status st = detail::TtFieldDecoder(params, r.tiling).decode_block(0, sink.blocks[0], out);
  EXPECT_EQ(st.code(), StatusCode::kCorruption);
  EXPECT_NE(st.message().find("bond rank"), std::string::npos) << st.to_string();
}

}  // namespace
}  // namespace cspz
