// Once open, the read path allocates nothing: counted with a replaced global operator new.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "alloc_counter.h"
#include "reader/block_cache.h"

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
    Status st = cache.pin(b, [b](std::span<uint8_t> s) {
      std::memset(s.data(), static_cast<int>(b), s.size());
      return Status::ok();
    }, &pin);
    if (!st.is_ok()) break;
    sum += pin.data()[17];
  }
  const uint64_t after = g_allocations.load();
  EXPECT_EQ(after - before, 0u);
  EXPECT_GT(cache.stats().evictions, 1000u);  // misses were exercised
  EXPECT_GT(sum, 0u);
}

}  // namespace
}  // namespace cspz
