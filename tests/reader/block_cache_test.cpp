#include "reader/block_cache.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <random>
#include <thread>
#include <vector>

namespace cspz::detail {
namespace {

// A block's bytes in these tests: word i of block b is b * 1000003 + i, so any mix-up of
// blocks or slots shows.
uint64_t word(int64_t block, size_t i) { return static_cast<uint64_t>(block) * 1000003u + i; }

Status fill(int64_t block, std::span<uint8_t> slot, size_t words) {
  for (size_t i = 0; i < words; ++i) {
    const uint64_t w = word(block, i);
    std::memcpy(slot.data() + 8 * i, &w, 8);
  }
  return Status::ok();
}

bool holds_block(const BlockCache::Pin& pin, int64_t block, size_t words) {
  for (size_t i = 0; i < words; ++i) {
    uint64_t w;
    std::memcpy(&w, pin.data() + 8 * i, 8);
    if (w != word(block, i)) return false;
  }
  return true;
}

TEST(BlockCache, BudgetBuysWholeSlotsAndAtLeastOne) {
  EXPECT_EQ(BlockCache::slots_for_budget(0, 100, 10), 1u);
  EXPECT_EQ(BlockCache::slots_for_budget(127, 100, 10), 1u);  // slots round up to 128 bytes
  EXPECT_EQ(BlockCache::slots_for_budget(256, 100, 10), 2u);
  EXPECT_EQ(BlockCache::slots_for_budget(64u << 20, 1u << 20, 1000), 64u);
  EXPECT_EQ(BlockCache::slots_for_budget(64u << 20, 1u << 20, 9), 9u);  // no slot without a block
}

TEST(BlockCache, LoadsOnMissAndHitsAfter) {
  BlockCache cache(10, 64, 4);
  int loads = 0;
  auto load = [&](int64_t b) {
    return [&, b](std::span<uint8_t> s) {
      ++loads;
      return fill(b, s, 8);
    };
  };
  BlockCache::Pin pin;
  ASSERT_TRUE(cache.pin(3, load(3), &pin).is_ok());
  EXPECT_TRUE(holds_block(pin, 3, 8));
  ASSERT_TRUE(cache.pin(5, load(5), &pin).is_ok());
  EXPECT_TRUE(holds_block(pin, 5, 8));
  ASSERT_TRUE(cache.pin(3, load(3), &pin).is_ok());
  EXPECT_TRUE(holds_block(pin, 3, 8));
  EXPECT_EQ(loads, 2);
  const auto st = cache.stats();
  EXPECT_EQ(st.loads, 2u);
  EXPECT_EQ(st.hits, 1u);
  EXPECT_EQ(st.evictions, 0u);
}

TEST(BlockCache, OneSlotServesEveryBlockInTurn) {
  BlockCache cache(6, 64, 1);
  BlockCache::Pin pin;
  for (int round = 0; round < 3; ++round) {
    for (int64_t b = 0; b < 6; ++b) {
      ASSERT_TRUE(cache
                      .pin(
                          b, [b](std::span<uint8_t> s) { return fill(b, s, 8); }, &pin)
                      .is_ok());
      EXPECT_TRUE(holds_block(pin, b, 8));
    }
  }
  EXPECT_EQ(cache.stats().loads, 18u);
  EXPECT_EQ(cache.stats().evictions, 17u);
}

// The CLOCK policy, modelled independently: slots with a block and a reference bit, a hand
// that clears set bits and takes the first slot whose bit is clear. Returns the loads.
int clock_model_loads(const std::vector<int64_t>& uses, size_t slots) {
  std::vector<int64_t> block(slots, -1);
  std::vector<bool> ref(slots, false);
  size_t hand = 0;
  int loads = 0;
  for (int64_t b : uses) {
    bool hit = false;
    for (size_t s = 0; s < slots; ++s) {
      if (block[s] == b) {
        ref[s] = true;
        hit = true;
      }
    }
    if (hit) continue;
    while (ref[hand] && block[hand] >= 0) {
      ref[hand] = false;
      hand = (hand + 1) % slots;
    }
    block[hand] = b;
    ref[hand] = true;
    hand = (hand + 1) % slots;
    ++loads;
  }
  return loads;
}

TEST(BlockCache, EvictsAsTheClockPolicyDoes) {
  std::mt19937_64 rng(3);
  for (size_t slots : {size_t{1}, size_t{2}, size_t{5}}) {
    // A skewed stream: low blocks are much more frequent, so eviction choices matter.
    std::vector<int64_t> uses;
    std::geometric_distribution<int64_t> pick(0.3);
    for (int i = 0; i < 2000; ++i) uses.push_back(std::min<int64_t>(pick(rng), 19));
    BlockCache cache(20, 64, slots);
    BlockCache::Pin pin;
    for (int64_t b : uses) {
      ASSERT_TRUE(cache
                      .pin(
                          b, [b](std::span<uint8_t> s) { return fill(b, s, 8); }, &pin)
                      .is_ok());
      ASSERT_TRUE(holds_block(pin, b, 8));
    }
    EXPECT_EQ(cache.stats().loads, static_cast<uint64_t>(clock_model_loads(uses, slots))) << slots << " slots";
  }
}

TEST(BlockCache, AFailedLoadGivesBackTheSlotAndIsRetried) {
  BlockCache cache(4, 64, 1);
  BlockCache::Pin pin;
  Status st = cache.pin(
      2, [](std::span<uint8_t>) { return Status::corruption("field block 2: checksum"); }, &pin);
  EXPECT_EQ(st.code(), StatusCode::kCorruption);
  EXPECT_FALSE(pin.holds(&cache, 2));
  ASSERT_TRUE(cache
                  .pin(
                      1, [](std::span<uint8_t> s) { return fill(1, s, 8); }, &pin)
                  .is_ok());
  EXPECT_TRUE(holds_block(pin, 1, 8));
  int tries = 0;
  st = cache.pin(
      2,
      [&](std::span<uint8_t> s) {
        ++tries;
        return fill(2, s, 8);
      },
      &pin);
  ASSERT_TRUE(st.is_ok());
  EXPECT_EQ(tries, 1);
  EXPECT_TRUE(holds_block(pin, 2, 8));
}

// Eight threads pin random blocks of a cache much smaller than the set of blocks; every pin
// must see its own block's bytes. Run under ThreadSanitizer too (see BENCHMARKS.md, Reader).
TEST(BlockCache, EightThreadsSeeOnlyTheirOwnBlocks) {
  constexpr int64_t kBlocks = 64;
  constexpr size_t kWords = 64;
  for (size_t slots : {size_t{1}, size_t{3}, size_t{16}, size_t{64}}) {
    BlockCache cache(kBlocks, kWords * 8, slots);
    std::atomic<uint64_t> loads{0};
    std::vector<int> wrong(8, 0);
    std::vector<std::thread> threads;
    for (int t = 0; t < 8; ++t) {
      threads.emplace_back([&, t] {
        std::mt19937_64 rng(static_cast<uint64_t>(t) + 17 * slots);
        std::uniform_int_distribution<int64_t> pick(0, kBlocks - 1);
        BlockCache::Pin pin;
        for (int i = 0; i < 4000; ++i) {
          const int64_t b = pick(rng);
          Status st = cache.pin(
              b,
              [&, b](std::span<uint8_t> s) {
                loads.fetch_add(1, std::memory_order_relaxed);
                return fill(b, s, kWords);
              },
              &pin);
          if (!st.is_ok() || !holds_block(pin, b, kWords)) ++wrong[t];
        }
      });
    }
    for (auto& th : threads) th.join();
    for (int t = 0; t < 8; ++t) EXPECT_EQ(wrong[t], 0) << "thread " << t << ", " << slots << " slots";
    const auto st = cache.stats();
    EXPECT_EQ(st.hits + st.loads, 8u * 4000u);
    EXPECT_EQ(st.loads, loads.load());
    if (slots == kBlocks) {
      EXPECT_EQ(st.loads, static_cast<uint64_t>(kBlocks));  // never evicts
    }
  }
}

// A load may tag its slot; reload rewrites a block in place only while no other pin holds it,
// and starts its asked count again.
TEST(BlockCache, ReloadRewritesABlockInPlaceOnlyWhenPinnedAlone) {
  BlockCache cache(4, 64, 2);
  BlockCache::Pin pin, other;
  const auto tagged = [](uint8_t tag, uint64_t fill_with) {
    return [tag, fill_with](std::span<uint8_t> s, uint8_t* t) {
      std::memset(s.data(), static_cast<int>(fill_with), s.size());
      *t = tag;
      return Status::ok();
    };
  };
  ASSERT_TRUE(cache.pin(1, tagged(7, 0x11), &pin).is_ok());
  EXPECT_EQ(pin.tag(), 7);
  EXPECT_EQ(pin.add_asked(5), 5u);
  EXPECT_EQ(pin.add_asked(2), 7u);
  // Another holder: no reload.
  ASSERT_TRUE(cache.pin(1, tagged(9, 0x22), &other).is_ok());
  bool reloaded = true;
  ASSERT_TRUE(cache.reload(&pin, tagged(3, 0x33), &reloaded).is_ok());
  EXPECT_FALSE(reloaded);
  EXPECT_EQ(pin.data()[0], 0x11);
  other.release();
  ASSERT_TRUE(cache.reload(&pin, tagged(3, 0x33), &reloaded).is_ok());
  EXPECT_TRUE(reloaded);
  EXPECT_TRUE(pin.holds(&cache, 1));
  EXPECT_EQ(pin.tag(), 3);
  EXPECT_EQ(pin.data()[63], 0x33);
  EXPECT_EQ(pin.add_asked(1), 1u);
  EXPECT_EQ(cache.stats().loads, 2u);
  // A failed reload drops the block: the next pin loads it again.
  ASSERT_FALSE(cache
                   .reload(
                       &pin, [](std::span<uint8_t>) { return Status::corruption("bad"); }, &reloaded)
                   .is_ok());
  EXPECT_FALSE(pin.holds(&cache, 1));
  ASSERT_TRUE(cache.pin(1, tagged(4, 0x44), &pin).is_ok());
  EXPECT_EQ(pin.tag(), 4);
  EXPECT_EQ(cache.stats().loads, 3u);
}

}  // namespace
}  // namespace cspz::detail
