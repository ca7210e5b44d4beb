// The mask schemes on the inchworm's real masks (sampled by the sampler): conservative never
// calls a forbidden voxel free; analytic equals the sampled mask.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "../robot/test_scale.h"
#include "cspz/mask.h"
#include "cspz/robot.h"
#include "cspz/sampler.h"
#include "mask/mask_section_decoder.h"

namespace cspz {
namespace {

struct Inchworm {
  std::unique_ptr<RobotModel> model;
  SampledSpace space;
};

Inchworm sample_inchworm(int links) {
  InchwormParams p;
  p.links = links;
  Inchworm w;
  w.model = make_inchworm(p, Scene::default_scene()).value();
  const Grid grid = Grid::make(w.model->default_axes(19)).value();
  w.space = sample_in_memory(*w.model, grid, SampleOptions{}).value();
  w.space.robot_json = w.model->to_json();
  return w;
}

// Decodes every block from its own bytes into the full grid.
std::vector<uint8_t> decode_all(const EncodedMask& enc, const SampledSpace& sp) {
  auto dec = detail::MaskSectionDecoder::from_text(enc.metadata, enc.tiling, sp.grid, sp.robot_json);
  EXPECT_TRUE(dec.is_ok()) << dec.status().to_string();
  std::vector<uint8_t> full(static_cast<size_t>(sp.grid.size()), 7);
  std::vector<uint8_t> out(static_cast<size_t>(enc.tiling.max_block_voxels()));
  for (int64_t b = 0; b < enc.tiling.block_count(); ++b) {
    const std::vector<uint8_t> own = enc.blocks.empty() ? std::vector<uint8_t>() : enc.blocks[static_cast<size_t>(b)];
    EXPECT_TRUE((*dec)->decode_block(b, own, out).is_ok());
    copy_box_in(sp.grid, enc.tiling.block_box(b), out.data(), full.data());
  }
  return full;
}

void expect_conservative(const SampledSpace& sp, const MaskOptions& opt) {
  auto enc = encode_mask(sp, opt);
  ASSERT_TRUE(enc.is_ok()) << enc.status().to_string();
  const std::vector<uint8_t> got = decode_all(*enc, sp);
  int64_t false_free = 0, lost = 0;
  for (size_t i = 0; i < got.size(); ++i) {
    false_free += sp.forbidden[i] == 1 && got[i] == 0;
    lost += sp.forbidden[i] == 0 && got[i] == 1;
  }
  EXPECT_EQ(false_free, 0);
  EXPECT_EQ(lost, enc->errors.false_forbidden);
  const auto free_voxels = static_cast<int64_t>(std::count(sp.forbidden.begin(), sp.forbidden.end(), uint8_t{0}));
  if (opt.budget_bytes == 0) {
    EXPECT_LE(lost, static_cast<int64_t>(opt.max_free_loss * static_cast<double>(free_voxels)));
  } else {
    EXPECT_LE(enc->block_bytes(), opt.budget_bytes);
  }
}

TEST(MaskInchworm, ConservativeNeverCallsForbiddenFree) {
  const int max_links = test::small_scale() ? 4 : 5;
  for (int links = 3; links <= max_links; ++links) {
    SCOPED_TRACE(std::to_string(links) + " joints");
    const Inchworm w = sample_inchworm(links);
    // Under sanitizers only one tolerance: each encode searches its context template.
    for (double tol : test::small_scale() ? std::vector<double>{0.05} : std::vector<double>{0.0, 0.05}) {
      MaskOptions opt;
      opt.scheme = MaskScheme::kConservative;
      opt.max_free_loss = tol;
      expect_conservative(w.space, opt);
    }
    MaskOptions budget;
    budget.scheme = MaskScheme::kConservative;
    auto lossless = encode_mask(w.space, MaskOptions{});
    ASSERT_TRUE(lossless.is_ok());
    EXPECT_EQ(decode_all(*lossless, w.space), w.space.forbidden);
    budget.budget_bytes = lossless->block_bytes() / 3;
    expect_conservative(w.space, budget);
  }
}

TEST(MaskInchworm, ConservativeSixJoints) {
  if (test::small_scale()) GTEST_SKIP() << "the 6-joint mask (47 million voxels) is too slow under sanitizers";
  const Inchworm w = sample_inchworm(6);
  MaskOptions opt;
  opt.scheme = MaskScheme::kConservative;
  opt.max_free_loss = 0.02;
  expect_conservative(w.space, opt);
}

TEST(MaskInchworm, AnalyticEqualsTheSampledMaskEverywhere) {
  for (int links : {3, 4}) {
    SCOPED_TRACE(std::to_string(links) + " joints");
    const Inchworm w = sample_inchworm(links);
    MaskOptions opt;
    opt.scheme = MaskScheme::kAnalytic;
    opt.block_edge = {7};
    auto enc = encode_mask(w.space, opt);
    ASSERT_TRUE(enc.is_ok()) << enc.status().to_string();
    EXPECT_TRUE(enc->blocks.empty());
    EXPECT_EQ(decode_all(*enc, w.space), w.space.forbidden);
    // And against the model's one-configuration check, an independent path.
    std::vector<double> q(static_cast<size_t>(links));
    for (int64_t f = 0; f < w.space.grid.size(); f += 97) {
      w.space.grid.angles_of(w.space.grid.voxel_of(f), q);
      EXPECT_EQ(w.model->is_forbidden(q), w.space.forbidden[static_cast<size_t>(f)] == 1) << "voxel " << f;
    }
  }
}

TEST(MaskInchworm, AnalyticNeedsTheRobot) {
  Inchworm w = sample_inchworm(3);
  w.space.robot_json.clear();
  MaskOptions opt;
  opt.scheme = MaskScheme::kAnalytic;
  EXPECT_EQ(encode_mask(w.space, opt).status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace cspz
