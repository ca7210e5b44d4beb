// The analytic mask asked one voxel at a time, through the reader and its decoder's oracle: the robot model answers
// each query on a pooled evaluator, with no block evaluated, no weight computed and nothing allocated. The reference is
// the sampler's mask (evaluate_box over the whole grid).
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <thread>
#include <vector>

#include "../reader/alloc_counter.h"
#include "../robot/test_scale.h"
#include "cspz/file.h"
#include "cspz/map_file.h"
#include "cspz/reader.h"
#include "cspz/robot.h"
#include "cspz/sampler.h"
#include "mask/mask_section_decoder.h"

namespace cspz {
namespace {

using test::g_allocations;

struct AnalyticMap {
  SampledSpace space;
  std::vector<uint8_t> bytes;
};

SampledSpace sampled_inchworm(int links) {
  InchwormParams p;
  p.links = links;
  const auto model = make_inchworm(p, Scene::default_scene()).value();
  SampledSpace space = sample_in_memory(*model, Grid::make(model->default_axes(19)).value(), SampleOptions{}).value();
  space.robot_json = model->to_json();
  return space;
}

AnalyticMap analytic_map(int links) {
  AnalyticMap m;
  m.space = sampled_inchworm(links);
  auto writer = ContainerWriter::create(std::make_unique<MemoryAppendFile>(&m.bytes)).value();
  CompressOptions field;
  field.rate = {RateMode::kMaxError, 1e-3};
  MaskOptions mask;
  mask.scheme = MaskScheme::kAnalytic;
  const Status st = write_map(m.space, field, mask, *writer).status();
  EXPECT_TRUE(st.is_ok()) << st.to_string();
  return m;
}

// The reader's is_free_at on `voxels` (flat indices) against the sampled mask; the count of
// allocations the queries made.
uint64_t check_voxels(const Reader& reader, const SampledSpace& space, const std::vector<int64_t>& voxels) {
  bool free = false;
  EXPECT_TRUE(reader.is_free_at(space.grid.voxel_of(0), &free).is_ok());  // makes the pool's evaluator
  std::vector<Coord> coords;
  coords.reserve(voxels.size());
  for (int64_t f : voxels) coords.push_back(space.grid.voxel_of(f));
  int64_t mismatches = 0, failures = 0;
  const uint64_t before = g_allocations.load();
  for (size_t i = 0; i < coords.size(); ++i) {
    failures += !reader.is_free_at(coords[i], &free).is_ok();
    mismatches += free == (space.forbidden[static_cast<size_t>(voxels[i])] == 1);
  }
  const uint64_t allocations = g_allocations.load() - before;
  EXPECT_EQ(failures, 0);
  EXPECT_EQ(mismatches, 0);
  return allocations;
}

TEST(AnalyticVoxel, EqualsTheSampledMaskOnEveryVoxelOfThreeAndFourJoints) {
  for (int links : {3, 4}) {
    SCOPED_TRACE(std::to_string(links) + " joints");
    const AnalyticMap m = analytic_map(links);
    auto reader = Reader::open_memory(m.bytes, {.cache_bytes = 1 << 20}).value();
    std::vector<int64_t> all(static_cast<size_t>(m.space.grid.size()));
    for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int64_t>(i);
    EXPECT_EQ(check_voxels(*reader, m.space, all), 0u);
    EXPECT_EQ(reader->stats().blocks_decoded, 0u);  // no mask block was evaluated
    const int64_t forbidden = std::count(m.space.forbidden.begin(), m.space.forbidden.end(), uint8_t{1});
    EXPECT_GT(forbidden, 0);  // both answers occur
    EXPECT_LT(forbidden, m.space.grid.size());
  }
}

// The 6-joint space is too large to compress in a test: its decoder is made from the metadata
// alone, and asked both ways, one-voxel blocks (forbidden_box) and the oracle the reader asks
// (forbidden_voxel).
TEST(AnalyticVoxel, EqualsTheSampledMaskAtRandomVoxelsOfSixJoints) {
  const int links = test::small_scale() ? 5 : 6;  // 6 joints: 47 million voxels to sample
  const SampledSpace space = sampled_inchworm(links);
  const BlockTiling tiling = BlockTiling::make(space.grid, std::vector<int64_t>{1}).value();
  auto dec = detail::MaskSectionDecoder::make({{"scheme", "analytic"}, {"codec_version", 1}}, tiling, space.grid,
                                              space.robot_json);
  ASSERT_TRUE(dec.is_ok()) << dec.status().to_string();
  const ForbiddenOracle* oracle = (*dec)->voxel_oracle();
  ASSERT_NE(oracle, nullptr);
  std::mt19937_64 rng(6);
  std::vector<int64_t> flat(100000);
  for (int64_t& f : flat) f = static_cast<int64_t>(rng() % static_cast<uint64_t>(space.grid.size()));
  int64_t block_mismatches = 0;
  for (int64_t f : flat) {
    uint8_t out = 7;
    ASSERT_TRUE(
        (*dec)->decode_block(tiling.block_of_voxel(space.grid.voxel_of(f)), {}, std::span<uint8_t>(&out, 1)).is_ok());
    block_mismatches += out != space.forbidden[static_cast<size_t>(f)];
  }
  EXPECT_EQ(block_mismatches, 0);
  std::vector<Coord> voxels;
  for (int64_t f : flat) voxels.push_back(space.grid.voxel_of(f));
  oracle->forbidden_voxel(voxels[0]);  // makes the pool's evaluator
  int64_t mismatches = 0;
  const uint64_t before = g_allocations.load();
  for (size_t i = 0; i < flat.size(); ++i)
    mismatches += oracle->forbidden_voxel(voxels[i]) != (space.forbidden[static_cast<size_t>(flat[i])] == 1);
  EXPECT_EQ(g_allocations.load() - before, 0u);
  EXPECT_EQ(mismatches, 0);
}

TEST(AnalyticVoxel, ThreadsShareTheEvaluatorsAndGetTheSameAnswers) {
  const AnalyticMap m = analytic_map(4);
  auto reader = Reader::open_memory(m.bytes, {.cache_bytes = 1 << 20}).value();
  // More threads than the pool has evaluators on this machine: some calls take the fallback.
  const int threads = static_cast<int>(std::thread::hardware_concurrency()) * 2 + 2;
  std::vector<int64_t> mismatches(static_cast<size_t>(threads), 0);
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&, t] {
      for (int64_t f = t; f < m.space.grid.size(); f += 3) {
        bool free = false;
        const bool ok = reader->is_free_at(m.space.grid.voxel_of(f), &free).is_ok();
        mismatches[static_cast<size_t>(t)] += !ok || free == (m.space.forbidden[static_cast<size_t>(f)] == 1);
      }
    });
  }
  for (auto& th : pool) th.join();
  for (int t = 0; t < threads; ++t) EXPECT_EQ(mismatches[static_cast<size_t>(t)], 0) << "thread " << t;
}

// A region read still evaluates whole blocks, and agrees with the voxel answers.
TEST(AnalyticVoxel, RegionReadsAgreeWithTheSampledMask) {
  const AnalyticMap m = analytic_map(3);
  auto reader = Reader::open_memory(m.bytes, {.cache_bytes = 1 << 20}).value();
  const Grid& g = m.space.grid;
  IndexBox box;
  for (int a = 0; a < 3; ++a) box.hi[a] = g.shape()[a];
  std::vector<float> field(static_cast<size_t>(g.size()));
  std::vector<uint8_t> forbidden(static_cast<size_t>(g.size()), 7);
  ASSERT_TRUE(reader->read_box(box, field, forbidden).is_ok());
  EXPECT_EQ(forbidden, m.space.forbidden);
}

}  // namespace
}  // namespace cspz
