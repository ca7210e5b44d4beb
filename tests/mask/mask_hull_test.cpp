// The hull scheme: hulls against brute-force point tests, and the scheme end to end.
#include <gtest/gtest.h>

#include <random>

#include "cspz/mask.h"
#include "mask/convex_hull.h"
#include "mask/mask_section_decoder.h"
#include "test_masks.h"

namespace cspz {
namespace {

TEST(MaskHull, HullOfACubeContainsExactlyTheCube) {
  std::vector<double> pts;
  for (int i = 0; i < 8; ++i) {
    for (int a = 0; a < 3; ++a) pts.push_back((i >> a) & 1 ? 4.0 : 0.0);
  }
  pts.insert(pts.end(), {2.0, 2.0, 2.0});  // an interior point is no vertex
  auto h = detail::ConvexHull::of(3, pts);
  ASSERT_TRUE(h.is_ok()) << h.status().to_string();
  EXPECT_EQ(h->vertices().size(), 8u);
  for (int x = -1; x <= 5; ++x) {
    for (int y = -1; y <= 5; ++y) {
      const double p[3] = {static_cast<double>(x), static_cast<double>(y), 2.0};
      EXPECT_EQ(h->contains(p), x >= 0 && x <= 4 && y >= 0 && y <= 4) << x << "," << y;
    }
  }
  const double lo[3] = {1, 1, 1}, hi[3] = {3, 3, 3}, far_lo[3] = {5, 0, 0}, far_hi[3] = {6, 1, 1};
  EXPECT_TRUE(h->box_inside(lo, hi));
  EXPECT_FALSE(h->box_outside(lo, hi));
  EXPECT_TRUE(h->box_outside(far_lo, far_hi));
  EXPECT_FALSE(detail::ConvexHull::of(3, std::vector<double>{0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0}).is_ok());  // flat
}

TEST(MaskHull, OneDimensionalHullIsAnInterval) {
  auto h = detail::ConvexHull::of(1, std::vector<double>{3, 7, 5});
  ASSERT_TRUE(h.is_ok());
  for (int x = 0; x < 10; ++x) {
    const double p = x;
    EXPECT_EQ(h->contains(&p), x >= 3 && x <= 7);
  }
}

TEST(MaskHull, SchemeDecodesWhatItMeasuredAndCoversConvexRegionsWell) {
  // One ball: a single hull fits it, up to the hull's inner approximation of the sphere.
  SampledSpace sp = testing::blank_space({20, 20, 20});
  for (int64_t f = 0; f < sp.grid.size(); ++f) {
    const Coord v = sp.grid.voxel_of(f);
    double d2 = 0;
    for (int a = 0; a < 3; ++a) d2 += (static_cast<double>(v[a]) - 9.5) * (static_cast<double>(v[a]) - 9.5);
    sp.forbidden[static_cast<size_t>(f)] = d2 < 36.0 ? 1 : 0;
  }
  MaskOptions opt;
  opt.scheme = MaskScheme::kHull;
  opt.block_edge = {5};
  auto enc = encode_mask(sp, opt);
  ASSERT_TRUE(enc.is_ok()) << enc.status().to_string();
  EXPECT_EQ(enc->errors.measured_voxels, sp.grid.size());
  auto dec = detail::MaskSectionDecoder::from_text(enc->metadata, enc->tiling, sp.grid, "");
  ASSERT_TRUE(dec.is_ok()) << dec.status().to_string();
  std::vector<uint8_t> full(static_cast<size_t>(sp.grid.size()));
  std::vector<uint8_t> out(125);
  for (int64_t b = 0; b < enc->tiling.block_count(); ++b) {
    ASSERT_TRUE((*dec)->decode_block(b, enc->blocks[static_cast<size_t>(b)], out).is_ok());
    copy_box_in(sp.grid, enc->tiling.block_box(b), out.data(), full.data());
  }
  int64_t false_free = 0, false_forbidden = 0;
  for (size_t i = 0; i < full.size(); ++i) {
    false_free += sp.forbidden[i] && !full[i];
    false_forbidden += !sp.forbidden[i] && full[i];
  }
  EXPECT_EQ(false_free, enc->errors.false_free);
  EXPECT_EQ(false_forbidden, enc->errors.false_forbidden);
  EXPECT_LT(enc->errors.false_free_fraction(), 0.25);
  EXPECT_LT(enc->errors.false_forbidden_fraction(), 0.02);
}

TEST(MaskHull, WorksOnEveryTestMask) {
  for (const auto& m : testing::all_test_masks()) {
    SCOPED_TRACE(m.name);
    MaskOptions opt;
    opt.scheme = MaskScheme::kHull;
    opt.hull.samples = 60;
    opt.hull.population = 2;
    opt.hull.generations = 1;
    auto enc = encode_mask(m.space, opt);
    ASSERT_TRUE(enc.is_ok()) << enc.status().to_string();
    ASSERT_TRUE(detail::MaskSectionDecoder::from_text(enc->metadata, enc->tiling, m.space.grid, "").is_ok());
  }
}

}  // namespace
}  // namespace cspz
