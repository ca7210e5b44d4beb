// The URDF path of the command line as a user meets it with a robot package's files: --srdf for
// sample, compress and robot (pairs on the chain kept and travelling in the file, the others
// ignored with a message), the neutral default scene, `cspz robot --check`, and the warning on a
// degenerate space. Expected values come from srdf_arm.h's second implementation or from the
// geometry, never from what the tool printed.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <string>
#include <vector>

#include "../cli/run_tool.h"
#include "../container/temp_dir.h"
#include "cspz/collision_census.h"
#include "cspz/raw_io.h"
#include "cspz/robot.h"
#include "srdf_arm.h"

namespace cspz {
namespace {

using testing::run_tool;
using testing::split_words;
using testing::ToolRun;

class SrdfCli : public ::testing::Test {
 protected:
  void SetUp() override {
    std::ofstream(urdf) << testing::kSrdfArmUrdf;
    std::ofstream(srdf) << testing::kSrdfArmSrdf;
  }
  std::string arm_flags() const { return "--urdf " + urdf + " --base base --tip l4"; }

  testing::TempDir dir;
  const std::string urdf = dir.file("arm.urdf"), srdf = dir.file("arm.srdf");
};

constexpr int kSamples = 5;

TEST_F(SrdfCli, SampleWithTheSrdfMatchesTheIndependentCheckAndCarriesThePairs) {
  const std::string raw = dir.file("raw.h5");
  const ToolRun r = run_tool(split_words("sample " + arm_flags() + " --srdf " + srdf + " --samples " +
                                         std::to_string(kSamples) + " --json -o " + raw));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // What the SRDF gave: on stderr, one line, and in the JSON.
  EXPECT_NE(r.err.find("3 disabled pairs kept, 3 ignored (2: link 'hand' is not on the chain from 'base' to 'l4'; "
                       "1: link 'finger' is not on the chain"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["srdf"]["kept"].size(), static_cast<size_t>(testing::kSrdfArmKept));
  ASSERT_EQ(j["srdf"]["ignored"].size(), static_cast<size_t>(testing::kSrdfArmIgnored));
  EXPECT_EQ(j["srdf"]["ignored"][2]["link1"], "finger");
  EXPECT_EQ(j["warning"], nullptr);
  // No obstacles by default.
  EXPECT_EQ(j["scene"], nlohmann::json::parse(R"({"boxes": [], "truss_x": null})"));

  const SampledSpace space = read_raw(raw).value();
  const auto robot_json = nlohmann::json::parse(space.robot_json);
  EXPECT_EQ(robot_json["allowed_pairs"], nlohmann::json::parse(R"([["base", "l1"], ["l1", "l2"], ["l4", "l2"]])"));
  EXPECT_EQ(robot_json["scene"], j["scene"]);
  int64_t forbidden = 0;
  std::vector<double> q(4);
  for (int64_t i = 0; i < space.grid.size(); ++i) {
    space.grid.angles_of(space.grid.voxel_of(i), q);
    const bool expected = testing::independent_forbidden(q, {{0, 1}, {1, 2}, {2, 4}});
    ASSERT_EQ(space.forbidden[static_cast<size_t>(i)], expected ? 1 : 0) << i;
    forbidden += expected;
  }
  EXPECT_DOUBLE_EQ(j["forbidden_fraction"].get<double>(), static_cast<double>(forbidden) / space.grid.size());

  // compress --urdf --srdf: the analytic mask (the pairs are in the file's model) decodes to the
  // same mask, and info names the scene.
  const std::string map = dir.file("arm.cspz"), back = dir.file("back.h5");
  const ToolRun c = run_tool(split_words("compress " + arm_flags() + " --srdf " + srdf + " --samples " +
                                         std::to_string(kSamples) + " --json -o " + map));
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_NE(c.err.find("3 disabled pairs kept, 3 ignored"), std::string::npos) << c.err;
  EXPECT_EQ(nlohmann::json::parse(c.out)["srdf"]["ignored"].size(), 3u);
  ASSERT_EQ(run_tool({"decompress", map, "-o", back}).exit_code, 0);
  EXPECT_EQ(read_raw(back).value().forbidden, space.forbidden);
  const ToolRun info = run_tool({"info", map, "--json"});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_EQ(nlohmann::json::parse(info.out)["scene"], j["scene"]);
  EXPECT_EQ(nlohmann::json::parse(info.out)["robot_model"], "urdf");
  const ToolRun text = run_tool({"info", map});
  EXPECT_NE(text.out.find("scene      no obstacles"), std::string::npos) << text.out;
}

// Without the SRDF l2 and l4, which touch in every pose, forbid everything: the warning names them.
TEST_F(SrdfCli, WithoutTheSrdfTheWarningNamesThePairThatForbidsEverything) {
  const ToolRun r = run_tool(split_words("sample " + arm_flags() + " --samples 4 --json -o " + dir.file("raw.h5")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["forbidden_fraction"], 1.0);
  ASSERT_TRUE(j["warning"].is_object()) << j.dump();
  EXPECT_EQ(j["warning"]["kind"], "mostly_forbidden");
  const auto& cause = j["warning"]["causes"][0];
  EXPECT_EQ(cause["a"], "l2");
  EXPECT_EQ(cause["b"], "l4");
  EXPECT_EQ(cause["fraction"], 1.0);
  EXPECT_NE(r.err.find("warning: 100.00% of the configurations are forbidden"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("l2 and l4 touch in 100.0%"), std::string::npos) << r.err;
}

TEST_F(SrdfCli, BadSrdfsExitTwoWithOneLineAndWriteNothing) {
  const std::string not_xml = dir.file("not_xml.srdf"), ghost = dir.file("ghost.srdf");
  std::ofstream(not_xml) << "disable_collisions: base, l1\n";
  std::ofstream(ghost) << R"(<robot name="arm4"><disable_collisions link1="l1" link2="ghost" reason="Never"/></robot>)";
  const std::string out = dir.file("o.h5"), map = dir.file("o.cspz");
  const std::pair<std::string, std::string> cases[] = {
      {"sample " + arm_flags() + " --srdf " + not_xml + " -o " + out, "--srdf " + not_xml + ": the SRDF is not XML"},
      {"sample " + arm_flags() + " --srdf " + ghost + " -o " + out, "names link 'ghost', which the URDF lacks"},
      {"sample " + arm_flags() + " --srdf " + dir.file("absent.srdf") + " -o " + out, "absent.srdf"},
      {"sample --robot inchworm --dof 3 --srdf " + srdf + " -o " + out, "--srdf and --package-path need --urdf"},
      {"compress " + arm_flags() + " --srdf " + ghost + " -o " + map, "ghost"},
      {"robot " + arm_flags() + " --srdf " + not_xml + " --check", "not XML"},
      {"robot --check", "--urdf"},
  };
  for (const auto& [args, words] : cases) {
    const ToolRun r = run_tool(split_words(args));
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(words), std::string::npos) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
  EXPECT_FALSE(std::ifstream(out).good());
  EXPECT_FALSE(std::ifstream(map).good());
}

// Setup-Assistant-style check: l2 and l4 touch at the zero pose (Default) as everywhere; links
// one joint apart are Adjacent; the fraction with the classified pairs disabled is the
// independent check's on the same seeded poses.
TEST_F(SrdfCli, RobotCheckClassifiesThePairs) {
  const int poses = 300;
  const ToolRun r =
      run_tool(split_words("robot " + arm_flags() + " --check --samples " + std::to_string(poses) + " --json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out)["check"];
  EXPECT_EQ(j["samples"], poses);
  EXPECT_EQ(j["forbidden_fraction"], 1.0);
  const std::vector<std::string> names{"base", "l1", "l2", "l3", "l4"};
  std::vector<std::pair<int, int>> disabled;
  ASSERT_EQ(j["pairs"].size(), 10u);
  for (const auto& p : j["pairs"]) {
    const int a = static_cast<int>(std::find(names.begin(), names.end(), p["link1"]) - names.begin());
    const int b = static_cast<int>(std::find(names.begin(), names.end(), p["link2"]) - names.begin());
    if (b == a + 1) {
      EXPECT_EQ(p["reason"], "Adjacent") << p.dump();
    }
    if (a == 2 && b == 4) {
      EXPECT_EQ(p["reason"], "Default");
      EXPECT_EQ(p["touching_fraction"], 1.0);
    }
    if (!p["reason"].is_null()) disabled.push_back({a, b});
  }
  const auto model = make_urdf_robot({testing::kSrdfArmUrdf, "base", "l4", "", {}, {}, {}}).value();
  const std::vector<double> q = random_configurations(model->default_axes(2), poses, /*seed=*/1);
  int forbidden = 0;
  for (int c = 0; c < poses; ++c) {
    forbidden += testing::independent_forbidden({q.begin() + 4 * c, q.begin() + 4 * c + 4}, disabled);
  }
  EXPECT_DOUBLE_EQ(j["forbidden_fraction_disabled"].get<double>(), static_cast<double>(forbidden) / poses);
  EXPECT_LT(forbidden, poses);
  EXPECT_NE(
      j["srdf_fragment"].get<std::string>().find(R"(<disable_collisions link1="l2" link2="l4" reason="Default"/>)"),
      std::string::npos);
  const auto& flags = j["allow_pair_flags"];
  EXPECT_NE(std::find(flags.begin(), flags.end(), "--allow-pair l2,l4"), flags.end());

  const ToolRun text = run_tool(split_words("robot " + arm_flags() + " --srdf " + srdf + " --check --samples 50"));
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("SRDF fragment:"), std::string::npos) << text.out;
  EXPECT_NE(text.err.find("3 disabled pairs kept"), std::string::npos) << text.err;
}

// The inchworm's truss moved to x < 1 m: joint 1 sits at x = 0.1 and 3 links of 0.1 m reach
// x <= 0.4, so every capsule is in the truss. And one link with no obstacles forbids nothing.
TEST(DegenerateSpace, WarningsFireOnTheInchworm) {
  const testing::TempDir dir;
  const std::string deep = dir.file("deep_truss.json"), empty = dir.file("empty.json");
  std::ofstream(deep) << R"({"truss_x": 1.0})";
  std::ofstream(empty) << "{}";
  const ToolRun r = run_tool(
      split_words("sample --robot inchworm --dof 3 --samples 5 --json --scene " + deep + " -o " + dir.file("a.h5")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["forbidden_fraction"], 1.0);
  EXPECT_EQ(j["warning"]["kind"], "mostly_forbidden");
  ASSERT_EQ(j["warning"]["causes"].size(), 3u);
  for (const auto& c : j["warning"]["causes"]) {
    EXPECT_EQ(c["b"], "truss");
    EXPECT_EQ(c["scene"], true);
    EXPECT_EQ(c["fraction"], 1.0);
  }
  EXPECT_NE(r.err.find("warning: 100.00%"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("link_1 and truss touch in 100.0%"), std::string::npos) << r.err;

  const ToolRun none = run_tool(
      split_words("sample --robot inchworm --dof 1 --samples 5 --json --scene " + empty + " -o " + dir.file("b.h5")));
  ASSERT_EQ(none.exit_code, 0) << none.err;
  const auto n = nlohmann::json::parse(none.out);
  EXPECT_EQ(n["forbidden_fraction"], 0.0);
  EXPECT_EQ(n["warning"]["kind"], "nothing_forbidden");
  EXPECT_NE(none.err.find("warning: no configuration is forbidden"), std::string::npos) << none.err;

  // The default inchworm (29.6% forbidden at 19 samples) gets no warning.
  const ToolRun fine =
      run_tool(split_words("sample --robot inchworm --dof 3 --samples 5 --json -o " + dir.file("c.h5")));
  ASSERT_EQ(fine.exit_code, 0) << fine.err;
  EXPECT_EQ(nlohmann::json::parse(fine.out)["warning"], nullptr);
  EXPECT_TRUE(fine.err.empty()) << fine.err;
}

}  // namespace
}  // namespace cspz
