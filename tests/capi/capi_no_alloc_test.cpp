// The C API allocates nothing once cspz_open has returned: counted with a replaced global
// operator new across many queries (value nearest and linear, is_free) on a raw-codec file with
// a cache that keeps evicting, so that loads, evictions and hits all run. (DCT-coded blocks do
// not pass yet: the coefficient decoder allocates its models for each block it parses, and the
// inverse transform its tile; see cspz.h.) A tensor-train field, loaded at open, allocates nothing
// either.
#include <gtest/gtest.h>

#include <cstdlib>
#include <random>

#include "alloc_counter.h"
#include "cspz/cspz.h"
#include "dct_test_file.h"
#include "test_space.h"

namespace cspz {
namespace {

using test::g_allocations;

struct AlignedWork {
  explicit AlignedWork(size_t n) : bytes(std::aligned_alloc(64, (n + 63) / 64 * 64)) {}
  ~AlignedWork() { std::free(bytes); }
  void* bytes;
};

// Opens `file` with `cache_bytes`, then counts the allocations of `queries` queries at random
// angles.
uint64_t allocations_of_queries(const std::vector<uint8_t>& file, const Grid& grid, size_t cache_bytes, int queries) {
  cspz_error err;
  size_t need = 0;
  EXPECT_EQ(cspz_work_size(file.data(), file.size(), cache_bytes, &need, &err), CSPZ_OK) << err.message;
  AlignedWork work(need);
  cspz_reader* r = nullptr;
  EXPECT_EQ(cspz_open(file.data(), file.size(), cache_bytes, work.bytes, need, &r, &err), CSPZ_OK) << err.message;
  if (r == nullptr) return ~uint64_t{0};
  std::mt19937_64 rng(9);
  const size_t rank = static_cast<size_t>(grid.rank());
  std::vector<double> qs(4096 * rank);
  for (size_t i = 0; i < qs.size(); ++i) {
    const Axis& ax = grid.axis(static_cast<int>(i % rank));
    qs[i] = std::uniform_real_distribution<double>(ax.min_deg, ax.max_deg)(rng);
  }
  double sum = 0;
  int failures = 0;
  const uint64_t before = g_allocations.load();
  for (int i = 0; i < queries; ++i) {
    const double* q = &qs[static_cast<size_t>(i % 4096) * rank];
    float v = 0;
    int is_free = 0;
    switch (i % 3) {
      case 0:
        failures += cspz_value(r, q, rank, CSPZ_NEAREST, &v, &err) != CSPZ_OK;
        break;
      case 1:
        failures += cspz_value(r, q, rank, CSPZ_LINEAR, &v, &err) != CSPZ_OK;
        break;
      default:
        failures += cspz_is_free(r, q, rank, &is_free, &err) != CSPZ_OK;
        break;
    }
    sum += v + is_free;
  }
  const uint64_t after = g_allocations.load();
  cspz_close(r);
  EXPECT_EQ(failures, 0);
  EXPECT_NE(sum, 0.0);
  return after - before;
}

TEST(CapiNoAllocation, RawFileWithACacheThatKeepsEvicting) {
  const SampledSpace s = test::irregular_space({{-90, 90, 9}, {-90, 90, 8}, {-45, 45, 7}, {0, 60, 11}});
  const auto file = test::pack(s, {3, 3, 3, 3}, {4, 2, 7, 5});
  EXPECT_EQ(allocations_of_queries(file, s.grid, 40000, 300000), 0u);
}

// The work memory cspz_work_size asks for is what cspz_open takes (it fails otherwise), at a
// budget below the decoded grid (the cores in a slot of their size) and above it.
TEST(CapiNoAllocation, TensorTrainFieldWithALosslessMask) {
  SampledSpace s = test::irregular_space({{-90, 90, 12}, {-60, 60, 10}, {0, 45, 9}, {-30, 30, 8}});
  test::make_smooth(&s);
  const auto file = test::pack_coded(s, FieldCodec::kTt, {}, {3});
  ASSERT_FALSE(file.empty());
  for (size_t budget : {size_t{4096}, size_t{1} << 20}) {
    EXPECT_EQ(allocations_of_queries(file, s.grid, budget, 300000), 0u) << budget;
  }
}

}  // namespace
}  // namespace cspz
