// The reader over files with the DCT field codec and the lossless mask codec: field blocks kept
// in sparse form answer as the full decode does to float rounding (tests/reader/dct_test_file.h
// derives the bound), the cost rule of src/reader/section_caches.h picks the form, and mask
// blocks that are all free or all forbidden answer without a decode.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <thread>

#include "../robot/test_scale.h"
#include "cspz/reader.h"
#include "dct_test_file.h"
#include "test_space.h"

namespace cspz {
namespace {

struct DctCase {
  const char* name;
  std::vector<Axis> axes;
  std::vector<int64_t> edge;  // empty: whole axes, one block
};

std::vector<DctCase> dct_cases() {
  return {{"whole-axis", {{-90, 90, 12}, {-60, 60, 10}, {0, 45, 9}, {-30, 30, 8}}, {}},
          {"blocked", {{-90, 90, 12}, {-60, 60, 10}, {0, 45, 9}, {-30, 30, 8}}, {5, 6, 9, 4}}};
}

struct DctFile {
  std::vector<uint8_t> bytes;
  SampledSpace full;
};

DctFile make_file(const DctCase& c) {
  SampledSpace s = test::irregular_space(c.axes);
  test::make_smooth(&s);
  DctFile f;
  f.bytes = test::pack_dct(s, c.edge, {3});
  f.full = test::full_decode(f.bytes);
  return f;
}

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool inside(int rank, const IndexBox& box, const Coord& v) {
  for (int a = 0; a < rank; ++a) {
    if (v[a] < box.lo[a] || v[a] >= box.hi[a]) return false;
  }
  return true;
}

// A budget smaller than one decoded block (4 KiB: the whole-axis block is 34,560 bytes decoded)
// keeps every block sparse, as a bounded cache must serve a whole-axis file; the default budget
// decodes a block once it has been asked enough voxels.
TEST(ReaderOnDct, SparseAnswersEqualTheFullDecode) {
  for (const DctCase& c : dct_cases()) {
    const DctFile f = make_file(c);
    ASSERT_FALSE(f.bytes.empty()) << c.name;
    for (size_t budget : {size_t{4096}, size_t{64} << 20}) {
      auto r = Reader::open_memory(f.bytes, {.cache_bytes = budget}).value();
      std::mt19937_64 rng(3);
      for (int k = 0; k < 3000; ++k) {
        const int64_t i = static_cast<int64_t>(rng() % static_cast<uint64_t>(f.full.grid.size()));
        const Coord v = f.full.grid.voxel_of(i);
        float value = 0;
        ASSERT_TRUE(r->value_at(v, &value).is_ok());
        const float want = f.full.field[static_cast<size_t>(i)];
        ASSERT_EQ(value, want) << c.name << " voxel " << i;
      }
      const ReaderStats st = r->stats();
      EXPECT_GT(st.blocks_sparse, 0u) << c.name;
      if (budget == 4096 && c.edge.empty()) {
        EXPECT_EQ(st.blocks_decoded, 0u) << "a decoded block does not fit";
      }
    }
  }
}

TEST(ReaderOnDct, WithoutSparseEvaluationEveryAnswerIsTheDecodeBitForBit) {
  for (const DctCase& c : dct_cases()) {
    const DctFile f = make_file(c);
    auto r = Reader::open_memory(f.bytes, {.cache_bytes = 0, .sparse_evaluation = false}).value();
    for (int64_t i = 0; i < f.full.grid.size(); i += 7) {
      float value = 0;
      ASSERT_TRUE(r->value_at(f.full.grid.voxel_of(i), &value).is_ok());
      ASSERT_TRUE(same_bits(value, f.full.field[static_cast<size_t>(i)])) << c.name << " voxel " << i;
    }
    EXPECT_EQ(r->stats().blocks_sparse, 0u);
  }
}

TEST(ReaderOnDct, RegionsEqualSlicesOfTheFullDecode) {
  for (const DctCase& c : dct_cases()) {
    const DctFile f = make_file(c);
    const int rank = f.full.grid.rank();
    for (size_t budget : {size_t{0}, size_t{1} << 20}) {
      auto r = Reader::open_memory(f.bytes, {.cache_bytes = budget}).value();
      std::mt19937_64 rng(21);
      Region region;
      for (int k = 0; k < 60; ++k) {
        IndexBox box;
        for (int a = 0; a < rank; ++a) {
          const auto n = static_cast<uint64_t>(f.full.grid.shape()[a]);
          const int64_t x = static_cast<int64_t>(rng() % n), y = static_cast<int64_t>(rng() % n);
          box.lo[a] = std::min(x, y);
          box.hi[a] = k % 4 == 0 ? box.lo[a] + 1 : std::max(x, y) + 1;
        }
        ASSERT_TRUE(r->region(box, &region).is_ok());
        std::vector<float> want(static_cast<size_t>(box.voxels(rank)));
        std::vector<uint8_t> want_mask(want.size());
        copy_box_out(f.full.grid, box, f.full.field.data(), want.data());
        copy_box_out(f.full.grid, box, f.full.forbidden.data(), want_mask.data());
        size_t j = 0;
        for (int64_t i = 0; i < f.full.grid.size(); ++i) {
          const Coord v = f.full.grid.voxel_of(i);
          if (!inside(rank, box, v)) continue;
          ASSERT_EQ(region.field[j], want[j]) << c.name << " box " << k;
          ++j;
        }
        ASSERT_EQ(region.forbidden, want_mask) << c.name << " box " << k;
      }
    }
  }
}

// The rule: sparse while terms x voxels asked < voxels, decoded once the total reaches it.
TEST(ReaderOnDct, CostRuleDecodesABlockOnceItHasBeenAskedEnough) {
  const DctFile f = make_file(dct_cases()[1]);
  auto r = Reader::open_memory(f.bytes).value();
  const BlockTiling& t = r->container().tiling(Section::kField);
  // Block 0 is a full 5 x 6 x 9 x 4 block of 1080 voxels.
  const IndexBox block = t.block_box(0);
  const uint64_t voxels = static_cast<uint64_t>(t.block_voxels(0));
  float v = 0;
  ASSERT_TRUE(r->value_at(block.lo, &v).is_ok());
  ASSERT_EQ(r->stats().blocks_sparse, 1u) << "one voxel of a block with fewer terms than voxels";
  ASSERT_EQ(r->stats().blocks_decoded, 0u);
  // Ask the same voxel until the block is decoded; the asks it takes give the terms.
  uint64_t asks = 1;
  while (r->stats().blocks_decoded == 0 && asks <= voxels) {
    ASSERT_TRUE(r->value_at(block.lo, &v).is_ok());
    ++asks;
  }
  ASSERT_EQ(r->stats().blocks_decoded, 1u);
  const uint64_t terms = (voxels + asks - 1) / asks;  // the least T with T x asks >= voxels
  EXPECT_GE(terms * asks, voxels);
  EXPECT_LT(terms * (asks - 1), voxels) << "decoded no later than the rule says";
  EXPECT_TRUE(same_bits(v, f.full.field[static_cast<size_t>(f.full.grid.flat_index(block.lo))]))
      << "decoded: bit for bit";
  // A region over a whole block asks every voxel: decoded straight away (no sparse load; the
  // mask's blocks are decoded too), bit for bit.
  Region region;
  const IndexBox other = t.block_box(1);
  ASSERT_TRUE(r->region(other, &region).is_ok());
  EXPECT_EQ(r->stats().blocks_sparse, 1u);
  std::vector<float> want(region.field.size());
  copy_box_out(f.full.grid, other, f.full.field.data(), want.data());
  EXPECT_EQ(0, std::memcmp(want.data(), region.field.data(), want.size() * sizeof(float)));
}

// A mask with all-free, all-forbidden and mixed blocks of edge 3: queries into uniform blocks
// decode nothing and take no cache slot.
TEST(ReaderOnDct, UniformMaskBlocksAnswerWithoutADecode) {
  SampledSpace s = test::irregular_space({{-90, 90, 9}, {-90, 90, 9}, {-90, 90, 6}});
  test::make_smooth(&s);
  for (int64_t i = 0; i < s.grid.size(); ++i) {
    const Coord c = s.grid.voxel_of(i);
    // Block rows 0 of axis 0 all free, rows 1 all forbidden, rows 2 mixed.
    const int64_t row = c[0] / 3;
    s.forbidden[static_cast<size_t>(i)] = row == 0 ? 0 : row == 1 ? 1 : static_cast<uint8_t>((c[1] + c[2]) % 2);
  }
  const auto bytes = test::pack_dct(s, {3}, {3});
  auto r = Reader::open_memory(bytes).value();
  for (int64_t i = 0; i < s.grid.size(); ++i) {
    const Coord c = s.grid.voxel_of(i);
    if (c[0] >= 6) continue;
    bool free = false;
    ASSERT_TRUE(r->is_free_at(c, &free).is_ok());
    ASSERT_EQ(free, s.forbidden[static_cast<size_t>(i)] == 0);
  }
  EXPECT_EQ(r->stats().blocks_decoded, 0u);
  EXPECT_EQ(r->stats().blocks_sparse, 0u);
  Region region;
  ASSERT_TRUE(r->region(IndexBox{{0, 0, 0}, {6, 9, 6}}, &region).is_ok());
  std::vector<uint8_t> want(region.forbidden.size());
  copy_box_out(s.grid, region.box, s.forbidden.data(), want.data());
  EXPECT_EQ(region.forbidden, want);
  const ReaderStats st = r->stats();
  EXPECT_EQ(st.blocks_decoded + st.blocks_sparse, 12u) << "only the region's 2 x 3 x 2 field blocks were loaded";
  const uint64_t before = r->stats().blocks_decoded;
  bool free = true;
  ASSERT_TRUE(r->is_free_at({7, 0, 0}, &free).is_ok());
  EXPECT_EQ(free, s.forbidden[static_cast<size_t>(s.grid.flat_index({7, 0, 0}))] == 0);
  EXPECT_EQ(r->stats().blocks_decoded, before + 1) << "a mixed block is decoded";
}

// A mask block of many tiles: the reader decodes the one tile a query falls in, never a uniform
// tile, and answers every voxel and every region as the true mask.
TEST(ReaderOnDct, TiledMaskBlocksAreReadOneTileAtATime) {
  SampledSpace s = test::irregular_space({{-90, 90, 12}, {-90, 90, 9}, {-90, 90, 7}});
  test::make_smooth(&s);
  int64_t mixed_tiles = 0;
  const BlockTiling tiles = BlockTiling::make(s.grid, std::vector<int64_t>{3}).value();
  for (int64_t i = 0; i < s.grid.size(); ++i) {
    const Coord c = s.grid.voxel_of(i);
    s.forbidden[static_cast<size_t>(i)] =
        c[0] < 3 ? 1 : (c[0] < 6 ? 0 : static_cast<uint8_t>((c[0] + c[1] + c[2]) % 3 == 0));
  }
  for (int64_t t = 0; t < tiles.block_count(); ++t) mixed_tiles += tiles.block_coord(t)[0] >= 2;
  const auto bytes = test::pack_dct(s, {}, {12}, {3});  // one mask block of 4 x 3 x 3 tiles
  auto r = Reader::open_memory(bytes, {.cache_bytes = 64 << 20}).value();
  for (int64_t i = 0; i < s.grid.size(); ++i) {
    bool free = false;
    ASSERT_TRUE(r->is_free_at(s.grid.voxel_of(i), &free).is_ok());
    ASSERT_EQ(free, s.forbidden[static_cast<size_t>(i)] == 0) << i;
    if (i == 0) {
      EXPECT_EQ(r->stats().blocks_decoded, 0u) << "an all-forbidden tile needs no decode";
    }
  }
  EXPECT_EQ(r->stats().blocks_decoded, static_cast<uint64_t>(mixed_tiles)) << "each mixed tile decoded once";
  Region region;
  ASSERT_TRUE(r->region(IndexBox{{2, 1, 1}, {11, 8, 6}}, &region).is_ok());
  std::vector<uint8_t> want(region.forbidden.size());
  copy_box_out(s.grid, region.box, s.forbidden.data(), want.data());
  EXPECT_EQ(region.forbidden, want);
}

// Eight threads on one reader under a 1 MiB cache that keeps evicting, each asking 10 million
// queries under CSPZ_TEST_SCALE=large (100,000 by default, 5,000 under the sanitizers):
// planner-like walks (a step on one axis, now and then a jump anywhere), value and is_free at
// every step. Every answer equals the full decode, which the single-thread tests show a reader
// serves. Run under ThreadSanitizer too (scripts/test.sh --tsan).
TEST(ReaderOnDct, EightThreadsOfManyQueriesUnderAnEvictingCacheAnswerAsTheFullDecode) {
  SampledSpace s = test::irregular_space({{-90, 90, 20}, {-60, 60, 18}, {0, 45, 16}, {-30, 30, 14}, {0, 60, 12}});
  test::make_smooth(&s);
  const std::vector<uint8_t> bytes = test::pack_dct(s, {4}, {8}, {4});
  const SampledSpace full = test::full_decode(bytes);
  const Grid& g = full.grid;
  auto r = Reader::open_memory(bytes, {.cache_bytes = size_t{1} << 20}).value();
  const int64_t queries = test::scaled(10'000'000, 100'000, 5'000);
  std::vector<int64_t> wrong(8, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t) {
    threads.emplace_back([&, t] {
      std::mt19937_64 rng(static_cast<uint64_t>(t) * 7919 + 1);
      Coord v = g.voxel_of(static_cast<int64_t>(rng() % static_cast<uint64_t>(g.size())));
      for (int64_t i = 0; i < queries; ++i) {
        if (rng() % 64 == 0) {
          v = g.voxel_of(static_cast<int64_t>(rng() % static_cast<uint64_t>(g.size())));
        } else {
          const int a = static_cast<int>(rng() % static_cast<uint64_t>(g.rank()));
          v[a] = std::clamp<int64_t>(v[a] + (rng() % 2 == 0 ? -1 : 1), 0, g.shape()[a] - 1);
        }
        int64_t flat = 0;
        for (int a = 0; a < g.rank(); ++a) flat = flat * g.shape()[a] + v[a];
        float value = 0;
        bool free = false;
        if (!r->value_at(v, &value).is_ok() || value != full.field[static_cast<size_t>(flat)]) ++wrong[t];
        if (!r->is_free_at(v, &free).is_ok() || free != (full.forbidden[static_cast<size_t>(flat)] == 0)) ++wrong[t];
      }
    });
  }
  for (auto& th : threads) th.join();
  for (int t = 0; t < 8; ++t) EXPECT_EQ(wrong[t], 0) << "thread " << t;
  const ReaderStats st = r->stats();
  EXPECT_GT(st.evictions, 0u) << "the cache must evict";
  EXPECT_GT(st.cache_hits, 0u);
}

// Eight threads on one reader over a blocked DCT file, with a cache of a few blocks: blocks are
// loaded sparse, decoded in place by the cost rule and evicted while other threads read them.
// Every answer equals the full decode. Run under ThreadSanitizer too
// (scripts/test.sh --tsan).
TEST(ReaderOnDct, EightThreadsOnSparseAndDecodedBlocksAnswerAsTheFullDecode) {
  const DctFile f = make_file(dct_cases()[1]);
  const Grid& g = f.full.grid;
  // Room for about three decoded field blocks of 1080 voxels.
  auto r = Reader::open_memory(f.bytes, {.cache_bytes = 16000}).value();
  std::vector<int> wrong(8, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t) {
    threads.emplace_back([&, t] {
      std::mt19937_64 rng(static_cast<uint64_t>(t) + 99);
      Region region;
      for (int i = 0; i < 3000; ++i) {
        // Half the queries in a hot corner (blocks 0 and 1), so that blocks get decoded.
        const int64_t flat = static_cast<int64_t>(rng() % static_cast<uint64_t>(i % 2 == 0 ? 1000 : g.size()));
        const Coord v = g.voxel_of(flat);
        float value = 0;
        bool free = false;
        if (!r->value_at(v, &value).is_ok() || value != f.full.field[static_cast<size_t>(flat)]) ++wrong[t];
        if (!r->is_free_at(v, &free).is_ok() || free != (f.full.forbidden[static_cast<size_t>(flat)] == 0)) ++wrong[t];
        if (i % 50 == 0) {
          std::vector<double> q(static_cast<size_t>(g.rank()));
          g.angles_of(v, q);
          if (!r->neighbourhood(q, 1, &region).is_ok()) ++wrong[t];
        }
      }
    });
  }
  for (auto& th : threads) th.join();
  for (int t = 0; t < 8; ++t) EXPECT_EQ(wrong[t], 0) << "thread " << t;
  const ReaderStats st = r->stats();
  EXPECT_GT(st.blocks_sparse, 0u);
  EXPECT_GT(st.evictions, 0u);
}

}  // namespace
}  // namespace cspz
