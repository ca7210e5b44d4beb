// The compress API end to end: every rate mode's bound checked by decoding every block with the
// registry's decoder, thread-count independence, streaming, and edge-case fields.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <vector>

#include "codec/dct_field_decoder.h"
#include "cspz/compressor.h"

namespace cspz {
namespace {

class KeepBlocks final : public BlockSink {
 public:
  Status put_block(int64_t block, std::span<const uint8_t> bytes) override {
    if (block != static_cast<int64_t>(blocks.size())) return Status::internal("out of order");
    blocks.emplace_back(bytes.begin(), bytes.end());
    return Status::ok();
  }
  std::vector<std::vector<uint8_t>> blocks;
};

// A test map: a smooth trigonometric field over the angles, optionally with a jump across a
// hyperplane, and a forbidden ball around one corner.
SampledSpace make_map(int rank, int64_t samples, bool jump, bool forbid = true) {
  std::vector<Axis> axes(static_cast<size_t>(rank), Axis{-90.0, 90.0, samples});
  SampledSpace s;
  s.grid = *Grid::make(axes);
  s.field.resize(static_cast<size_t>(s.grid.size()));
  s.forbidden.resize(s.field.size());
  for (int64_t i = 0; i < s.grid.size(); ++i) {
    const Coord v = s.grid.voxel_of(i);
    double theta = 0.0, x = 0.0, r2 = 0.0;
    for (int a = 0; a < rank; ++a) {
      const double q = s.grid.axis(a).angle_deg(v[a]) * std::numbers::pi / 180.0;
      theta += q;
      x += std::cos(theta);
      r2 += (q - 1.2) * (q - 1.2);
    }
    const double jump_term = (jump && v[0] + v[rank - 1] > samples) ? 1.5 : 0.0;
    s.field[static_cast<size_t>(i)] = static_cast<float>(x + jump_term);
    s.forbidden[static_cast<size_t>(i)] = (forbid && r2 < 1.0) ? 1 : 0;
  }
  return s;
}

// Decodes every block through the registry's decoder into the full grid.
std::vector<float> decompress(const SampledSpace& s, const CompressResult& r, const KeepBlocks& sink) {
  detail::DctFieldDecoder dec(r.params, r.tiling);
  std::vector<float> full(s.field.size()), block;
  for (int64_t b = 0; b < r.tiling.block_count(); ++b) {
    block.resize(static_cast<size_t>(r.tiling.block_voxels(b)));
    EXPECT_TRUE(dec.decode_block(b, sink.blocks[static_cast<size_t>(b)], block).is_ok());
    copy_box_in(s.grid, r.tiling.block_box(b), block.data(), full.data());
  }
  return full;
}

struct Errors {
  double max_abs = 0.0, rmse = 0.0, max_free = 0.0;
};

Errors errors_on_free(const SampledSpace& s, const std::vector<float>& out) {
  Errors e;
  double sse = 0.0;
  int64_t n = 0;
  for (size_t i = 0; i < out.size(); ++i) {
    if (s.forbidden[i]) continue;
    const double d = static_cast<double>(out[i]) - s.field[i];
    e.max_abs = std::max(e.max_abs, std::abs(d));
    e.max_free = std::max(e.max_free, std::abs(static_cast<double>(s.field[i])));
    sse += d * d;
    ++n;
  }
  e.rmse = n ? std::sqrt(sse / static_cast<double>(n)) : 0.0;
  return e;
}

int64_t samples_for_rank(int rank) { return rank <= 3 ? 13 : (rank <= 5 ? 6 : 4); }

TEST(Compress, MaxErrorHoldsOnEveryFreeVoxelOfEveryTestMap) {
  for (int rank = 3; rank <= 7; ++rank) {
    for (bool jump : {false, true}) {
      for (int64_t edge : {int64_t{0}, int64_t{3}}) {  // 0: the default (whole axes)
        SCOPED_TRACE(testing::Message() << "rank " << rank << " jump " << jump << " edge " << edge);
        const SampledSpace s = make_map(rank, samples_for_rank(rank), jump);
        for (double e : {1e-2, 1e-3}) {
          CompressOptions o;
          o.rate = {RateMode::kMaxError, e};
          if (edge > 0) o.block_edge = {edge};
          o.threads = 1;
          KeepBlocks sink;
          auto r = compress_field(s, o, sink);
          ASSERT_TRUE(r.is_ok()) << r.status().to_string();
          const Errors got = errors_on_free(s, decompress(s, *r, sink));
          EXPECT_LE(got.max_abs, e * got.max_free);
          EXPECT_DOUBLE_EQ(got.max_abs, r->stats.max_abs_error);
          EXPECT_DOUBLE_EQ(got.max_free, r->params.normalisation);
        }
      }
    }
  }
}

TEST(Compress, AbsoluteAndRmseBoundsHold) {
  const SampledSpace s = make_map(4, 7, true);
  {
    CompressOptions o;
    o.rate = {RateMode::kMaxAbsError, 0.01};
    o.block_edge = {4};
    KeepBlocks sink;
    auto r = compress_field(s, o, sink);
    ASSERT_TRUE(r.is_ok());
    EXPECT_LE(errors_on_free(s, decompress(s, *r, sink)).max_abs, 0.01);
  }
  {
    CompressOptions o;
    o.rate = {RateMode::kRmse, 1e-3};
    KeepBlocks sink;
    auto r = compress_field(s, o, sink);
    ASSERT_TRUE(r.is_ok());
    const Errors got = errors_on_free(s, decompress(s, *r, sink));
    EXPECT_LE(got.rmse, 1e-3 * got.max_free);
  }
}

int64_t total_bytes(const KeepBlocks& k) {
  int64_t t = 0;
  for (const auto& b : k.blocks) t += static_cast<int64_t>(b.size());
  return t;
}

TEST(Compress, ThresholdSpansNearLosslessToBlockMeans) {
  const SampledSpace s = make_map(3, 13, false, false);
  auto run = [&](double t, KeepBlocks* sink) {
    CompressOptions o;
    o.rate = {RateMode::kThreshold, t};
    o.block_edge = {5};
    auto r = compress_field(s, o, *sink);
    EXPECT_TRUE(r.is_ok());
    return errors_on_free(s, decompress(s, *r, *sink));
  };
  KeepBlocks fine, coarse;
  const Errors near_lossless = run(0.01, &fine);
  const Errors means = run(20, &coarse);
  EXPECT_LT(near_lossless.max_abs, 1.0 / 255.0 * near_lossless.max_free);
  // At 20 a block keeps its mean (5 bytes) and a coefficient or two: under 4 means' worth.
  EXPECT_LT(total_bytes(coarse), 4 * 5 * static_cast<int64_t>(coarse.blocks.size()));
  EXPECT_GT(means.max_abs, 20 * near_lossless.max_abs);
  EXPECT_GT(total_bytes(fine), 4 * total_bytes(coarse));
}

TEST(Compress, TargetBytesIsMetAndTooSmallATargetIsRejected) {
  const SampledSpace s = make_map(3, 13, true);
  CompressOptions o;
  o.rate = {RateMode::kTargetBytes, 600};
  o.block_edge = {5};
  KeepBlocks sink;
  auto r = compress_field(s, o, sink);
  ASSERT_TRUE(r.is_ok()) << r.status().to_string();
  EXPECT_LE(total_bytes(sink), 600);
  EXPECT_GT(total_bytes(sink), 300);
  o.rate.value = 10;  // below 27 blocks' mean-only payloads
  KeepBlocks small;
  EXPECT_EQ(compress_field(s, o, small).status().code(), StatusCode::kInvalidArgument);
}

TEST(Compress, OneAndTwoThreadsGiveTheSameBytes) {
  const SampledSpace s = make_map(5, 6, true);
  CompressOptions o;
  o.block_edge = {3};
  o.rate = {RateMode::kMaxError, 1e-3};
  KeepBlocks one, two;
  o.threads = 1;
  ASSERT_TRUE(compress_field(s, o, one).is_ok());
  o.threads = 2;
  ASSERT_TRUE(compress_field(s, o, two).is_ok());
  EXPECT_EQ(one.blocks, two.blocks);
}

TEST(Compress, StreamingMeetsTheGlobalBound) {
  const SampledSpace s = make_map(4, 7, true);
  CompressOptions o;
  o.block_edge = {3};
  o.rate = {RateMode::kMaxError, 1e-3};
  o.threads = 2;
  KeepBlocks sink;
  auto stream = StreamingFieldCompressor::make(s.grid, o, sink);
  ASSERT_TRUE(stream.is_ok());
  const BlockTiling& t = (*stream)->tiling();
  std::vector<float> v;
  std::vector<uint8_t> f;
  for (int64_t b = 0; b < t.block_count(); ++b) {
    v.resize(static_cast<size_t>(t.block_voxels(b)));
    f.resize(v.size());
    copy_box_out(s.grid, t.block_box(b), s.field.data(), v.data());
    copy_box_out(s.grid, t.block_box(b), s.forbidden.data(), f.data());
    ASSERT_TRUE((*stream)->consume(b, v, f).is_ok());
  }
  auto r = (*stream)->finish();
  ASSERT_TRUE(r.is_ok());
  const Errors got = errors_on_free(s, decompress(s, *r, sink));
  EXPECT_LE(got.max_abs, 1e-3 * got.max_free);
  EXPECT_DOUBLE_EQ(r->params.normalisation, got.max_free);
}

TEST(Compress, EdgeCaseFieldsRoundTrip) {
  struct Case {
    const char* name;
    SampledSpace space;
  };
  std::vector<Case> cases;
  {
    SampledSpace c = make_map(3, 5, false, false);
    std::fill(c.field.begin(), c.field.end(), 4.25f);
    cases.push_back({"constant", c});
  }
  {
    SampledSpace c = make_map(3, 5, false, false);
    std::fill(c.forbidden.begin(), c.forbidden.end(), 1);
    cases.push_back({"all forbidden", c});
  }
  cases.push_back({"all free", make_map(3, 6, true, false)});
  {
    SampledSpace c = make_map(3, 5, true);
    std::fill(c.field.begin(), c.field.end(), 0.0f);
    cases.push_back({"zero", c});
  }
  {
    SampledSpace c;
    c.grid = *Grid::make({Axis{0, 0, 1}, Axis{-90, 90, 9}, Axis{5, 5, 1}});
    c.field = {1, 2, 3, 4, 5, 4, 3, 2, 1};
    c.forbidden = {0, 0, 1, 0, 0, 0, 0, 0, 1};
    cases.push_back({"one voxel wide", c});
  }
  for (const auto& [name, s] : cases) {
    SCOPED_TRACE(name);
    CompressOptions o;
    o.rate = {RateMode::kMaxError, 1e-4};
    KeepBlocks sink;
    auto r = compress_field(s, o, sink);
    ASSERT_TRUE(r.is_ok()) << r.status().to_string();
    const Errors got = errors_on_free(s, decompress(s, *r, sink));
    EXPECT_LE(got.max_abs, 1e-4 * got.max_free);
  }
}

// The default layout: whole axes up to 2^26 voxels (the 6-joint inchworm's 19^6 = 47,045,881),
// beyond that the first axes halved until a block holds at most 2^26 (19^7: edges 10 on axes
// 0..4, BlockTiling.HalvingEdgesCutTheFirstAxesFirst); given edges are kept.
TEST(Compress, TheDefaultLayoutIsWholeAxesUpToTwoToThe26Voxels) {
  const Grid g6 = Grid::make(std::vector<Axis>(6, Axis{-90, 90, 19})).value();
  const Grid g7 = Grid::make(std::vector<Axis>(7, Axis{-90, 90, 19})).value();
  CompressOptions o;
  EXPECT_EQ(tiling_for(g6, o).value().block_count(), 1);
  const BlockTiling t7 = tiling_for(g7, o).value();
  EXPECT_EQ(t7.block_count(), 32);
  EXPECT_LE(t7.max_block_voxels(), kMaxDefaultBlockVoxels);
  o.block_edge = {0};  // every axis whole, asked for
  EXPECT_EQ(tiling_for(g7, o).value().block_count(), 1);
  o.block_edge = {4};
  EXPECT_EQ(tiling_for(g6, o).value().edge()[5], 4);
}

TEST(Compress, BadOptionsAreRejected) {
  const Grid g = *Grid::make({Axis{-90, 90, 5}, Axis{-90, 90, 7}});
  CompressOptions o;
  o.rate = {RateMode::kMaxError, 0.0};
  EXPECT_EQ(validate_options(g, o).code(), StatusCode::kInvalidArgument);
  o.rate = {RateMode::kMaxError, -1.0};
  EXPECT_FALSE(validate_options(g, o).is_ok());
  o.rate = {RateMode::kMaxError, 1e-3};
  o.block_edge = {6};  // larger than axis 0
  EXPECT_FALSE(validate_options(g, o).is_ok());
  o.block_edge = {5, 7};
  EXPECT_TRUE(validate_options(g, o).is_ok());
  o.block_edge = {5, 7, 2};
  EXPECT_FALSE(validate_options(g, o).is_ok());
  o.block_edge = {0};
  EXPECT_FALSE(validate_options(g, o).is_ok());
}

TEST(Compress, SparseEvaluationEqualsBlockDecode) {
  const SampledSpace s = make_map(4, 7, true);
  CompressOptions o;
  o.rate = {RateMode::kMaxError, 1e-4};
  KeepBlocks sink;
  auto r = compress_field(s, o, sink);
  ASSERT_TRUE(r.is_ok());
  detail::DctFieldDecoder dec(r->params, r->tiling);
  std::vector<float> block(static_cast<size_t>(r->tiling.block_voxels(0)));
  ASSERT_TRUE(dec.decode_block(0, sink.blocks[0], block).is_ok());
  std::vector<Coord> local;
  for (int64_t i = 0; i < static_cast<int64_t>(block.size()); i += 37) local.push_back(s.grid.voxel_of(i));
  std::vector<double> values(local.size());
  ASSERT_TRUE(dec.evaluate(0, sink.blocks[0], local, values).is_ok());
  for (size_t i = 0; i < local.size(); ++i) {
    EXPECT_NEAR(values[i], block[static_cast<size_t>(s.grid.flat_index(local[i]))], 1e-5 * r->params.normalisation);
  }
}

}  // namespace
}  // namespace cspz
