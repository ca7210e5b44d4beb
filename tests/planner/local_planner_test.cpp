// The greedy local planner against a naive re-implementation that scans the whole grid for the
// neighbours of the current voxel, and against closed forms.
#include "planner/local_planner.h"

#include <gtest/gtest.h>

#include "cspz/planner.h"
#include "planner/neighbourhood.h"
#include "test_spaces.h"

namespace cspz {
namespace {

using testing::random_space;

TEST(Neighbourhood, EveryOffsetOnceInLexicographicOrder) {
  const Grid g = Grid::make({{0, 20, 3}, {0, 10, 4}, {-5, 5, 2}}).value();
  const detail::Neighbourhood hood(g);
  ASSERT_EQ(hood.offsets().size(), 26u);
  for (size_t i = 1; i < hood.offsets().size(); ++i) {
    const Coord& p = hood.offsets()[i - 1].step;
    const Coord& q = hood.offsets()[i].step;
    EXPECT_TRUE(std::lexicographical_compare(p.begin(), p.begin() + 3, q.begin(), q.begin() + 3));
  }
  for (const auto& o : hood.offsets()) {
    const Coord centre{1, 1, 0};
    Coord n = centre;
    for (int k = 0; k < 3; ++k) n[k] += o.step[k];
    EXPECT_EQ(o.flat, g.flat_index(n) - g.flat_index(centre));
    EXPECT_NEAR(o.length_rad, testing::angle_distance(g, centre, n), 1e-12);
  }
}

TEST(GreedyLocalPlanner, MatchesNaiveReferenceOnRandomGrids) {
  int connected = 0;
  int not_connected = 0;
  for (int rank = 2; rank <= 3; ++rank) {
    for (uint32_t seed = 1; seed <= 12; ++seed) {
      const SampledSpace s = random_space(rank, rank == 2 ? 9 : 5, 0.25, seed);
      const InMemorySpace view(s);
      const detail::Neighbourhood hood(s.grid);
      const detail::GreedyLocalPlanner local(s.grid, hood);
      std::mt19937 rng(seed);
      for (int trial = 0; trial < 20; ++trial) {
        std::uniform_int_distribution<int64_t> pick(0, s.grid.size() - 1);
        Coord from = s.grid.voxel_of(pick(rng));
        const Coord to = s.grid.voxel_of(pick(rng));
        std::vector<Coord> expected;
        const bool expected_connected = testing::reference_greedy(s, from, to, &expected);
        detail::LocalPlanOutcome out;
        std::vector<Coord> path;
        ASSERT_TRUE(local.plan(view, from, to, &out, &path).is_ok());
        ASSERT_EQ(out.connected, expected_connected);
        ASSERT_EQ(path, expected);
        EXPECT_EQ(out.moves, static_cast<int64_t>(path.size()) - 1);
        if (out.connected) {
          EXPECT_NEAR(out.cost, testing::reference_path_cost(s, path), 1e-9);
          ++connected;
        } else {
          ++not_connected;
        }
      }
    }
  }
  EXPECT_GT(connected, 50);  // both outcomes were exercised
  EXPECT_GT(not_connected, 10);
}

TEST(GreedyLocalPlanner, StraightAndDiagonalRunsOnAConstantField) {
  SampledSpace s;
  s.grid = Grid::make({{0, 90, 10}, {0, 90, 10}}).value();  // 10 degree steps
  s.field.assign(100, -1.5f);
  s.forbidden.assign(100, 0);
  const InMemorySpace view(s);
  const detail::Neighbourhood hood(s.grid);
  const detail::GreedyLocalPlanner local(s.grid, hood);
  const double h = testing::radians(10.0);
  detail::LocalPlanOutcome out;
  std::vector<Coord> path;
  ASSERT_TRUE(local.plan(view, Coord{0, 2}, Coord{6, 2}, &out, &path).is_ok());
  EXPECT_TRUE(out.connected);
  EXPECT_EQ(path.size(), 7u);
  EXPECT_NEAR(out.cost, 1.5 * 6 * h, 1e-12);
  ASSERT_TRUE(local.plan(view, Coord{1, 1}, Coord{4, 4}, &out, &path).is_ok());
  EXPECT_EQ(path, (std::vector<Coord>{{1, 1}, {2, 2}, {3, 3}, {4, 4}}));
  EXPECT_NEAR(out.cost, 1.5 * 3 * h * std::sqrt(2.0), 1e-12);
  // From and to equal: connected, no move, no cost.
  ASSERT_TRUE(local.plan(view, Coord{5, 5}, Coord{5, 5}, &out, &path).is_ok());
  EXPECT_TRUE(out.connected);
  EXPECT_EQ(out.moves, 0);
  EXPECT_EQ(out.cost, 0.0);
}

TEST(GreedyLocalPlanner, AWallStopsIt) {
  SampledSpace s;
  s.grid = Grid::make({{0, 90, 10}, {0, 90, 10}}).value();
  s.field.assign(100, 1.0f);
  s.forbidden.assign(100, 0);
  for (int64_t j = 0; j < 10; ++j) s.forbidden[static_cast<size_t>(s.grid.flat_index(Coord{5, j}))] = 1;
  const InMemorySpace view(s);
  const detail::Neighbourhood hood(s.grid);
  const detail::GreedyLocalPlanner local(s.grid, hood);
  detail::LocalPlanOutcome out;
  std::vector<Coord> path;
  ASSERT_TRUE(local.plan(view, Coord{0, 3}, Coord{9, 3}, &out, &path).is_ok());
  EXPECT_FALSE(out.connected);
  EXPECT_EQ(path.back(), (Coord{4, 3}));  // walked up to the wall
}

TEST(MeasurePath, CostAndSummedField) {
  const SampledSpace s = random_space(2, 6, 0.0, 3);
  const InMemorySpace view(s);
  const std::vector<Coord> path{{0, 0}, {1, 1}, {1, 2}, {2, 2}};
  const PathMeasure m = measure_path(view, path).value();
  EXPECT_NEAR(m.cost, testing::reference_path_cost(s, path), 1e-12);
  double sum = 0.0;
  for (const Coord& v : path) sum += std::fabs(s.field[static_cast<size_t>(s.grid.flat_index(v))]);
  EXPECT_NEAR(m.summed_abs_field, sum, 1e-12);
  const std::vector<Coord> jump{{0, 0}, {2, 2}};
  EXPECT_EQ(measure_path(view, jump).status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace cspz
