// The grid planner against Floyd-Warshall on small grids, and what it reads.
#include <gtest/gtest.h>

#include <map>
#include <random>

#include "cspz/planner.h"
#include "planner/voxel_index_map.h"
#include "test_spaces.h"

namespace cspz {
namespace {

using testing::random_space;

// A SpaceView that counts the reads of each voxel.
class CountingSpace final : public SpaceView {
 public:
  explicit CountingSpace(const SampledSpace& s) : inner_(s) {}
  const Grid& grid() const override { return inner_.grid(); }
  Status value_at(const Coord& v, float* value) const override {
    ++value_reads[inner_.grid().flat_index(v)];
    return inner_.value_at(v, value);
  }
  Status is_free_at(const Coord& v, bool* free) const override {
    ++free_reads[inner_.grid().flat_index(v)];
    return inner_.is_free_at(v, free);
  }
  mutable std::map<int64_t, int> value_reads;
  mutable std::map<int64_t, int> free_reads;

 private:
  InMemorySpace inner_;
};

TEST(GridPlanner, MatchesFloydWarshallOnRandomGrids) {
  int found = 0;
  int unreachable = 0;
  for (int rank = 2; rank <= 3; ++rank) {
    for (uint32_t seed = 1; seed <= 8; ++seed) {
      const SampledSpace s = random_space(rank, rank == 2 ? 7 : 4, rank == 2 ? 0.45 : 0.5, seed);
      const InMemorySpace view(s);
      const std::vector<double> best = testing::floyd_warshall(s);
      const auto n = static_cast<size_t>(s.grid.size());
      for (size_t i = 0; i < n; i += 5) {
        for (size_t j = 1; j < n; j += 7) {
          if (s.forbidden[i] || s.forbidden[j]) continue;
          const Coord a = s.grid.voxel_of(static_cast<int64_t>(i));
          const Coord b = s.grid.voxel_of(static_cast<int64_t>(j));
          const GridPlan plan = plan_grid(view, a, b, {}, nullptr).value();
          const double expected = best[i * n + j];
          ASSERT_EQ(plan.found, expected != INFINITY);
          if (!plan.found) {
            ++unreachable;
            continue;
          }
          ++found;
          EXPECT_NEAR(plan.path.cost, expected, 1e-9);
          ASSERT_EQ(plan.path.voxels.front(), a);
          ASSERT_EQ(plan.path.voxels.back(), b);
          for (size_t k = 1; k < plan.path.voxels.size(); ++k) {
            EXPECT_TRUE(testing::are_neighbours(s.grid, plan.path.voxels[k - 1], plan.path.voxels[k]));
            EXPECT_FALSE(s.forbidden[static_cast<size_t>(s.grid.flat_index(plan.path.voxels[k]))]);
          }
          EXPECT_NEAR(testing::reference_path_cost(s, plan.path.voxels), plan.path.cost, 1e-9);
        }
      }
    }
  }
  EXPECT_GT(found, 100);
  EXPECT_GT(unreachable, 5);
}

TEST(GridPlanner, WithALengthCostMatchesFloydWarshallOnTheLongerCost) {
  int found = 0;
  for (uint32_t seed = 1; seed <= 6; ++seed) {
    const SampledSpace s = random_space(3, 5, 0.3, seed);
    const InMemorySpace view(s);
    const double lambda = 0.7;
    const std::vector<double> best = testing::floyd_warshall(s, lambda);
    const auto n = static_cast<size_t>(s.grid.size());
    for (size_t i = 0; i < n; i += 9) {
      for (size_t j = 2; j < n; j += 11) {
        if (s.forbidden[i] || s.forbidden[j]) continue;
        const Coord a = s.grid.voxel_of(static_cast<int64_t>(i));
        const Coord b = s.grid.voxel_of(static_cast<int64_t>(j));
        const GridPlan plan = plan_grid(view, a, b, GridPlannerOptions{0, lambda}, nullptr).value();
        ASSERT_EQ(plan.found, best[i * n + j] != INFINITY);
        if (!plan.found) continue;
        ++found;
        double length = 0.0;
        for (size_t k = 1; k < plan.path.voxels.size(); ++k) {
          length += testing::angle_distance(s.grid, plan.path.voxels[k - 1], plan.path.voxels[k]);
        }
        EXPECT_NEAR(testing::reference_path_cost(s, plan.path.voxels), plan.path.cost, 1e-9);
        EXPECT_NEAR(plan.path.cost + lambda * length, best[i * n + j], 1e-9);
      }
    }
  }
  EXPECT_GT(found, 50);
}

TEST(GridPlanner, ReadsEachVoxelOnceAndReportsIt) {
  SampledSpace s = random_space(3, 9, 0.2, 4);
  const Coord start{0, 0, 0}, goal{2, 3, 2};
  for (const Coord& c : {start, goal}) s.forbidden[static_cast<size_t>(s.grid.flat_index(c))] = 0;
  const CountingSpace view(s);
  GridSearchStats stats;
  const GridPlan plan = plan_grid(view, start, goal, {}, &stats).value();
  ASSERT_TRUE(plan.found);
  // The endpoint checks read start and goal once more; every other voxel is read once.
  for (const auto& [flat, reads] : view.free_reads) {
    const Coord v = s.grid.voxel_of(flat);
    EXPECT_LE(reads, (v == start || v == goal) ? 2 : 1);
  }
  for (const auto& [flat, reads] : view.value_reads) EXPECT_EQ(reads, 1);
  EXPECT_EQ(stats.voxels_read, static_cast<int64_t>(view.free_reads.size()));
  EXPECT_EQ(stats.values_read, static_cast<int64_t>(view.value_reads.size()));
  EXPECT_LT(stats.voxels_read, s.grid.size());  // lazy: a near goal leaves most voxels untouched
  EXPECT_GT(stats.voxels_expanded, 0);

  GridSearchStats limited;
  const GridPlan stopped = plan_grid(view, start, goal, GridPlannerOptions{3}, &limited).value();
  EXPECT_TRUE(stopped.stopped_early);
  EXPECT_FALSE(stopped.found);
  EXPECT_EQ(limited.voxels_expanded, 3);
}

TEST(VoxelIndexMap, KeepsEveryKeyThroughGrowth) {
  detail::VoxelIndexMap map;
  std::map<int64_t, int64_t> reference;
  std::mt19937_64 rng(1);
  for (int64_t i = 0; i < 50000; ++i) {
    const auto key = static_cast<int64_t>(rng() % 200000);  // repeats as well as new keys
    const auto [value, inserted] = map.find_or_insert(key, i);
    const auto [it, new_in_reference] = reference.try_emplace(key, i);
    EXPECT_EQ(inserted, new_in_reference);
    EXPECT_EQ(value, it->second);
  }
  EXPECT_EQ(map.size(), static_cast<int64_t>(reference.size()));
}

TEST(GridPlanner, StartEqualsGoalAndBadEndpoints) {
  const SampledSpace s = random_space(2, 5, 0.0, 6);
  const InMemorySpace view(s);
  const GridPlan same = plan_grid(view, Coord{2, 2}, Coord{2, 2}, {}, nullptr).value();
  ASSERT_TRUE(same.found);
  EXPECT_EQ(same.path.voxels, (std::vector<Coord>{Coord{2, 2}}));
  EXPECT_EQ(same.path.cost, 0.0);
  EXPECT_EQ(plan_grid(view, Coord{5, 0}, Coord{2, 2}, {}, nullptr).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(plan_grid(view, Coord{0, 0}, Coord{2, 2}, GridPlannerOptions{0, -1.0}, nullptr).status().code(),
            StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace cspz
