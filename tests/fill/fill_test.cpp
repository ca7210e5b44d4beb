#include "cspz/fill.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include "fill/fill_buffers.h"
#include "fill_reference.h"

namespace cspz {
namespace {

using test::Block;
using test::random_block;

constexpr FillMethod kAllMethods[] = {FillMethod::kMean, FillMethod::kNeighbour, FillMethod::kHarmonic,
                                      FillMethod::kBiharmonic};

std::vector<float> filled(FillMethod method, const Block& block, FillScratch* scratch) {
  std::vector<float> v = block.values;
  fill_forbidden(method, block.rank, block.shape, v, block.forbidden, scratch);
  return v;
}

Coord random_shape(int rank, int64_t max_edge, std::mt19937& rng) {
  Coord s{1, 1, 1, 1, 1, 1, 1, 1};
  std::uniform_int_distribution<int64_t> edge(1, max_edge);
  for (int a = 0; a < rank; ++a) s[a] = edge(rng);
  return s;
}

double free_range(const Block& b) {
  double lo = INFINITY, hi = -INFINITY;
  for (int64_t i = 0; i < b.voxels(); ++i) {
    if (b.forbidden[i]) continue;
    lo = std::min<double>(lo, b.values[i]);
    hi = std::max<double>(hi, b.values[i]);
  }
  return hi - lo;
}

bool has_free_and_forbidden(const Block& b) {
  const auto f = std::count(b.forbidden.begin(), b.forbidden.end(), 1);
  return f > 0 && f < b.voxels();
}

TEST(FillMethodName, RoundTripsAndRejectsUnknown) {
  for (FillMethod m : kAllMethods) {
    auto parsed = parse_fill_method(fill_method_name(m));
    ASSERT_TRUE(parsed.is_ok());
    EXPECT_EQ(*parsed, m);
  }
  auto bad = parse_fill_method("median");
  ASSERT_FALSE(bad.is_ok());
  EXPECT_EQ(bad.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(bad.status().message().find("median"), std::string::npos);
  EXPECT_NE(bad.status().message().find("harmonic"), std::string::npos);
}

// Free voxels keep their exact bits, forbidden voxels (NaN on input) end finite, every rank.
TEST(FillForbidden, FreeVoxelsUnchangedAndNoNaNAllRanks) {
  std::mt19937 rng(1);
  FillScratch scratch;
  for (int rank = 1; rank <= kMaxRank; ++rank) {
    const int64_t max_edge = rank <= 3 ? 9 : (rank <= 5 ? 5 : 3);
    for (int trial = 0; trial < 12; ++trial) {
      const Block b = random_block(rank, random_shape(rank, max_edge, rng), 0.1 + 0.07 * trial, 0.3, rng);
      for (FillMethod m : kAllMethods) {
        const std::vector<float> v = filled(m, b, &scratch);
        for (int64_t i = 0; i < b.voxels(); ++i) {
          if (!b.forbidden[i]) {
            ASSERT_EQ(std::memcmp(&v[i], &b.values[i], sizeof(float)), 0) << fill_method_name(m) << " rank " << rank;
          } else {
            ASSERT_TRUE(std::isfinite(v[i])) << fill_method_name(m) << " rank " << rank << " voxel " << i;
          }
        }
      }
    }
  }
}

TEST(FillForbidden, AllForbiddenBecomesZeroAllFreeIsUntouched) {
  std::mt19937 rng(2);
  for (FillMethod m : kAllMethods) {
    Block b = random_block(3, Coord{4, 3, 5, 1, 1, 1, 1, 1}, 0.0, 0.1, rng);
    std::vector<float> v = filled(m, b, nullptr);
    EXPECT_EQ(std::memcmp(v.data(), b.values.data(), v.size() * sizeof(float)), 0);
    std::fill(b.forbidden.begin(), b.forbidden.end(), 1);
    std::fill(b.values.begin(), b.values.end(), NAN);
    v = filled(m, b, nullptr);
    for (float x : v) EXPECT_EQ(x, 0.0f);
  }
}

TEST(MeanFill, MatchesBruteForceBoundingAverage) {
  std::mt19937 rng(3);
  FillScratch scratch;
  for (int rank = 1; rank <= 5; ++rank) {
    for (int trial = 0; trial < 20; ++trial) {
      const Block b = random_block(rank, random_shape(rank, rank <= 2 ? 12 : 5, rng), 0.2 + 0.03 * trial, 0.5, rng);
      if (!has_free_and_forbidden(b)) continue;
      const std::vector<float> v = filled(FillMethod::kMean, b, &scratch);
      const std::vector<double> want = test::reference_mean_fill(b);
      for (int64_t i = 0; i < b.voxels(); ++i) {
        ASSERT_NEAR(v[i], want[i], 1e-6 * (1.0 + std::abs(want[i]))) << "rank " << rank << " voxel " << i;
      }
    }
  }
}

// Two forbidden regions of a 1-D block get the averages of their own bounding voxels.
TEST(MeanFill, EachRegionGetsItsOwnBoundingAverage) {
  Block b;
  b.rank = 1;
  b.shape[0] = 8;
  b.values = {1, NAN, NAN, 3, 10, NAN, 20, NAN};
  b.forbidden = {0, 1, 1, 0, 0, 1, 0, 1};
  const std::vector<float> v = filled(FillMethod::kMean, b, nullptr);
  EXPECT_EQ(v[1], 2.0f);
  EXPECT_EQ(v[2], 2.0f);
  EXPECT_EQ(v[5], 15.0f);
  EXPECT_EQ(v[7], 20.0f);
}

TEST(NeighbourFill, MatchesLiteralPasses) {
  std::mt19937 rng(4);
  FillScratch scratch;
  for (int rank = 1; rank <= 6; ++rank) {
    for (int trial = 0; trial < 20; ++trial) {
      const Block b = random_block(rank, random_shape(rank, rank <= 2 ? 12 : 4, rng), 0.3 + 0.03 * trial, 0.5, rng);
      if (!has_free_and_forbidden(b)) continue;
      const std::vector<float> v = filled(FillMethod::kNeighbour, b, &scratch);
      const std::vector<double> want = test::reference_neighbour_fill(b);
      for (int64_t i = 0; i < b.voxels(); ++i) {
        ASSERT_NEAR(v[i], want[i], 1e-5 * (1.0 + std::abs(want[i]))) << "rank " << rank << " voxel " << i;
      }
    }
  }
}

// The passes depend on distance, not on scan order: a left-to-right sweep that used values of
// the same pass would give voxel 2 the value 0 and voxel 3 the value 4.
TEST(NeighbourFill, PassesAreJacobiNotGaussSeidel) {
  Block b;
  b.rank = 1;
  b.shape[0] = 5;
  b.values = {0, NAN, NAN, NAN, 8};
  b.forbidden = {0, 1, 1, 1, 0};
  const std::vector<float> v = filled(FillMethod::kNeighbour, b, nullptr);
  // Pass 1 values voxels 1 and 3 from 0 and 8; pass 2 values voxel 2 from both.
  EXPECT_EQ(v[1], 0.0f);
  EXPECT_EQ(v[3], 8.0f);
  EXPECT_EQ(v[2], 4.0f);
}

// For both solved fills on small random blocks of rank 1..4: the stopping rule held (the
// operator, applied by the test's own code, is ~0 at every forbidden voxel relative to its
// diagonal) and the values match a dense solve within the bound that the residual implies.
void check_solved_fill(FillMethod method, int max_rank, int iterations_per_edge,
                       test::DenseSolve (*reference)(const Block&),
                       double (*op)(const Block&, const std::vector<double>&, int64_t), double (*diagonal)(double)) {
  std::mt19937 rng(5);
  FillScratch scratch;
  int checked = 0;
  for (int rank = 1; rank <= max_rank; ++rank) {
    for (int trial = 0; trial < 25; ++trial) {
      const Block b = random_block(rank, random_shape(rank, rank == 1 ? 40 : (rank == 2 ? 12 : 5), rng),
                                   0.2 + 0.025 * trial, 0.5, rng);
      if (!has_free_and_forbidden(b)) continue;
      const double range = free_range(b);
      const std::vector<float> v = filled(method, b, &scratch);
      const std::vector<double> x(v.begin(), v.end());
      int64_t edge_sum = 0;
      for (int a = 0; a < rank; ++a) edge_sum += b.shape[a];
      EXPECT_LE(scratch.last_iterations(), (kHarmonicIterationsPerEdge + iterations_per_edge) * edge_sum);
      EXPECT_LE(scratch.last_relative_residual(), kFillTolerance);
      const test::DenseSolve want = reference(b);
      double residual = 0.0;
      for (int64_t i = 0; i < b.voxels(); ++i) {
        if (!b.forbidden[i]) continue;
        const double r = std::abs(op(b, x, i));
        const double d = diagonal(static_cast<double>(test::neighbours_of(b, i).size()));
        ASSERT_LE(r / d, 1.5 * kFillTolerance * range + 1e-5)
            << fill_method_name(method) << " rank " << rank << " voxel " << i;
        residual = std::max(residual, r);
      }
      for (int64_t i = 0; i < b.voxels(); ++i) {
        ASSERT_NEAR(v[i], want.values[i], want.inverse_norm * residual * 1.001 + 1e-9)
            << fill_method_name(method) << " rank " << rank << " voxel " << i;
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 60);
}

TEST(HarmonicFill, LaplacianVanishesAndMatchesDenseSolve) {
  check_solved_fill(FillMethod::kHarmonic, 4, 0, test::reference_harmonic_fill, test::laplacian_at,
                    [](double d) { return d; });
}

TEST(BiharmonicFill, BilaplacianVanishesAndMatchesDenseSolve) {
  check_solved_fill(FillMethod::kBiharmonic, 3, kBiharmonicIterationsPerEdge, test::reference_biharmonic_fill,
                    test::bilaplacian_at, [](double d) { return d * d + d; });
}

// Gaps at least two voxels from the block's ends in a cubic 1-D field are filled by that cubic
// (L L of a cubic is 0 away from the ends); the harmonic fill would fill them linearly.
TEST(BiharmonicFill, ReproducesCubicFieldIn1D) {
  Block b;
  b.rank = 1;
  b.shape[0] = 32;
  b.values.resize(32);
  b.forbidden.assign(32, 0);
  const auto cubic = [](double t) { return 1e-3 * (t - 5) * (t - 14) * (t - 25) + 0.5; };
  for (int i = 0; i < 32; ++i) b.values[i] = static_cast<float>(cubic(i));
  for (int i : {2, 3, 4, 5, 9, 10, 11, 12, 13, 14, 15, 20, 26, 27, 28, 29}) {
    b.forbidden[i] = 1;
    b.values[i] = NAN;
  }
  const std::vector<float> v = filled(FillMethod::kBiharmonic, b, nullptr);
  for (int i = 0; i < 32; ++i) EXPECT_NEAR(v[i], cubic(i), 2e-3 * kFillTolerance * 40 + 1e-5) << i;
}

// Gaps between free voxels of a linear 1-D field are filled linearly (the harmonic functions
// of 1-D); gaps at the block's ends are constant (the reflective edge).
TEST(HarmonicFill, ReproducesLinearFieldIn1D) {
  Block b;
  b.rank = 1;
  b.shape[0] = 30;
  b.values.resize(30);
  b.forbidden.assign(30, 0);
  for (int i = 0; i < 30; ++i) b.values[i] = 0.25f * static_cast<float>(i) - 2.0f;
  for (int i : {0, 1, 2, 5, 6, 7, 8, 9, 10, 11, 15, 20, 21, 22, 23, 27, 28, 29}) {
    b.forbidden[i] = 1;
    b.values[i] = NAN;
  }
  FillScratch scratch;
  const std::vector<float> v = filled(FillMethod::kHarmonic, b, &scratch);
  for (int i = 3; i <= 26; ++i) EXPECT_NEAR(v[i], 0.25 * i - 2.0, 1e-5) << i;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(v[i], 0.25 * 3 - 2.0, 1e-5) << i;
  for (int i = 27; i < 30; ++i) EXPECT_NEAR(v[i], 0.25 * 26 - 2.0, 1e-5) << i;
}

// A scratch that has filled other shapes gives the same bits as a fresh one.
TEST(FillScratch, ReuseAcrossShapesGivesSameResult) {
  std::mt19937 rng(6);
  FillScratch shared;
  for (int trial = 0; trial < 30; ++trial) {
    const int rank = 1 + trial % 4;
    const Block b = random_block(rank, random_shape(rank, 7, rng), 0.4, 0.3, rng);
    for (FillMethod m : kAllMethods) {
      FillScratch fresh;
      const std::vector<float> a = filled(m, b, &shared);
      const std::vector<float> c = filled(m, b, &fresh);
      ASSERT_EQ(std::memcmp(a.data(), c.data(), a.size() * sizeof(float)), 0) << fill_method_name(m);
    }
  }
}

// Once a scratch has filled the largest block, smaller blocks reuse its buffers: no vector
// moves (a move would mean a fresh allocation).
TEST(FillScratch, NoAllocationAfterTheLargestBlock) {
  std::mt19937 rng(7);
  FillScratch scratch;
  const Block largest = random_block(4, Coord{6, 6, 6, 6, 1, 1, 1, 1}, 0.5, 0.3, rng);
  for (FillMethod m : kAllMethods) filled(m, largest, &scratch);
  const detail::FillBuffers& b = scratch.buffers();
  const std::vector<const void*> before{
      b.label.data(),   b.queue.data(),     b.direction.data(), b.residual.data(), b.inverse_diagonal.data(),
      b.product.data(), b.laplacian.data(), b.ring.data()};
  for (int trial = 0; trial < 20; ++trial) {
    const Block small = random_block(4, random_shape(4, 6, rng), 0.5, 0.3, rng);
    for (FillMethod m : kAllMethods) filled(m, small, &scratch);
  }
  const std::vector<const void*> after{
      b.label.data(),   b.queue.data(),     b.direction.data(), b.residual.data(), b.inverse_diagonal.data(),
      b.product.data(), b.laplacian.data(), b.ring.data()};
  EXPECT_EQ(before, after);
}

// Free values near the float limit: the fills stay finite (the solved fills keep the neighbour
// fill when the range could overflow their float sums).
TEST(FillForbidden, HugeValuesStayFinite) {
  Block b;
  b.rank = 2;
  b.shape[0] = 4;
  b.shape[1] = 4;
  b.values.assign(16, NAN);
  b.forbidden.assign(16, 1);
  for (int i : {0, 5, 10}) b.forbidden[i] = 0;
  b.values[0] = 3e38f;
  b.values[5] = -3e38f;
  b.values[10] = 3e38f;
  for (FillMethod m : kAllMethods) {
    for (float x : filled(m, b, nullptr)) EXPECT_TRUE(std::isfinite(x)) << fill_method_name(m);
  }
}

}  // namespace
}  // namespace cspz
