// The analytic mask scheme on the URDF inchworm (urdfdom + KDL + FCL): the robot rebuilt from
// the JSON stored with the space, evaluated block by block over the mask's tiling, must give
// the mask the sampler produced (on its threads, over its own tiling) at every voxel.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "../robot/default_inchworm.h"
#include "../robot/test_scale.h"
#include "cspz/mask.h"
#include "cspz/robot.h"
#include "cspz/sampler.h"
#include "mask/mask_section_decoder.h"

namespace cspz {
namespace {

// The URDF inchworm sampled with two worker threads (so that evaluators run side by side); the
// space carries the robot's JSON as a file would.
SampledSpace sample_urdf_inchworm(int links) {
  const auto model = testing::urdf_inchworm(links);
  const Grid grid = Grid::make(model->default_axes(19)).value();
  SampleOptions o;
  o.threads = 2;
  SampledSpace space = sample_in_memory(*model, grid, o).value();
  EXPECT_GT(space.forbidden_fraction(), 0.1);
  return space;
}

std::unique_ptr<detail::MaskSectionDecoder> analytic_decoder(const SampledSpace& sp, const BlockTiling& tiling) {
  auto dec =
      detail::MaskSectionDecoder::make({{"scheme", "analytic"}, {"codec_version", 1}}, tiling, sp.grid, sp.robot_json);
  EXPECT_TRUE(dec.is_ok()) << dec.status().to_string();
  return dec.is_ok() ? std::move(*dec) : nullptr;
}

TEST(MaskUrdfAnalytic, EqualsTheSampledMaskEverywhere) {
  for (int links : {3, 4}) {
    SCOPED_TRACE(std::to_string(links) + " joints");
    const SampledSpace sp = sample_urdf_inchworm(links);
    MaskOptions opt;
    opt.scheme = MaskScheme::kAnalytic;
    opt.block_edge = {5};  // many blocks, none aligned with the sampler's slabs
    auto enc = encode_mask(sp, opt);
    ASSERT_TRUE(enc.is_ok()) << enc.status().to_string();
    EXPECT_TRUE(enc->blocks.empty());
    const auto dec = analytic_decoder(sp, enc->tiling);
    ASSERT_NE(dec, nullptr);
    std::vector<uint8_t> full(static_cast<size_t>(sp.grid.size()), 7);
    std::vector<uint8_t> out(static_cast<size_t>(enc->tiling.max_block_voxels()));
    for (int64_t b = 0; b < enc->tiling.block_count(); ++b) {
      ASSERT_TRUE(dec->decode_block(b, {}, out).is_ok());
      copy_box_in(sp.grid, enc->tiling.block_box(b), out.data(), full.data());
    }
    EXPECT_EQ(full, sp.forbidden);
  }
}

TEST(MaskUrdfAnalytic, FiveJointsAtRandomVoxels) {
  if (test::small_scale())
    GTEST_SKIP() << "sampling the 5-joint URDF space (2.5 million voxels through FCL) is too slow under sanitizers";
  const SampledSpace sp = sample_urdf_inchworm(5);
  // Blocks of one voxel: each query evaluates exactly its configuration.
  const BlockTiling tiling = BlockTiling::make(sp.grid, std::vector<int64_t>{1}).value();
  const auto dec = analytic_decoder(sp, tiling);
  ASSERT_NE(dec, nullptr);
  std::mt19937_64 rng(5);
  int64_t mismatches = 0;
  for (int i = 0; i < 100000; ++i) {
    const int64_t f = static_cast<int64_t>(rng() % static_cast<uint64_t>(sp.grid.size()));
    uint8_t out = 7;
    ASSERT_TRUE(dec->decode_block(tiling.block_of_voxel(sp.grid.voxel_of(f)), {}, std::span<uint8_t>(&out, 1)).is_ok());
    mismatches += out != sp.forbidden[static_cast<size_t>(f)];
  }
  EXPECT_EQ(mismatches, 0);
}

}  // namespace
}  // namespace cspz
