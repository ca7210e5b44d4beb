// Choosing the default climbing step, with a foot position simple enough to work out by hand.
#include <gtest/gtest.h>

#include "cspz/planner.h"
#include "cspz/robot.h"
#include "cspz/sampler.h"

#include <cmath>

namespace cspz {
namespace {

// Two joints over [0, 100] degrees in steps of 10; the foot sits at (q1 / 1000, q2 / 100) m.
SampledSpace plane() {
  SampledSpace s;
  s.grid = Grid::make({{0, 100, 11}, {0, 100, 11}}).value();
  s.field.assign(121, 1.0f);
  s.forbidden.assign(121, 0);
  return s;
}

std::array<double, 2> foot(std::span<const double> q) { return {q[0] / 1000.0, q[1] / 100.0}; }

TEST(ClimbingTask, LowestTouchingFootAndLowestAboveTheObstacle) {
  SampledSpace s = plane();
  // Contact band x in [0, 0.03]: q1 in {0, 10, 20, 30}. Forbid the lowest foot at q1 = 0..20,
  // so the start is q1 = 30, q2 = 0; forbid q2 = 30 (y 0.3) at q1 = 0, so the lowest foot above
  // y = 0.25 is at q1 = 10, q2 = 30.
  for (int64_t i = 0; i <= 2; ++i) s.forbidden[static_cast<size_t>(s.grid.flat_index(Coord{i, 0}))] = 1;
  s.forbidden[static_cast<size_t>(s.grid.flat_index(Coord{0, 3}))] = 1;
  const InMemorySpace view(s);
  const ClimbingScene scene{0.0, 0.03, 0.25};
  const ClimbingTask task = choose_climbing_task(view, foot, scene).value();
  EXPECT_EQ(task.start, (Coord{3, 0}));
  EXPECT_EQ(task.goal, (Coord{1, 3}));
  EXPECT_DOUBLE_EQ(task.start_foot[0], 0.03);
  EXPECT_DOUBLE_EQ(task.goal_foot[1], 0.3);
}

TEST(ClimbingTask, NoFootholdIsAnError) {
  SampledSpace s = plane();
  const InMemorySpace view(s);
  EXPECT_FALSE(choose_climbing_task(view, foot, ClimbingScene{0.5, 0.03, 0.25}).is_ok());  // truss beyond reach
  EXPECT_FALSE(choose_climbing_task(view, foot, ClimbingScene{0.0, 0.03, 2.0}).is_ok());   // obstacle too high
}

}  // namespace
}  // namespace cspz

namespace cspz {
namespace {

TEST(DefaultClimbingTask, InchwormStepMatchesAScanWithThePublicKinematics) {
  InchwormParams params;
  params.links = 4;
  const Scene scene = Scene::default_scene();
  const auto model = make_inchworm(params, scene).value();
  const Grid grid = Grid::make(model->default_axes(19)).value();
  const SampledSpace s = sample_in_memory(*model, grid, SampleOptions{}).value();
  const InMemorySpace view(s);
  const ClimbingTask task = default_climbing_task(view, model->to_json()).value();

  // The same choice, written out with inchworm_joint_positions.
  double best_start = INFINITY, best_goal = INFINITY;
  Coord start{}, goal{};
  std::vector<double> q(4);
  for (int64_t f = 0; f < grid.size(); ++f) {
    if (s.forbidden[static_cast<size_t>(f)]) continue;
    const Coord v = grid.voxel_of(f);
    grid.angles_of(v, q);
    const PlanarPoint tip = inchworm_joint_positions(params, q).back();
    if (tip.x < 0.0 || tip.x > 2 * params.radius) continue;
    if (tip.y < best_start) best_start = tip.y, start = v;
    if (tip.y > 0.24 && tip.y < best_goal) best_goal = tip.y, goal = v;
  }
  EXPECT_EQ(task.start, start);
  EXPECT_EQ(task.goal, goal);
  EXPECT_NEAR(task.start_foot[1], best_start, 1e-12);
  EXPECT_NEAR(task.goal_foot[1], best_goal, 1e-12);
  EXPECT_GT(task.goal_foot[1], 0.24);

  // The roadmap plans this step.
  const SpaceView* views[] = {&view};
  const RoadmapPlan plan = plan_roadmap(view, task.start, task.goal, draw_anchors(views, 20, 1).value()).value();
  EXPECT_TRUE(plan.found);
}

TEST(DefaultClimbingTask, NeedsTheInchworm) {
  const SampledSpace s = plane();
  const InMemorySpace view(s);
  // The library names no command-line flag: the tool adds "give --from and --to" itself.
  const std::string no_robot = default_climbing_task(view, "").status().message();
  EXPECT_NE(no_robot.find("names no robot"), std::string::npos);
  EXPECT_EQ(no_robot.find("--"), std::string::npos);
  EXPECT_EQ(default_climbing_task(view, "{not json").status().code(), StatusCode::kInvalidArgument);
  const std::string six = make_inchworm(InchwormParams{}, Scene::default_scene()).value()->to_json();
  EXPECT_NE(default_climbing_task(view, six).status().message().find("joints"), std::string::npos);
}

}  // namespace
}  // namespace cspz
