// The OMPL adapter: paths whose every state, checked densely, is free in the raw mask.
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "cspz/planner.h"
#include "planner/segment_cells.h"
#include "test_spaces.h"

// OMPL 1.5.2's LazyPRM leaks the states it clones in solve() (ompl/ompl#833, fixed upstream by
// ompl/ompl#909 after 1.5.2). The sanitizers read these hooks in sanitizer builds; elsewhere they
// are unused functions. libompl has no frame pointers, so allocation stacks are unwound fully
// for the suppression to see LazyPRM::solve.
extern "C" const char* __asan_default_options() { return "fast_unwind_on_malloc=0"; }
extern "C" const char* __lsan_default_suppressions() { return "leak:ompl::geometric::LazyPRM::solve\n"; }

namespace cspz {
namespace {

const std::vector<double> kStart{-80, -80, 80};
const std::vector<double> kGoal{80, 0, -70};

// 19^3 voxels over [-90, 90]: a wall at joint 1 = 0 with one opening, and scattered obstacles;
// kStart and kGoal are free.
SampledSpace walled_space() {
  SampledSpace s = testing::random_space(3, 19, 0.05, 11);
  s.grid = Grid::make({{-90, 90, 19}, {-90, 90, 19}, {-90, 90, 19}}).value();
  for (int64_t j = 0; j < 19; ++j)
    for (int64_t k = 0; k < 19; ++k) {
      const bool opening = j >= 14 && j <= 16 && k >= 2 && k <= 4;
      s.forbidden[static_cast<size_t>(s.grid.flat_index(Coord{9, j, k}))] = opening ? 0 : 1;
    }
  for (const auto& q : {kStart, kGoal})
    s.forbidden[static_cast<size_t>(s.grid.flat_index(s.grid.nearest_voxel(q).value()))] = 0;
  return s;
}

bool free_at_degrees(const SampledSpace& s, std::span<const double> deg) {
  const Coord v = s.grid.nearest_voxel(deg).value();
  return s.forbidden[static_cast<size_t>(s.grid.flat_index(v))] == 0;
}

// Every waypoint and 400 points on each segment between them are free in the raw mask.
void expect_densely_free(const SampledSpace& s, const OmplPlan& plan) {
  ASSERT_GE(plan.waypoints_deg.size(), 2u);
  for (size_t i = 1; i < plan.waypoints_deg.size(); ++i) {
    const auto& a = plan.waypoints_deg[i - 1];
    const auto& b = plan.waypoints_deg[i];
    for (int k = 0; k <= 400; ++k) {
      const double t = k / 400.0;
      std::vector<double> p(a.size());
      for (size_t d = 0; d < a.size(); ++d) p[d] = a[d] + t * (b[d] - a[d]);
      ASSERT_TRUE(free_at_degrees(s, p)) << "segment " << i << " t " << t;
    }
  }
}

TEST(SegmentCells, EveryDenselySampledCellIsVisited) {
  const Grid g = Grid::make({{-90, 90, 19}, {-45, 45, 10}, {0, 30, 4}}).value();
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> a(3), b(3);
    for (int k = 0; k < 3; ++k) {
      const Axis& ax = g.axis(k);
      a[k] = ax.min_deg + u(rng) * (ax.max_deg - ax.min_deg);
      b[k] = ax.min_deg + u(rng) * (ax.max_deg - ax.min_deg);
    }
    std::set<Coord> visited;
    double last_t = 0.0;
    detail::for_each_segment_cell(g, a, b, [&](const Coord& c, double t) {
      EXPECT_GE(t, last_t);
      last_t = t;
      visited.insert(c);
      return true;
    });
    for (int k = 0; k <= 2000; ++k) {
      const double t = k / 2000.0;
      std::vector<double> p(3);
      for (int d = 0; d < 3; ++d) p[d] = a[d] + t * (b[d] - a[d]);
      ASSERT_TRUE(visited.count(g.nearest_voxel(p).value())) << "trial " << trial << " t " << t;
    }
    // Cells visited are at most one more than the faces crossed on each axis.
    size_t faces = 1;
    for (int d = 0; d < 3; ++d) {
      faces += static_cast<size_t>(std::llabs(g.axis(d).nearest_index(a[d]) - g.axis(d).nearest_index(b[d])));
    }
    EXPECT_LE(visited.size(), faces);
  }
}

class EveryPlanner : public ::testing::TestWithParam<const char*> {};

// The PRM planners use their whole budget and how far they get depends on the machine's load,
// so the budget doubles (0.25 s up to 4 s) until a path is found; what must hold is the path.
TEST_P(EveryPlanner, FindsADenselyFreePath) {
  const SampledSpace s = walled_space();
  const InMemorySpace view(s);
  OmplOptions options;
  options.planner = ompl_planner_from_name(GetParam()).value();
  options.seed = 5;
  OmplPlan plan;
  for (options.time_seconds = 0.25; !plan.found && options.time_seconds <= 4.0; options.time_seconds *= 2) {
    plan = plan_with_ompl(view, kStart, kGoal, options).value();
  }
  ASSERT_TRUE(plan.found);
  EXPECT_EQ(plan.waypoints_deg.front(), kStart);
  EXPECT_EQ(plan.waypoints_deg.back(), kGoal);
  expect_densely_free(s, plan);
  EXPECT_GT(plan.cost, 0.0);
}

INSTANTIATE_TEST_SUITE_P(OmplAdapter, EveryPlanner, ::testing::Values("rrt-connect", "prm-star", "lazy-prm-star"));

TEST(OmplAdapter, SameSeedSamePathForRrtConnect) {
  const SampledSpace s = walled_space();
  const InMemorySpace view(s);
  OmplOptions options;
  options.seed = 9;
  const OmplPlan a = plan_with_ompl(view, kStart, kGoal, options).value();
  const OmplPlan b = plan_with_ompl(view, kStart, kGoal, options).value();
  ASSERT_TRUE(a.found);
  EXPECT_EQ(a.waypoints_deg, b.waypoints_deg);
}

TEST(OmplAdapter, BadInput) {
  const SampledSpace s = walled_space();
  const InMemorySpace view(s);
  const std::vector<double> free_q{-80, -80, 80};
  const std::vector<double> wall{0, -80, 80};  // joint 1 = 0 is the wall
  const std::vector<double> outside{-80, -100, 80};
  const std::vector<double> short_q{-80, -80};
  OmplOptions options;
  EXPECT_NE(plan_with_ompl(view, wall, free_q, options).status().message().find("forbidden"), std::string::npos);
  EXPECT_EQ(plan_with_ompl(view, free_q, outside, options).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(plan_with_ompl(view, short_q, free_q, options).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(ompl_planner_from_name("rrt-star").status().code(), StatusCode::kInvalidArgument);
  EXPECT_STREQ(ompl_planner_name(ompl_planner_from_name("lazy-prm-star").value()), "lazy-prm-star");
}

}  // namespace
}  // namespace cspz
