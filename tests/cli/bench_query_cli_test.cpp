// cspz bench query from the outside: the keys a planner's figures need are there and sane, and
// the cold figures came from blocks the reader had not cached, by its own counters: one load per
// section a cold query asks, as many queries as the tilings give distinct blocks.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../container/temp_dir.h"
#include "cspz/cspz.h"
#include "cspz/raw_io.h"
#include "run_tool.h"

namespace cspz {
namespace {

using testing::run_tool;
using testing::split_words;
using testing::TempDir;

constexpr int64_t kShape[] = {7, 5, 4, 3};

// Forbidden where c0 >= 4 (whole blocks of edge 2 all forbidden), at a few voxels of c0 == 3
// (mixed blocks), free elsewhere (all-free blocks); the field is smooth and defined everywhere.
SampledSpace bench_space() {
  SampledSpace s;
  s.grid = Grid::make({{-90, 90, 7}, {-60, 60, 5}, {0, 90, 4}, {-10, 10, 3}}).value();
  for (int64_t i = 0; i < s.grid.size(); ++i) {
    const Coord c = s.grid.voxel_of(i);
    s.forbidden.push_back(static_cast<uint8_t>(c[0] >= 4 || (c[0] == 3 && c[1] == 0)));
    s.field.push_back(static_cast<float>(std::sin(0.3 * c[0]) + 0.2 * c[1] - 0.1 * c[2] * c[3]));
  }
  return s;
}

int64_t blocks_of_edge(int64_t edge) {
  int64_t n = 1;
  for (const int64_t samples : kShape) n *= (samples + edge - 1) / edge;
  return n;
}

// Mask blocks of edge `edge` that are all free or all forbidden.
int64_t uniform_blocks(const SampledSpace& s, int64_t edge) {
  int64_t uniform = 0;
  for (int64_t b0 = 0; b0 < kShape[0]; b0 += edge)
    for (int64_t b1 = 0; b1 < kShape[1]; b1 += edge)
      for (int64_t b2 = 0; b2 < kShape[2]; b2 += edge)
        for (int64_t b3 = 0; b3 < kShape[3]; b3 += edge) {
          int forbidden = 0, voxels = 0;
          for (int64_t i0 = b0; i0 < std::min(b0 + edge, kShape[0]); ++i0)
            for (int64_t i1 = b1; i1 < std::min(b1 + edge, kShape[1]); ++i1)
              for (int64_t i2 = b2; i2 < std::min(b2 + edge, kShape[2]); ++i2)
                for (int64_t i3 = b3; i3 < std::min(b3 + edge, kShape[3]); ++i3) {
                  forbidden +=
                      s.forbidden[static_cast<size_t>(((i0 * kShape[1] + i1) * kShape[2] + i2) * kShape[3] + i3)];
                  ++voxels;
                }
          uniform += forbidden == 0 || forbidden == voxels;
        }
  return uniform;
}

nlohmann::json bench(const std::string& map, const std::string& flags, size_t cache_bytes = 65536) {
  const auto run = run_tool(split_words("bench query " + map + " --json --queries 2000 --cache-bytes " +
                                        std::to_string(cache_bytes) + " " + flags));
  EXPECT_EQ(run.exit_code, 0) << run.err;
  return nlohmann::json::parse(run.out);
}

// The counters of one cold run: its queries, the blocks they loaded and the lookups that hit
// the cache (none, unless the field was loaded at open).
void expect_cold(const nlohmann::json& j, const char* run, int64_t queries, int64_t loads, int64_t hits = 0) {
  const auto& c = j.at("cold_loads").at(run);
  EXPECT_EQ(c.at("queries"), queries) << run;
  EXPECT_EQ(c.at("blocks_decoded").get<int64_t>() + c.at("blocks_sparse").get<int64_t>(), loads) << run;
  EXPECT_EQ(c.at("cache_hits"), hits) << run;
}

void expect_sane_figures(const nlohmann::json& j) {
  for (const char* key : {"cold_query_us", "cold_value_us", "cold_is_free_us", "cold_query_us_c_api",
                          "cold_value_us_c_api", "cold_block_decode_us", "random_queries_per_s",
                          "array_random_queries_per_s", "random_slowdown_vs_array", "warm_queries_per_s",
                          "array_queries_per_s", "warm_slowdown_vs_array", "neighbourhood3_us", "neighbourhood5_us"}) {
    for (const auto* figures : {&j, &j.at("cpu")}) {
      ASSERT_TRUE(figures->contains(key)) << key;
      const double v = figures->at(key).get<double>();
      EXPECT_TRUE(std::isfinite(v) && v >= 0) << key << " " << v;
    }
    // Wall time is never zero, whatever the clock's resolution on a fast run.
    EXPECT_GT(j.at(key).get<double>(), 0) << key;
  }
  EXPECT_EQ(j.at("random_queries"), 2000);
  EXPECT_EQ(j.at("queries"), 2000);
}

// Raw codecs (cspz pack) tell no uniform mask block: every cold query loads its field block and
// its mask block. Mask blocks of edge 2 are the finer tiling (48 against 12 field blocks of
// edge 3), so there is one cold query per mask block, and a reader's run holds at most one
// query per field block.
TEST(BenchQueryCli, EveryColdQueryLoadsItsBlocks) {
  TempDir dir;
  const SampledSpace s = bench_space();
  ASSERT_TRUE(write_raw(dir.file("raw.h5"), s).is_ok());
  const std::string map = dir.file("packed.cspz");
  ASSERT_EQ(run_tool(split_words("pack " + dir.file("raw.h5") + " -o " + map + " --block 3 --mask-block 2")).exit_code,
            0);
  const int64_t field_blocks = blocks_of_edge(3), mask_blocks = blocks_of_edge(2);
  ASSERT_EQ(field_blocks, 12);
  ASSERT_EQ(mask_blocks, 48);

  const nlohmann::json j = bench(map, "");
  expect_sane_figures(j);
  EXPECT_EQ(j.at("cold_queries"), mask_blocks);
  EXPECT_GE(j.at("cold_readers").get<int64_t>(), mask_blocks / field_blocks);
  EXPECT_EQ(j.at("cold_mask_blocks_uniform"), 0);
  expect_cold(j, "query", mask_blocks, 2 * mask_blocks);
  expect_cold(j, "value", mask_blocks, mask_blocks);
  expect_cold(j, "is_free", mask_blocks, mask_blocks);
  EXPECT_EQ(j.at("cold_loads").at("c_api").at("queries"), mask_blocks);
  EXPECT_EQ(j.at("cold_loads").at("c_api_value").at("queries"), mask_blocks);
  EXPECT_EQ(j.at("answers_match_array"), true);

  const std::vector<uint8_t> bytes = testing::read_file_bytes(map);
  EXPECT_EQ(j.at("file_bytes"), bytes.size());
  size_t work = 0;
  ASSERT_EQ(cspz_work_size(bytes.data(), bytes.size(), 65536, &work, nullptr), CSPZ_OK);
  EXPECT_EQ(j.at("work_bytes"), work);
  // The budget holds every block, so each has a slot of the largest block's decoded size
  // (3^4 float32 and 2^4 mask bytes); what is left is the C reader's own state, a few bytes.
  const nlohmann::json& parts = j.at("work_bytes_parts");
  EXPECT_GE(parts.at("field_cache").get<int64_t>(), field_blocks * 81 * 4);
  EXPECT_GE(parts.at("mask_cache").get<int64_t>(), mask_blocks * 16);
  EXPECT_GT(parts.at("decode_scratch").get<int64_t>(), 0);
  EXPECT_GT(parts.at("c_reader").get<int64_t>(), 0);
  EXPECT_LT(parts.at("c_reader").get<int64_t>(), 4096);

  const nlohmann::json few = bench(map, "--cold-blocks 5");
  EXPECT_EQ(few.at("cold_queries"), 5);
  expect_cold(few, "query", 5, 10);
}

// `s` written raw in `dir`, then `cspz compress` with `flags`; the map's path.
std::string compressed(const TempDir& dir, const SampledSpace& s, const std::string& flags) {
  EXPECT_TRUE(write_raw(dir.file("raw.h5"), s).is_ok());
  const std::string map = dir.file("coded.cspz");
  EXPECT_EQ(run_tool(split_words("compress " + dir.file("raw.h5") + " -o " + map + " " + flags)).exit_code, 0);
  return map;
}

// A lossless mask answers all-free and all-forbidden blocks from their class, without a load.
TEST(BenchQueryCli, UniformMaskBlocksAreAnsweredWithoutALoad) {
  TempDir dir;
  const SampledSpace s = bench_space();
  const std::string map = compressed(dir, s, "--field-codec dct --block 3 --mask-block 2 --mask-tile 2");
  const int64_t cold = blocks_of_edge(2), uniform = uniform_blocks(s, 2);
  ASSERT_GT(uniform, 0);
  ASSERT_LT(uniform, cold);

  const nlohmann::json j = bench(map, "");
  expect_sane_figures(j);
  EXPECT_EQ(j.at("cold_queries"), cold);
  EXPECT_EQ(j.at("cold_mask_blocks_uniform"), uniform);
  expect_cold(j, "query", cold, 2 * cold - uniform);
  expect_cold(j, "value", cold, cold);
  expect_cold(j, "is_free", cold, cold - uniform);
  EXPECT_EQ(j.at("field_loaded_at_open"), false);
}

// A tt field is one block that the reader loads at open: every cold value hits it, and the
// cold queries are the mask tiles', all in one reader. A budget below the 1,680 decoded bytes
// keeps it sparse (else the cost rule may decode it in place, once, during the run).
TEST(BenchQueryCli, ATensorTrainFieldIsLoadedAtOpen) {
  TempDir dir;
  const SampledSpace s = bench_space();
  const std::string map = compressed(dir, s, "--field-codec tt --mask-block 2 --mask-tile 2");
  const int64_t cold = blocks_of_edge(2), uniform = uniform_blocks(s, 2);
  const nlohmann::json j = bench(map, "", 1024);
  expect_sane_figures(j);
  EXPECT_EQ(j.at("field_loaded_at_open"), true);
  EXPECT_EQ(j.at("cold_queries"), cold);
  EXPECT_EQ(j.at("cold_readers"), 1);
  expect_cold(j, "query", cold, cold - uniform, cold);
  expect_cold(j, "value", cold, 0, cold);
  expect_cold(j, "is_free", cold, cold - uniform);
  EXPECT_EQ(j.at("answers_match_array"), true);
}

TEST(BenchQueryCli, BadOptionsExit2) {
  TempDir dir;
  ASSERT_TRUE(write_raw(dir.file("raw.h5"), bench_space()).is_ok());
  const std::string map = dir.file("packed.cspz");
  ASSERT_EQ(run_tool(split_words("pack " + dir.file("raw.h5") + " -o " + map)).exit_code, 0);
  for (const std::string flag : {"--cold-blocks", "--budget-seconds", "--queries"}) {
    const auto run = run_tool(split_words("bench query " + map + " " + flag + " 0"));
    EXPECT_EQ(run.exit_code, 2) << flag;
    EXPECT_NE(run.err.find(flag), std::string::npos) << run.err;
  }
}

}  // namespace
}  // namespace cspz
