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

// A lossless mask of tiles over cells (codec version 5) at several tile edges: the reader opens
// in exactly the work memory cspz_work_size asks for (its tables, cells and walks taken from it),
// allocates nothing per query, and answers every voxel as the true mask.
TEST(CapiNoAllocation, LosslessMaskTilesOfEveryEdgeOpenInTheirWorkSize) {
  SampledSpace s = test::irregular_space({{-90, 90, 13}, {-60, 60, 11}, {0, 45, 9}, {-30, 30, 12}, {0, 60, 10}});
  test::make_smooth(&s);
  // Blobs (a ball and a slab), so that cells of all three classes occur.
  for (int64_t i = 0; i < s.grid.size(); ++i) {
    const Coord c = s.grid.voxel_of(i);
    double r2 = 0;
    for (int a = 0; a < 5; ++a) {
      const double x = static_cast<double>(c[a]) / static_cast<double>(s.grid.axis(a).samples - 1) - 0.5;
      r2 += x * x;
    }
    s.forbidden[static_cast<size_t>(i)] = r2 < 0.2 || c[0] + c[1] < 3 ? 1 : 0;
  }
  for (const std::vector<int64_t>& tile : {std::vector<int64_t>{2}, std::vector<int64_t>{3}, std::vector<int64_t>{4},
                                           std::vector<int64_t>{6}, std::vector<int64_t>{4, 6, 3, 6, 10}}) {
    SCOPED_TRACE(::testing::PrintToString(tile));
    const auto file = test::pack_coded(s, FieldCodec::kTt, {}, {}, tile);
    ASSERT_FALSE(file.empty());
    EXPECT_EQ(allocations_of_queries(file, s.grid, size_t{1} << 16, 20000), 0u);
    cspz_error err;
    size_t need = 0;
    ASSERT_EQ(cspz_work_size(file.data(), file.size(), size_t{1} << 16, &need, &err), CSPZ_OK) << err.message;
    AlignedWork work(need);
    cspz_reader* r = nullptr;
    ASSERT_EQ(cspz_open(file.data(), file.size(), size_t{1} << 16, work.bytes, need, &r, &err), CSPZ_OK) << err.message;
    int64_t wrong = 0;
    std::vector<double> q(5);
    for (int64_t i = 0; i < s.grid.size(); ++i) {
      s.grid.angles_of(s.grid.voxel_of(i), q);
      int is_free = -1;
      ASSERT_EQ(cspz_is_free(r, q.data(), 5, &is_free, &err), CSPZ_OK) << err.message;
      wrong += is_free != (s.forbidden[static_cast<size_t>(i)] == 0);
    }
    cspz_close(r);
    EXPECT_EQ(wrong, 0);
  }
}

}  // namespace
}  // namespace cspz
