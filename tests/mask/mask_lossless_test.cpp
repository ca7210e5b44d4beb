// The lossless mask scheme: exact round trips, block independence, corrupt input.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <random>

#include "cspz/mask.h"
#include "mask/mask_section_decoder.h"
#include "test_masks.h"

namespace cspz {
namespace {

using testing::all_test_masks;

// Decodes the whole mask block by block, each from a buffer holding only that block's bytes.
std::vector<uint8_t> decode_all(const EncodedMask& enc, const Grid& grid) {
  auto decoder = detail::MaskSectionDecoder::from_text(enc.metadata, enc.tiling, grid, "");
  EXPECT_TRUE(decoder.is_ok()) << decoder.status().to_string();
  std::vector<uint8_t> full(static_cast<size_t>(grid.size()), 7);
  for (int64_t b = 0; b < enc.tiling.block_count(); ++b) {
    const std::vector<uint8_t> own(enc.blocks[static_cast<size_t>(b)]);  // nothing beyond this block
    std::vector<uint8_t> out(static_cast<size_t>(enc.tiling.block_voxels(b)));
    const Status s = (*decoder)->decode_block(b, own, out);
    EXPECT_TRUE(s.is_ok()) << s.to_string();
    copy_box_in(grid, enc.tiling.block_box(b), out.data(), full.data());
  }
  return full;
}

TEST(MaskLossless, RoundTripIsExactOnEveryTestMask) {
  for (const auto& m : all_test_masks()) {
    for (int64_t edge : {int64_t{0}, int64_t{3}}) {
      SCOPED_TRACE(m.name + ", edge " + std::to_string(edge));
      MaskOptions opt;
      if (edge > 0) opt.block_edge = {edge};
      auto enc = encode_mask(m.space, opt);
      ASSERT_TRUE(enc.is_ok()) << enc.status().to_string();
      ASSERT_EQ(enc->blocks.size(), static_cast<size_t>(enc->tiling.block_count()));
      EXPECT_EQ(decode_all(*enc, m.space.grid), m.space.forbidden);
    }
  }
}

TEST(MaskLossless, UniformBlocksAreOneByteAndAnswerWithoutDecoding) {
  SampledSpace sp = testing::blank_space({8, 8, 8});
  for (int64_t f = 0; f < sp.grid.size(); ++f)
    sp.forbidden[static_cast<size_t>(f)] = sp.grid.voxel_of(f)[0] < 4 ? 1 : 0;
  sp.forbidden[static_cast<size_t>(sp.grid.flat_index(Coord{6, 6, 6}))] = 1;
  MaskOptions opt;
  opt.block_edge = {4};
  opt.tile_edge = {4};  // one tile a block
  auto enc = encode_mask(sp, opt);
  ASSERT_TRUE(enc.is_ok());
  auto dec = detail::MaskSectionDecoder::from_text(enc->metadata, enc->tiling, sp.grid, "");
  ASSERT_TRUE(dec.is_ok());
  for (int64_t b = 0; b < enc->tiling.block_count(); ++b) {
    const Coord bc = enc->tiling.block_coord(b);
    const auto& bytes = enc->blocks[static_cast<size_t>(b)];
    // Only the first byte is handed over: the class must come from it alone.
    auto cls = (*dec)->block_class(b, std::span<const uint8_t>(bytes.data(), 1));
    ASSERT_TRUE(cls.is_ok());
    const MaskBlockClass want = bc[0] == 0                                 ? MaskBlockClass::kAllForbidden
                                : (bc[0] == 1 && bc[1] == 1 && bc[2] == 1) ? MaskBlockClass::kMixed
                                                                           : MaskBlockClass::kAllFree;
    EXPECT_EQ(*cls, want) << "block " << b;
    if (want != MaskBlockClass::kMixed) {
      EXPECT_EQ(bytes.size(), 1u);
      std::vector<uint8_t> out(64, 9);
      ASSERT_TRUE((*dec)->decode_block(b, std::span<const uint8_t>(bytes.data(), 1), out).is_ok());
      EXPECT_EQ(std::count(out.begin(), out.end(), want == MaskBlockClass::kAllForbidden ? 1 : 0), 64);
    }
  }
}

TEST(MaskLossless, DefaultBlocksCutTheLeadingAxesFirst) {
  auto edges_for = [](std::vector<int64_t> samples) {
    std::vector<Axis> axes;
    for (int64_t s : samples) axes.push_back(Axis{0.0, s > 1 ? 1.0 : 0.0, s});
    return default_mask_block_edge(Grid::make(axes).value());
  };
  // At most 12 * 2^20 = 12,582,912 voxels, halving axes 0, 1, ... in turn.
  EXPECT_EQ(edges_for({19, 19, 19, 19, 19}), (std::vector<int64_t>{19, 19, 19, 19, 19}));  // 2,476,099: whole
  // 47.0 M -> 24.8 M -> 13.0 M -> 6,859,000
  EXPECT_EQ(edges_for({19, 19, 19, 19, 19, 19}), (std::vector<int64_t>{10, 10, 10, 19, 19, 19}));
  EXPECT_EQ(edges_for(std::vector<int64_t>(7, 19)), std::vector<int64_t>(7, 10));  // ... -> 19.0 M -> 10^7
  EXPECT_EQ(edges_for({1, 9000, 3000}),
            (std::vector<int64_t>{1, 4500, 1500}));  // axis 0 cannot be cut: 27 M -> 13.5 M -> 6.75 M
  EXPECT_EQ(edges_for({3, 3000, 3000}), (std::vector<int64_t>{2, 1500, 3000}));  // 27 M -> 18 M -> 9 M
}

TEST(MaskLossless, SmoothMasksCodeFarBelowOneBitPerVoxel) {
  const SampledSpace sp = testing::smooth_space({40, 40, 40}, 3);
  auto enc = encode_mask(sp, MaskOptions{});
  ASSERT_TRUE(enc.is_ok());
  // A smooth surface through 64000 voxels: the boundary is a few thousand voxels.
  EXPECT_LT(enc->block_bytes(), 64000 / 8 / 4);
}

TEST(MaskLossless, CorruptBlocksAreRejectedOrDecodeWithoutCrashing) {
  const SampledSpace sp = testing::smooth_space({17, 17, 17}, 9);
  MaskOptions opt;
  opt.block_edge = {9};
  auto enc = encode_mask(sp, opt);
  ASSERT_TRUE(enc.is_ok());
  auto dec = detail::MaskSectionDecoder::from_text(enc->metadata, enc->tiling, sp.grid, "");
  ASSERT_TRUE(dec.is_ok());
  std::mt19937 rng(1);
  int checked = 0;
  for (int64_t b = 0; b < enc->tiling.block_count(); ++b) {
    std::vector<uint8_t> bytes = enc->blocks[static_cast<size_t>(b)];
    if (bytes.size() < 20) continue;
    std::vector<uint8_t> out(static_cast<size_t>(enc->tiling.block_voxels(b)));
    // Cut in half (10 bytes or more: the range coder reads up to 4 missing bytes as zeros
    // before it calls the input short): the coder runs out of bytes.
    std::vector<uint8_t> cut(bytes.begin(), bytes.begin() + static_cast<long>(bytes.size() / 2));
    EXPECT_EQ((*dec)->decode_block(b, cut, out).code(), StatusCode::kCorruption);
    // Flipped bits: any outcome but a crash or an out-of-range voxel.
    bytes[1 + rng() % (bytes.size() - 1)] ^= 0x5a;
    (void)(*dec)->decode_block(b, bytes, out);
    for (uint8_t v : out) EXPECT_LE(v, 1);
    ++checked;
  }
  EXPECT_GT(checked, 0);
  std::vector<uint8_t> out(static_cast<size_t>(enc->tiling.max_block_voxels()));
  EXPECT_EQ((*dec)->decode_block(0, {}, out).code(), StatusCode::kCorruption);
  const uint8_t bad_class[] = {3};
  EXPECT_EQ((*dec)->decode_block(0, bad_class, out).code(), StatusCode::kCorruption);
}

TEST(MaskLossless, MalformedMetadataIsRejected) {
  const SampledSpace sp = testing::smooth_space({9, 9}, 1);
  auto enc = encode_mask(sp, MaskOptions{});
  ASSERT_TRUE(enc.is_ok());
  const nlohmann::json stored = nlohmann::json::parse(enc->metadata);
  nlohmann::json j = stored;
  // 1 and 2: the coders this build no longer reads (they ask for a new compression); 7: newer.
  for (int version : {1, 2, 7}) {
    j["codec_version"] = version;
    const Status s = detail::MaskSectionDecoder::make(j, enc->tiling, sp.grid, "").status();
    EXPECT_EQ(s.code(), StatusCode::kUnsupported);
    EXPECT_NE(s.message().find("this build reads 3, 4, 5 and 6"), std::string::npos) << s.message();
    EXPECT_EQ(s.message().find("compress the space again") != std::string::npos, version < 3) << s.message();
  }
  j = stored;
  j["scheme"] = "zip";
  EXPECT_EQ(detail::MaskSectionDecoder::make(j, enc->tiling, sp.grid, "").status().code(), StatusCode::kUnsupported);
  j = stored;
  j["context"]["priors"] = "AAA";
  EXPECT_EQ(detail::MaskSectionDecoder::make(j, enc->tiling, sp.grid, "").status().code(), StatusCode::kCorruption);
  j = stored;
  j["context"]["template"] = nlohmann::json::array({nlohmann::json::array({1, 0})});
  EXPECT_EQ(detail::MaskSectionDecoder::make(j, enc->tiling, sp.grid, "").status().code(), StatusCode::kCorruption);
  for (int primary : {-1, 13, static_cast<int>(stored["context"]["template"].size()) + 1}) {
    j = stored;
    j["context"]["primary"] = primary;
    EXPECT_EQ(detail::MaskSectionDecoder::make(j, enc->tiling, sp.grid, "").status().code(), StatusCode::kCorruption)
        << primary;
  }
  j = stored;
  j["context"].erase("primary");
  EXPECT_EQ(detail::MaskSectionDecoder::make(j, enc->tiling, sp.grid, "").status().code(), StatusCode::kCorruption);
}

TEST(MaskLossless, BadOptionsAreInvalidArguments) {
  const SampledSpace sp = testing::smooth_space({9, 9}, 1);
  MaskOptions opt;
  opt.block_edge = {2, 3, 4};
  EXPECT_EQ(encode_mask(sp, opt).status().code(), StatusCode::kInvalidArgument);
  opt.block_edge = {0};
  EXPECT_EQ(encode_mask(sp, opt).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(mask_scheme_from_name("zip").status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(*mask_scheme_from_name("hull"), MaskScheme::kHull);
}

}  // namespace
}  // namespace cspz
