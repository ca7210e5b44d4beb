// The picture of a planned motion: poses from a plan's JSON, and the bad plans it refuses.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "csv_file.h"
#include "experiments/motion_figure.h"

namespace cspz::experiments {
namespace {

TEST(MotionFigure, StraightAndBentPosesByHand) {
  const std::string dir = ::testing::TempDir() + "/cspz_motion";
  std::filesystem::remove_all(dir);
  // All zero: the chain lies along +x from joint 1 at (0.1, 0). Joint 1 at 90 degrees: straight up.
  const std::string plan = R"({"planner":"roadmap","cost":1.5,"cost_unit":"N m rad",
                               "path":[[0,0,0],[90,0,0],[90,-90,0]]})";
  ASSERT_TRUE(write_motion_figure(plan, dir, /*plots=*/true).is_ok());
  const testing::CsvFile f = testing::read_csv_file(dir + "/motion_poses.csv");
  ASSERT_EQ(f.rows.size(), 3u);
  for (int i = 0; i <= 3; ++i) {
    EXPECT_NEAR(std::stod(f.rows[0].at("x" + std::to_string(i))), 0.1 + 0.1 * i, 1e-12);
    EXPECT_NEAR(std::stod(f.rows[0].at("y" + std::to_string(i))), 0.0, 1e-12);
    EXPECT_NEAR(std::stod(f.rows[1].at("x" + std::to_string(i))), 0.1, 1e-12);
    EXPECT_NEAR(std::stod(f.rows[1].at("y" + std::to_string(i))), 0.1 * i, 1e-12);
  }
  // Up one link, then turned back to +x for the last two.
  EXPECT_NEAR(std::stod(f.rows[2].at("x3")), 0.3, 1e-12);
  EXPECT_NEAR(std::stod(f.rows[2].at("y3")), 0.1, 1e-12);
  EXPECT_TRUE(testing::is_png(dir + "/motion.png"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/report.md"));
  std::filesystem::remove_all(dir);
}

TEST(MotionFigure, RejectsPlansWithoutAUsablePath) {
  const std::string dir = ::testing::TempDir() + "/cspz_motion_bad";
  for (const char* bad : {"not json", "[1,2]", R"({"path":[]})", R"({"path":[[0,0],[0,0,0]]})", R"({"path":[["a"]]})",
                          R"({"path":[[0,0,0,0,0,0,0,0,0]]})"}) {
    const Status s = write_motion_figure(bad, dir, /*plots=*/false);
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument) << bad;
  }
}

TEST(MotionFigure, CommandLineErrorsExitTwo) {
  const std::string tool = CSPZ_TOOL;
  const std::string dir = ::testing::TempDir() + "/cspz_motion_cli";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/bad.json") << "{\"path\": 3}";
  const auto run = [](const std::string& cmd) { return WEXITSTATUS(std::system((cmd + " 2>/dev/null").c_str())); };
  EXPECT_EQ(run(tool + " experiment motion " + dir + "/bad.json --out " + dir), 2);
  EXPECT_EQ(run(tool + " experiment motion " + dir + "/missing.json --out " + dir), 2);
  EXPECT_EQ(run(tool + " experiment paper"), 2);  // --out is required
  EXPECT_EQ(run(tool + " experiment paper --out " + dir + " --threads -1"), 2);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cspz::experiments
