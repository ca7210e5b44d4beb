// SRDF pairs against a URDF chain, and the part pairs a model reports: the Panda-like arm of
// srdf_arm.h with its SRDF against a second implementation of its collision check (Eigen + FCL
// called directly), the pairs off the chain ignored with the reason, bad SRDFs refused; each
// model's contacts agree with its forbidden test.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <random>
#include <vector>

#include "cspz/collision_census.h"
#include "cspz/robot.h"
#include "cspz/srdf.h"
#include "default_inchworm.h"
#include "srdf_arm.h"
#include "test_scale.h"

namespace cspz {
namespace {

UrdfRobotSpec arm_spec() {
  UrdfRobotSpec s;
  s.urdf_text = testing::kSrdfArmUrdf;
  s.base_link = "base";
  s.tip_link = "l4";
  return s;
}

// The arm with its SRDF's pairs on the chain allowed.
std::unique_ptr<RobotModel> arm_with_srdf() {
  UrdfRobotSpec spec = arm_spec();
  const SrdfPairs pairs = read_srdf_pairs(spec, testing::kSrdfArmSrdf).value();
  for (const SrdfDisabledPair& p : pairs.kept) spec.allowed_pairs.emplace_back(p.link1, p.link2);
  return make_urdf_robot(spec).value();
}

TEST(Srdf, KeepsThePairsOnTheChainAndSaysWhyItIgnoresTheOthers) {
  const auto pairs = read_srdf_pairs(arm_spec(), testing::kSrdfArmSrdf);
  ASSERT_TRUE(pairs.is_ok()) << pairs.status().to_string();
  ASSERT_EQ(pairs->kept.size(), static_cast<size_t>(testing::kSrdfArmKept));
  EXPECT_EQ(pairs->kept[2].link1, "l4");
  EXPECT_EQ(pairs->kept[2].link2, "l2");
  EXPECT_EQ(pairs->kept[2].reason, "Default");
  ASSERT_EQ(pairs->ignored.size(), static_cast<size_t>(testing::kSrdfArmIgnored));
  EXPECT_EQ(pairs->ignored[0].pair.link2, "hand");
  EXPECT_EQ(pairs->ignored[0].why, "link 'hand' is not on the chain from 'base' to 'l4'");
  EXPECT_EQ(pairs->ignored[2].why, "link 'finger' is not on the chain from 'base' to 'l4'");
  // With l4 as the base's... a longer chain keeps the hand's pairs.
  UrdfRobotSpec to_finger = arm_spec();
  to_finger.tip_link = "finger";
  EXPECT_EQ(read_srdf_pairs(to_finger, testing::kSrdfArmSrdf).value().kept.size(), 6u);
}

TEST(Srdf, BadSrdfsGetClearErrors) {
  auto expect = [](const std::string& srdf, StatusCode code, const std::string& words) {
    const auto r = read_srdf_pairs(arm_spec(), srdf);
    ASSERT_FALSE(r.is_ok()) << words;
    EXPECT_EQ(r.status().code(), code) << r.status().to_string();
    EXPECT_NE(r.status().message().find(words), std::string::npos) << r.status().message();
  };
  expect("this is not XML", StatusCode::kInvalidArgument, "not XML");
  expect("", StatusCode::kInvalidArgument, "not XML");
  expect("<robot><disable_collisions link1=\"l1\" link2=\"l3\"></robot>", StatusCode::kInvalidArgument, "not XML");
  expect("<srdf/>", StatusCode::kInvalidArgument, "not <robot>");
  expect("<robot><disable_collisions link1=\"l1\"/></robot>", StatusCode::kInvalidArgument, "lacks link1 or link2");
  expect("<robot>\n<disable_collisions link1=\"l1\" link2=\"gripper\"/></robot>", StatusCode::kNotFound,
         "line 2 names link 'gripper', which the URDF lacks");
}

// The model with the SRDF forbids exactly what the second implementation forbids, on a grid and
// at random poses; l2 and l4 touch in every pose, so without the SRDF everything is forbidden.
TEST(Srdf, ArmWithItsSrdfMatchesAnIndependentCollisionCheck) {
  const auto robot = arm_with_srdf();
  const auto bare = make_urdf_robot(arm_spec()).value();
  const std::vector<std::pair<int, int>> allowed{{0, 1}, {1, 2}, {2, 4}};  // the kept pairs, as chain indices
  const Grid grid = Grid::make(robot->default_axes(test::scaled(7, 5))).value();
  int64_t forbidden = 0;
  std::vector<double> q(4);
  for (int64_t i = 0; i < grid.size(); ++i) {
    grid.angles_of(grid.voxel_of(i), q);
    const bool expected = testing::independent_forbidden(q, allowed);
    ASSERT_EQ(robot->is_forbidden(q), expected) << i;
    ASSERT_TRUE(bare->is_forbidden(q)) << i;
    forbidden += expected;
  }
  EXPECT_GT(forbidden, grid.size() / 20);
  EXPECT_LT(forbidden, grid.size() * 19 / 20);
}

// contacts() touches exactly the pairs the independent check finds touching, and a
// configuration is forbidden exactly when a checked pair touches.
TEST(PartPairs, UrdfContactsMatchTheIndependentCheckAndTheForbiddenTest) {
  const auto robot = arm_with_srdf();
  const std::vector<PartPair> pairs = robot->part_pairs();
  // base, l1, l2, l3, l4: 10 pairs, 4 adjacent, 3 of the others allowed by the SRDF... of which
  // 2 are adjacent: 10 - 4 - 1 checked.
  ASSERT_EQ(pairs.size(), 10u);
  EXPECT_EQ(std::count_if(pairs.begin(), pairs.end(), [](const PartPair& p) { return p.adjacent; }), 4);
  EXPECT_EQ(std::count_if(pairs.begin(), pairs.end(), [](const PartPair& p) { return p.checked; }), 5);
  const std::vector<std::string> names{"base", "l1", "l2", "l3", "l4"};
  const auto links = testing::arm_links();
  const std::vector<double> poses = random_configurations(robot->default_axes(2), test::scaled(400, 100), /*seed=*/7);
  const CollisionCensus census = collision_census(*robot, poses, 2).value();
  ASSERT_EQ(census.configurations, static_cast<int64_t>(poses.size() / 4));
  int64_t forbidden = 0;
  for (int64_t c = 0; c < census.configurations; ++c) {
    const std::vector<double> q(poses.begin() + 4 * c, poses.begin() + 4 * c + 4);
    const auto frames = testing::arm_frames(q);
    for (size_t p = 0; p < pairs.size(); ++p) {
      const int a = static_cast<int>(std::find(names.begin(), names.end(), pairs[p].a) - names.begin());
      const int b = static_cast<int>(std::find(names.begin(), names.end(), pairs[p].b) - names.begin());
      ASSERT_EQ(census.touching[static_cast<size_t>(c) * pairs.size() + p] != 0,
                testing::arm_links_touch(links, frames, a, b))
          << c << " " << pairs[p].a << " " << pairs[p].b;
    }
    forbidden += robot->is_forbidden(q);
  }
  EXPECT_EQ(census.forbidden(), forbidden);
  // l2 and l4 touch everywhere.
  const size_t l2_l4 =
      std::find_if(pairs.begin(), pairs.end(), [](const PartPair& p) { return p.a == "l2" && p.b == "l4"; }) -
      pairs.begin();
  EXPECT_EQ(census.touching_count(l2_l4), census.configurations);
  EXPECT_FALSE(pairs[l2_l4].checked);
}

TEST(PartPairs, InchwormContactsAgreeWithItsForbiddenTest) {
  InchwormParams p;
  p.links = 5;
  Scene scene = Scene::default_scene();
  scene.boxes.push_back({0.15, 0.3, -0.1, 0.0});
  const auto robot = make_inchworm(p, scene).value();
  const std::vector<PartPair> pairs = robot->part_pairs();
  ASSERT_EQ(pairs.size(), 10u + 5u * 3u);  // link pairs, then each link with the truss and two boxes
  EXPECT_EQ(pairs[0], (PartPair{"link_1", "link_2", false, true, false}));
  EXPECT_EQ(pairs[10], (PartPair{"link_1", "truss", true, false, true}));
  EXPECT_EQ(pairs[12], (PartPair{"link_1", "box 1", true, false, true}));
  const Grid grid = Grid::make(robot->default_axes(test::scaled(9, 5))).value();
  std::vector<double> all;
  std::vector<double> q(5);
  int64_t forbidden = 0;
  for (int64_t i = 0; i < grid.size(); ++i) {
    grid.angles_of(grid.voxel_of(i), q);
    all.insert(all.end(), q.begin(), q.end());
    forbidden += robot->is_forbidden(q);
  }
  const CollisionCensus one = collision_census(*robot, all, 1).value();
  const CollisionCensus two = collision_census(*robot, all, 2).value();
  EXPECT_EQ(one.touching, two.touching);
  EXPECT_EQ(one.forbidden(), forbidden);
  EXPECT_GT(forbidden, 0);
  // Adjacent capsules share a joint: they always touch.
  EXPECT_EQ(one.touching_count(0), grid.size());
  // The truss alone, for link 1 at angle q: its far end's x is 0.1 + 0.1 cos q, below the
  // radius 0.015 only past 90 degrees; never in -90..90.
  EXPECT_EQ(one.touching_count(10), 0);
}

TEST(PartPairs, RandomConfigurationsAreSeededAndInRange) {
  const std::vector<Axis> axes{{-10, 20, 4}, {0, 90, 10}};
  const auto a = random_configurations(axes, 500, 3), b = random_configurations(axes, 500, 3);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, random_configurations(axes, 500, 4));
  const auto on = random_configurations(axes, 500, 3, /*on_samples=*/true);
  for (size_t i = 0; i < a.size(); i += 2) {
    EXPECT_GE(a[i], -10);
    EXPECT_LT(a[i], 20);
    EXPECT_GE(a[i + 1], 0);
    EXPECT_LT(a[i + 1], 90);
    EXPECT_NEAR(std::remainder(on[i] + 10, 10), 0.0, 1e-9);
    EXPECT_NEAR(std::remainder(on[i + 1], 10), 0.0, 1e-9);
  }
}

}  // namespace
}  // namespace cspz
