// The roadmap (anchors, pairwise local plans, Dijkstra) against brute force, and the raw versus
// restored comparison.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <random>

#include "cspz/planner.h"
#include "test_spaces.h"

namespace cspz {
namespace {

using testing::random_space;

Coord some_free_voxel(const SampledSpace& s, int64_t from_flat) {
  for (int64_t f = from_flat; f < s.grid.size(); ++f) {
    if (!s.forbidden[static_cast<size_t>(f)]) return s.grid.voxel_of(f);
  }
  return s.grid.voxel_of(0);
}

// The cheapest chain of greedy local plans over nodes (start, anchors, goal), by trying every
// simple node sequence. Edges are planned from the lower node index, as documented.
double brute_force_roadmap_cost(const SampledSpace& s, const std::vector<Coord>& nodes) {
  const size_t n = nodes.size();
  std::vector<double> w(n * n, INFINITY);
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j) {
      std::vector<Coord> path;
      if (testing::reference_greedy(s, nodes[i], nodes[j], &path)) {
        w[i * n + j] = w[j * n + i] = testing::reference_path_cost(s, path);
      }
    }
  double best = INFINITY;
  std::vector<bool> used(n, false);
  std::function<void(size_t, double)> extend = [&](size_t at, double cost) {
    if (at == n - 1) {
      best = std::min(best, cost);
      return;
    }
    for (size_t next = 1; next < n; ++next) {
      if (used[next] || w[at * n + next] == INFINITY) continue;
      used[next] = true;
      extend(next, cost + w[at * n + next]);
      used[next] = false;
    }
  };
  used[0] = true;
  extend(0, 0.0);
  return best;
}

TEST(DrawAnchors, FollowsTheDocumentedProcedure) {
  const SampledSpace s = random_space(3, 7, 0.3, 5);
  const InMemorySpace view(s);
  const SpaceView* views[] = {&view};
  const std::vector<Coord> anchors = draw_anchors(views, 12, 77).value();
  // The procedure of cspz/planner.h, written out.
  std::mt19937_64 words(77);
  const auto n = static_cast<uint64_t>(s.grid.size());
  const uint64_t limit = UINT64_MAX / n * n;
  std::vector<Coord> expected;
  while (expected.size() < 12) {
    const uint64_t w = words();
    if (w >= limit) continue;
    const Coord v = s.grid.voxel_of(static_cast<int64_t>(w % n));
    if (s.forbidden[static_cast<size_t>(w % n)]) continue;
    if (std::find(expected.begin(), expected.end(), v) != expected.end()) continue;
    expected.push_back(v);
  }
  EXPECT_EQ(anchors, expected);
  EXPECT_NE(draw_anchors(views, 12, 78).value(), anchors);
}

TEST(DrawAnchors, FreeInEveryViewAndTooFewIsAnError) {
  const SampledSpace a = random_space(2, 8, 0.3, 1);
  SampledSpace b = a;
  for (size_t i = 0; i < b.forbidden.size(); i += 3) b.forbidden[i] = 1;
  const InMemorySpace va(a), vb(b);
  const SpaceView* views[] = {&va, &vb};
  int64_t free_in_both = 0;
  for (size_t i = 0; i < a.forbidden.size(); ++i) free_in_both += !a.forbidden[i] && !b.forbidden[i];
  const std::vector<Coord> all = draw_anchors(views, static_cast<int>(free_in_both), 3).value();
  for (const Coord& v : all) {
    const auto f = static_cast<size_t>(a.grid.flat_index(v));
    EXPECT_FALSE(a.forbidden[f] || b.forbidden[f]);
  }
  std::vector<Coord> sorted = all;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(std::unique(sorted.begin(), sorted.end()), sorted.end());
  EXPECT_EQ(draw_anchors(views, static_cast<int>(free_in_both) + 1, 3).status().code(), StatusCode::kInvalidArgument);
}

TEST(Roadmap, DijkstraMatchesBruteForceAndPathsAreFree) {
  int found = 0;
  for (int rank = 2; rank <= 3; ++rank) {
    for (uint32_t seed = 1; seed <= 10; ++seed) {
      const SampledSpace s = random_space(rank, rank == 2 ? 9 : 5, 0.2, seed);
      const InMemorySpace view(s);
      const SpaceView* views[] = {&view};
      const Coord start = some_free_voxel(s, 0);
      const Coord goal = some_free_voxel(s, s.grid.size() * 3 / 4);
      const std::vector<Coord> anchors = draw_anchors(views, 5, seed).value();
      const RoadmapPlan plan = plan_roadmap(view, start, goal, anchors).value();
      std::vector<Coord> nodes{start};
      nodes.insert(nodes.end(), anchors.begin(), anchors.end());
      nodes.push_back(goal);
      const double expected = brute_force_roadmap_cost(s, nodes);
      EXPECT_EQ(plan.pairs, 21);
      ASSERT_EQ(plan.found, expected != INFINITY) << "rank " << rank << " seed " << seed;
      if (!plan.found) continue;
      ++found;
      EXPECT_NEAR(plan.path.cost, expected, 1e-9);
      ASSERT_FALSE(plan.path.voxels.empty());
      EXPECT_EQ(plan.path.voxels.front(), start);
      EXPECT_EQ(plan.path.voxels.back(), goal);
      EXPECT_EQ(plan.vertices.front(), start);
      EXPECT_EQ(plan.vertices.back(), goal);
      for (size_t i = 0; i < plan.path.voxels.size(); ++i) {
        EXPECT_FALSE(s.forbidden[static_cast<size_t>(s.grid.flat_index(plan.path.voxels[i]))]);
        if (i > 0) {
          EXPECT_TRUE(testing::are_neighbours(s.grid, plan.path.voxels[i - 1], plan.path.voxels[i]));
        }
      }
      for (const Coord& v : plan.vertices) {
        EXPECT_NE(std::find(plan.path.voxels.begin(), plan.path.voxels.end(), v), plan.path.voxels.end());
      }
      EXPECT_NEAR(testing::reference_path_cost(s, plan.path.voxels), plan.path.cost, 1e-9);
      // A roadmap path is a grid path: never cheaper than the cheapest grid path.
      const std::vector<double> best = testing::floyd_warshall(s);
      const auto n = static_cast<size_t>(s.grid.size());
      EXPECT_GE(plan.path.cost + 1e-12,
                best[static_cast<size_t>(s.grid.flat_index(start)) * n + static_cast<size_t>(s.grid.flat_index(goal))]);
    }
  }
  EXPECT_GT(found, 8);
}

TEST(Roadmap, BadEndpointsAndNoPath) {
  SampledSpace s = random_space(2, 6, 0.0, 2);
  for (int64_t j = 0; j < 6; ++j) s.forbidden[static_cast<size_t>(s.grid.flat_index(Coord{3, j}))] = 1;
  const InMemorySpace view(s);
  const auto bad = plan_roadmap(view, Coord{3, 1}, Coord{0, 0}, {});
  EXPECT_EQ(bad.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(bad.status().message().find("start"), std::string::npos);
  EXPECT_NE(bad.status().message().find("forbidden"), std::string::npos);
  const auto outside = plan_roadmap(view, Coord{0, 0}, Coord{0, 6}, {});
  EXPECT_NE(outside.status().message().find("outside"), std::string::npos);
  const RoadmapPlan none = plan_roadmap(view, Coord{0, 0}, Coord{5, 5}, {}).value();
  EXPECT_FALSE(none.found);
  EXPECT_TRUE(none.path.voxels.empty());
}

TEST(CompareRoadmaps, SameDataIsIdenticalAndAPerturbedFieldIsMeasured) {
  const SampledSpace raw = random_space(3, 6, 0.15, 9);
  const InMemorySpace raw_view(raw);
  const Coord start = some_free_voxel(raw, 0);
  const Coord goal = some_free_voxel(raw, raw.grid.size() - 40);
  const RoadmapOptions options{8, 4};
  const RoadmapComparison same = compare_roadmaps(raw_view, raw_view, start, goal, options).value();
  ASSERT_TRUE(same.raw.found);
  EXPECT_TRUE(same.identical);
  EXPECT_TRUE(same.same_vertices);
  EXPECT_EQ(same.cost_relative_difference, 0.0);
  EXPECT_EQ(same.summed_abs_field_difference, 0.0);

  SampledSpace restored = raw;
  for (float& v : restored.field) v *= 1.1f;  // every cost scales by 1.1, the paths stay
  const InMemorySpace restored_view(restored);
  const RoadmapComparison c = compare_roadmaps(raw_view, restored_view, start, goal, options).value();
  EXPECT_EQ(c.anchors, same.anchors);
  EXPECT_TRUE(c.identical);
  EXPECT_NEAR(c.cost_relative_difference, 0.1, 1e-6);
  EXPECT_NEAR(c.summed_abs_field_difference, 0.1 * c.summed_abs_field_raw, 1e-5);
  EXPECT_NEAR(c.cost_restored_path_on_raw, c.raw.path.cost, 1e-9);
}

TEST(CompareRoadmaps, EndpointForbiddenInRestoredDataIsNamed) {
  const SampledSpace raw = random_space(2, 6, 0.0, 1);
  SampledSpace restored = raw;
  restored.forbidden[0] = 1;
  const InMemorySpace a(raw), b(restored);
  const auto r = compare_roadmaps(a, b, Coord{0, 0}, Coord{5, 5}, RoadmapOptions{3, 1});
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(r.status().message().find("restored"), std::string::npos) << r.status().message();
}

}  // namespace
}  // namespace cspz
