// A tiled mask held whole (src/reader/resident_tiles.h): when the records of every tile fit the
// mask's share of the budget, each tile a query meets is held in compact form and answered from
// it ever after. The answers equal the true mask on every voxel whether the mask is held or not,
// from one thread or eight, and a file whose counts of mixed cells are false gives errors, never
// a wrong answer.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "../mask/test_masks.h"
#include "cspz/reader.h"
#include "dct_test_file.h"

namespace cspz {
namespace {

// A 4-joint space with smooth obstacles (many uniform cells, a few thousand mixed ones) and a
// smooth field.
SampledSpace obstacle_space() {
  SampledSpace s = testing::smooth_space({17, 16, 15, 14}, 4);
  test::make_smooth(&s);
  return s;
}

EncodedMask tiled_mask(const SampledSpace& s) {
  MaskOptions mo;
  mo.tile_edge = {4};
  mo.block_edge = {8};  // several chunks
  return encode_mask(s, mo).value();
}

std::vector<uint8_t> pack(const SampledSpace& s, const EncodedMask& mask) {
  CompressOptions options;
  options.codec = FieldCodec::kDct;
  options.threads = 1;
  options.fill = std::nullopt;
  return test::pack_space(s, options, mask);
}

int64_t coded_tiles(const EncodedMask& mask) {
  return nlohmann::json::parse(mask.metadata)["mixed"]["tiles"].get<int64_t>();
}

// Every voxel's is_free_at against the true mask; the count of wrong answers.
int wrong_answers(const Reader& r, const SampledSpace& s, int first = 0, int step = 1) {
  int wrong = 0;
  for (int64_t i = first; i < s.grid.size(); i += step) {
    bool free = false;
    const Status st = r.is_free_at(s.grid.voxel_of(i), &free);
    wrong += !st.is_ok() || free == (s.forbidden[static_cast<size_t>(i)] != 0);
  }
  return wrong;
}

TEST(ResidentMask, TilesMetAreHeldAndAnsweredWithoutADecodeAfterwards) {
  const SampledSpace s = obstacle_space();
  const EncodedMask mask = tiled_mask(s);
  ASSERT_GT(coded_tiles(mask), 20);
  const std::vector<uint8_t> file = pack(s, mask);
  ASSERT_FALSE(file.empty());
  auto r = Reader::open_memory(file, {.cache_bytes = 1 << 20}).value();
  EXPECT_EQ(r->stats().mask_tiles_held, 0u);
  EXPECT_EQ(wrong_answers(*r, s), 0);
  EXPECT_EQ(r->stats().mask_tiles_held, static_cast<uint64_t>(coded_tiles(mask)));
  // A second pass decodes nothing: every mixed cell is answered from a held record.
  const uint64_t decoded = r->stats().blocks_decoded;
  EXPECT_EQ(wrong_answers(*r, s), 0);
  EXPECT_EQ(r->stats().blocks_decoded, decoded);
}

TEST(ResidentMask, AMaskThatDoesNotFitOrHasNoCountsIsCachedAsBefore) {
  const SampledSpace s = obstacle_space();
  EncodedMask mask = tiled_mask(s);
  {
    // A budget of 0: one block of each section, no records.
    const std::vector<uint8_t> file = pack(s, mask);
    auto r = Reader::open_memory(file, {.cache_bytes = 0}).value();
    EXPECT_EQ(wrong_answers(*r, s), 0);
    EXPECT_EQ(r->stats().mask_tiles_held, 0u);
  }
  nlohmann::json m = nlohmann::json::parse(mask.metadata);
  m.erase("mixed");
  m["codec_version"] = 5;  // a file of version 5, which has no counts
  mask.metadata = m.dump();
  const std::vector<uint8_t> file = pack(s, mask);
  auto r = Reader::open_memory(file, {.cache_bytes = 1 << 20}).value();
  EXPECT_EQ(wrong_answers(*r, s), 0);
  EXPECT_EQ(r->stats().mask_tiles_held, 0u);
}

// Fewer mixed groups than the tiles hold: the records outgrow their memory, and the queries that
// would need more are errors, never wrong answers.
TEST(ResidentMask, FalseCountsOfMixedGroupsAreErrorsNotWrongAnswers) {
  const SampledSpace s = obstacle_space();
  EncodedMask mask = tiled_mask(s);
  nlohmann::json m = nlohmann::json::parse(mask.metadata);
  m["mixed"]["groups"] = m["mixed"]["groups"].get<int64_t>() / 2;
  mask.metadata = m.dump();
  const std::vector<uint8_t> file = pack(s, mask);
  auto r = Reader::open_memory(file, {.cache_bytes = 1 << 20}).value();
  int errors = 0, wrong = 0;
  for (int64_t i = 0; i < s.grid.size(); ++i) {
    bool free = false;
    const Status st = r->is_free_at(s.grid.voxel_of(i), &free);
    if (!st.is_ok()) {
      EXPECT_EQ(st.code(), StatusCode::kCorruption) << st.to_string();
      ++errors;
    } else {
      wrong += free == (s.forbidden[static_cast<size_t>(i)] != 0);
    }
  }
  EXPECT_GT(errors, 0);
  EXPECT_EQ(wrong, 0);
}

TEST(ResidentMask, EightThreadsHoldEveryTileOnceAndAnswerAsOne) {
  const SampledSpace s = obstacle_space();
  const EncodedMask mask = tiled_mask(s);
  const std::vector<uint8_t> file = pack(s, mask);
  auto r = Reader::open_memory(file, {.cache_bytes = 1 << 20}).value();
  std::vector<int> wrong(8);
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t)
    threads.emplace_back([&, t] { wrong[static_cast<size_t>(t)] = wrong_answers(*r, s, t, 8); });
  for (auto& th : threads) th.join();
  for (int t = 0; t < 8; ++t) EXPECT_EQ(wrong[static_cast<size_t>(t)], 0) << "thread " << t;
  EXPECT_EQ(r->stats().mask_tiles_held, static_cast<uint64_t>(coded_tiles(mask)));
}

}  // namespace
}  // namespace cspz
