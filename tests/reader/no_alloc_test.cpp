// Once open, the read path allocates nothing: counted with a replaced global operator new.
#include <gtest/gtest.h>

#include <cstring>
#include <nlohmann/json.hpp>
#include <random>

#include "../robot/test_scale.h"
#include "alloc_counter.h"
#include "cspz/reader.h"
#include "dct_test_file.h"
#include "reader/block_cache.h"
#include "test_space.h"

namespace cspz {
namespace {

using test::g_allocations;

TEST(NoAllocation, AMillionCachePinsWithMissesAndEvictions) {
  detail::BlockCache cache(100, 256, 7);
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int64_t> pick(0, 99);
  detail::BlockCache::Pin pin;
  uint64_t sum = 0;
  const uint64_t before = g_allocations.load();
  for (int i = 0; i < 1000000; ++i) {
    const int64_t b = pick(rng);
    Status st = cache.pin(
        b,
        [b](std::span<uint8_t> s) {
          std::memset(s.data(), static_cast<int>(b), s.size());
          return Status::ok();
        },
        &pin);
    if (!st.is_ok()) break;
    sum += pin.data()[17];
  }
  const uint64_t after = g_allocations.load();
  EXPECT_EQ(after - before, 0u);
  EXPECT_GT(cache.stats().evictions, 1000u);  // misses were exercised
  EXPECT_GT(sum, 0u);
}

// A million mixed queries (a tenth of that under the sanitizers, CSPZ_TEST_SCALE=small), each
// one of: nearest and linear values, free-ness, neighbourhoods.
const int kQueries = test::scaled(1000000, 100000);

// kQueries queries on an open reader: the count of allocations they make. REQUIRES: the
// reader's budget makes them load and evict blocks.
uint64_t allocations_of_the_queries(const Reader& reader, const Grid& grid) {
  std::mt19937_64 rng(6);
  std::vector<std::vector<double>> qs(4096, std::vector<double>(4));
  for (auto& q : qs) {
    for (int a = 0; a < 4; ++a) {
      const Axis& ax = grid.axis(a);
      q[static_cast<size_t>(a)] = std::uniform_real_distribution<double>(ax.min_deg, ax.max_deg)(rng);
    }
  }
  const Reader* r = &reader;
  Region region;
  if (!r->neighbourhood(qs[0], 1, &region).is_ok()) {  // sizes the region's storage
    ADD_FAILURE() << "the first neighbourhood failed";
    return ~uint64_t{0};
  }
  double sum = 0;
  int failures = 0;
  const uint64_t before = g_allocations.load();
  for (int i = 0; i < kQueries; ++i) {
    const auto& q = qs[static_cast<size_t>(i) % qs.size()];
    float v = 0;
    bool free = false;
    switch (i % 16 == 15 ? 3 : i % 3) {
      case 0:
        failures += !r->value(q, Interpolation::kNearest, &v).is_ok();
        break;
      case 1:
        failures += !r->value(q, Interpolation::kLinear, &v).is_ok();
        break;
      case 2:
        failures += !r->is_free(q, &free).is_ok();
        break;
      default:
        failures += !r->neighbourhood(q, 1, &region).is_ok() || region.field.size() > 81;
        break;
    }
    sum += v + free;
  }
  const uint64_t after = g_allocations.load();
  EXPECT_EQ(failures, 0);
  EXPECT_NE(sum, 0.0);
  return after - before;
}

TEST(NoAllocation, AMillionReaderQueriesOnceOpen) {
  const SampledSpace space = test::irregular_space({{-90, 90, 9}, {-90, 90, 8}, {-45, 45, 7}, {0, 60, 11}});
  const auto bytes = test::pack(space, {3, 3, 3, 3}, {4, 2, 7, 5});
  // A budget of about half the blocks, so that queries keep loading and evicting.
  auto r = Reader::open_memory(bytes, {.cache_bytes = 40000}).value();
  EXPECT_EQ(allocations_of_the_queries(*r, space.grid), 0u);
  EXPECT_GT(r->stats().evictions, static_cast<uint64_t>(kQueries / 1000));
}

// The same on a DCT field (blocks loaded in sparse form, decoded in place by the cost rule,
// evicted and loaded again) with a lossless coded mask (mixed tiles decoded by the mixing
// predictor): every decode runs in the reader's scratch. `held`: the mask keeps its counts of
// mixed cells, so that the reader holds its tiles whole once met (resident_tiles.h); without
// them, its tiles are cached and evicted like the field's blocks.
void expect_no_allocation_on_a_dct_field_and_a_lossless_mask(bool held) {
  SampledSpace space = test::irregular_space({{-90, 90, 12}, {-60, 60, 10}, {0, 45, 9}, {-30, 30, 8}});
  test::make_smooth(&space);
  CompressOptions options;
  options.codec = FieldCodec::kDct;
  options.block_edge = {5, 6, 9, 4};
  options.threads = 1;
  options.fill = std::nullopt;
  MaskOptions mo;
  mo.tile_edge = {3};
  mo.block_edge = {3};
  EncodedMask mask = encode_mask(space, mo).value();
  if (!held) {
    nlohmann::json m = nlohmann::json::parse(mask.metadata);
    m.erase("mixed");
    m["codec_version"] = 5;  // a file of version 5, which has no counts
    mask.metadata = m.dump();
  }
  const auto bytes = test::pack_space(space, options, mask);
  // Field blocks of 1080 voxels (4320 bytes decoded), mask blocks of 27: room for a few of each.
  auto r = Reader::open_memory(bytes, {.cache_bytes = 16000}).value();
  ASSERT_EQ(r->container().metadata().section(Section::kField).codec, kDctCodecName);
  ASSERT_EQ(r->container().metadata().section(Section::kMask).codec, mask_codec_name(MaskScheme::kLossless));
  EXPECT_EQ(allocations_of_the_queries(*r, space.grid), 0u);
  const ReaderStats stats = r->stats();
  EXPECT_GT(stats.evictions, static_cast<uint64_t>(kQueries / 1000));
  EXPECT_GT(stats.blocks_sparse,
            static_cast<uint64_t>(kQueries / 1000));  // field blocks loaded sparse, again and again
  EXPECT_GT(stats.blocks_decoded,
            static_cast<uint64_t>(kQueries / 1000));  // field blocks decoded in place, mixed mask tiles
  if (held) {
    EXPECT_GT(stats.mask_tiles_held, 100u);
  } else {
    EXPECT_EQ(stats.mask_tiles_held, 0u);
  }
}

TEST(NoAllocation, AMillionReaderQueriesOnADctFieldAndALosslessMask) {
  expect_no_allocation_on_a_dct_field_and_a_lossless_mask(false);
}

TEST(NoAllocation, AMillionReaderQueriesOnADctFieldAndALosslessMaskHeldWhole) {
  expect_no_allocation_on_a_dct_field_and_a_lossless_mask(true);
}

}  // namespace
}  // namespace cspz
