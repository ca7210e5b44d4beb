// cspz plan as a user runs it: raw HDF5 input, JSON output checked against the library and brute
// force, and bad input with its exit status.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "../cli/run_tool.h"
#include "../container/temp_dir.h"
#include "cspz/planner.h"
#include "cspz/raw_io.h"
#include "cspz/robot.h"
#include "cspz/sampler.h"
#include "test_spaces.h"

namespace cspz {
namespace {

using testing::run_tool;

// 3 joints of 7 samples over [-90, 90] and wider (test_spaces.h), 20% forbidden, with a wall
// at joint 1 index 3 when `walled`. The corners [0,0,0] and [6,6,6] are free.
SampledSpace small_space(bool walled) {
  SampledSpace s = testing::random_space(3, 7, 0.2, 21);
  for (int64_t j = 0; j < 7; ++j)
    for (int64_t k = 0; k < 7; ++k) {
      if (walled) s.forbidden[static_cast<size_t>(s.grid.flat_index(Coord{3, j, k}))] = 1;
    }
  s.forbidden.front() = 0;
  s.forbidden.back() = 0;
  return s;
}

std::string angles(const Grid& g, const Coord& v) {
  std::string out;
  for (int k = 0; k < g.rank(); ++k) out += (k ? "," : "") + std::to_string(g.axis(k).angle_deg(v[k]));
  return out;
}

TEST(PlanCli, GridPlanJsonMatchesFloydWarshall) {
  const testing::TempDir dir;
  const SampledSpace s = small_space(false);
  ASSERT_TRUE(write_raw(dir.file("s.h5"), s).is_ok());
  const Coord a{0, 0, 0}, b{6, 6, 6};
  const auto run = run_tool({"plan", dir.file("s.h5"), "--planner", "grid", "--from", angles(s.grid, a), "--to",
                             angles(s.grid, b), "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto j = nlohmann::json::parse(run.out);
  const auto n = static_cast<size_t>(s.grid.size());
  EXPECT_NEAR(j["cost"].get<double>(), testing::floyd_warshall(s)[n - 1], 1e-9);
  EXPECT_EQ(j["planner"], "grid");
  EXPECT_EQ(j["path"].front().get<std::vector<double>>(), (std::vector<double>{-90, -112.5, -135}));
  EXPECT_EQ(j["path"].back().get<std::vector<double>>(), (std::vector<double>{90, 112.5, 135}));
}

TEST(PlanCli, RoadmapCompareWithItselfIsIdentical) {
  const testing::TempDir dir;
  const SampledSpace s = small_space(false);
  ASSERT_TRUE(write_raw(dir.file("s.h5"), s).is_ok());
  const std::string from = angles(s.grid, Coord{0, 0, 0}), to = angles(s.grid, Coord{6, 6, 6});
  const auto run = run_tool({"plan", dir.file("s.h5"), "--from", from, "--to", to, "--anchors", "10", "--seed", "3",
                             "--compare", dir.file("s.h5"), "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["compare"]["identical"], true);
  EXPECT_EQ(j["compare"]["cost_relative_difference"], 0.0);
  // The library, run directly, gives the same cost.
  const InMemorySpace view(s);
  const SpaceView* views[] = {&view};
  const RoadmapPlan plan =
      plan_roadmap(view, Coord{0, 0, 0}, Coord{6, 6, 6}, draw_anchors(views, 10, 3).value()).value();
  EXPECT_DOUBLE_EQ(j["cost"].get<double>(), plan.path.cost);
  EXPECT_EQ(j["path"].size(), plan.path.voxels.size());
}

TEST(PlanCli, OmplPlannerRuns) {
  const testing::TempDir dir;
  const SampledSpace s = small_space(false);
  ASSERT_TRUE(write_raw(dir.file("s.h5"), s).is_ok());
  const auto run = run_tool({"plan", dir.file("s.h5"), "--planner", "rrt-connect", "--from", "-90,-112.5,-135", "--to",
                             "90,112.5,135", "--json", "--time", "0.5"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["path"].front().get<std::vector<double>>(), (std::vector<double>{-90, -112.5, -135}));
  EXPECT_GT(j["cost"].get<double>(), 0.0);
}

TEST(PlanCli, DefaultTaskIsTheInchwormsClimbingStep) {
  const testing::TempDir dir;
  InchwormParams params;
  params.links = 4;  // 3 links do not reach above the obstacle
  const auto model = make_inchworm(params, Scene::default_scene()).value();
  SampledSpace s = sample_in_memory(*model, Grid::make(model->default_axes(19)).value(), SampleOptions{}).value();
  s.robot_json = model->to_json();
  ASSERT_TRUE(write_raw(dir.file("inchworm.h5"), s).is_ok());
  const auto run = run_tool({"plan", dir.file("inchworm.h5"), "--anchors", "10", "--json"});
  const InMemorySpace view(s);
  const Result<ClimbingTask> task = default_climbing_task(view, s.robot_json);
  ASSERT_TRUE(task.is_ok()) << task.status().message();
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto j = nlohmann::json::parse(run.out);
  std::vector<double> start(4), goal(4);
  s.grid.angles_of(task->start, start);
  s.grid.angles_of(task->goal, goal);
  EXPECT_EQ(j["start"].get<std::vector<double>>(), start);
  EXPECT_EQ(j["goal"].get<std::vector<double>>(), goal);
}

TEST(PlanCli, BadInputHasDistinctStatuses) {
  const testing::TempDir dir;
  const SampledSpace open_space = small_space(false);
  const SampledSpace walled = small_space(true);
  ASSERT_TRUE(write_raw(dir.file("s.h5"), open_space).is_ok());
  ASSERT_TRUE(write_raw(dir.file("walled.h5"), walled).is_ok());
  const std::string f = dir.file("s.h5");
  const std::string lo = "-90,-112.5,-135", hi = "90,112.5,135";
  struct Case {
    std::vector<std::string> args;
    int exit_code;
    std::string message;
  };
  Coord forbidden{};
  for (int64_t i = 0; i < open_space.grid.size(); ++i) {
    if (open_space.forbidden[static_cast<size_t>(i)]) {
      forbidden = open_space.grid.voxel_of(i);
      break;
    }
  }
  const std::vector<Case> cases = {
      {{"plan", f, "--planner", "dijkstra", "--from", lo, "--to", hi}, 2, "unknown planner"},
      {{"plan", f, "--from", angles(open_space.grid, forbidden), "--to", hi}, 2, "forbidden"},
      {{"plan", f, "--from", "-90,-112.5,-200", "--to", hi}, 2, "outside"},
      {{"plan", f, "--from", "-90,-112.5", "--to", hi}, 2, "angles"},
      {{"plan", f, "--from", "-90,x,0", "--to", hi}, 2, "not an angle"},
      {{"plan", f, "--from", lo}, 2, "both --from and --to"},
      {{"plan", f}, 2, "--from"},  // no robot in the file: no default task
      {{"plan", dir.file("missing.h5"), "--from", lo, "--to", hi}, 2, "missing.h5"},
      {{"plan", dir.file("map.cspz"), "--from", lo, "--to", hi}, 2, ".cspz"},
      {{"plan", f, "--planner", "rrt-connect", "--compare", f, "--from", lo, "--to", hi}, 2, "--compare"},
      {{"plan", dir.file("walled.h5"), "--from", lo, "--to", hi}, 3, "no path"},
      {{"plan", dir.file("walled.h5"), "--planner", "grid", "--from", lo, "--to", hi}, 3, "no path"},
      {{"plan", f, "--planner", "grid", "--max-expansions", "2", "--from", lo, "--to", hi}, 1, "--max-expansions"},
  };
  for (const Case& c : cases) {
    const auto run = run_tool(c.args);
    EXPECT_EQ(run.exit_code, c.exit_code) << c.args[3] << ": " << run.err;
    EXPECT_NE(run.err.find(c.message), std::string::npos) << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;  // one line
  }
}

}  // namespace
}  // namespace cspz
