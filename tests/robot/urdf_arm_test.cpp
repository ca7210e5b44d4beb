// A hand-written 3-joint URDF with offsets, tilted axes, a fixed joint and off-axis centres of
// mass, against a direct sum of moments (Eigen forward kinematics, no KDL), and its sphere
// collisions against centre distances. Then URDFs that must be rejected.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "cspz/robot.h"
#include "test_scale.h"

namespace cspz {
namespace {

// base -> j1 (vertical z axis) -> l1 -> j2 (tilted) -> l2 -> fixed -> l2b -> j3 (tilted) -> l3
const char* kArm = R"(<?xml version="1.0"?>
<robot name="arm3">
  <link name="base"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/>
    <origin xyz="0.05 0.0 0.2" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.0" upper="2.0" effort="1" velocity="1"/>
  </joint>
  <link name="l1">
    <inertial><origin xyz="0.03 0.01 0.1" rpy="0.1 0.2 0.3"/><mass value="1.5"/>
      <inertia ixx="0.01" ixy="0.001" ixz="0" iyy="0.02" iyz="0" izz="0.03"/></inertial>
    <collision><origin xyz="0 0 0.05"/><geometry><sphere radius="0.17"/></geometry></collision>
  </link>
  <joint name="j2" type="revolute">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="0.0 0.02 0.25" rpy="0.3 -0.2 0.5"/><axis xyz="0.2 1 0.1"/>
    <limit lower="-1.5" upper="1.5" effort="1" velocity="1"/>
  </joint>
  <link name="l2">
    <inertial><origin xyz="0.12 0 0.01"/><mass value="0.8"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
  </link>
  <joint name="j2_fixed" type="fixed">
    <parent link="l2"/><child link="l2b"/>
    <origin xyz="0.2 0.0 0.0" rpy="0 0.4 0"/>
  </joint>
  <link name="l2b">
    <inertial><origin xyz="0.01 0.02 0"/><mass value="0.3"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
  </link>
  <joint name="j3" type="continuous">
    <parent link="l2b"/><child link="l3"/>
    <origin xyz="0.05 0 0" rpy="0 0 -0.7"/><axis xyz="1 0.5 -0.3"/>
  </joint>
  <link name="l3">
    <inertial><origin xyz="0.1 -0.02 0.03"/><mass value="0.5"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
    <collision><origin xyz="0.15 0 0"/><geometry><sphere radius="0.05"/></geometry></collision>
  </link>
</robot>
)";

using Eigen::Affine3d;
using Eigen::AngleAxisd;
using Eigen::Vector3d;

Affine3d origin(Vector3d xyz, Vector3d rpy) {
  Affine3d t = Affine3d::Identity();
  t.translate(xyz);
  t.rotate(AngleAxisd(rpy.z(), Vector3d::UnitZ()) * AngleAxisd(rpy.y(), Vector3d::UnitY()) *
           AngleAxisd(rpy.x(), Vector3d::UnitX()));
  return t;
}

struct Expected {
  std::vector<double> tau;
  Vector3d s1, s3;    // sphere centres in the base frame
  Vector3d c3a, c3b;  // in the base frame: l3's points (0.1, 0, 0) and (0.2, 0, 0)
};

// Forward kinematics by hand; torque_i = axis_i . sum over masses after joint i of
// (c - p_i) x (m g z): the holding torque against gravity g along -z.
Expected by_hand(const std::vector<double>& q_deg) {
  const double g = 9.81;
  auto rad = [](double d) { return d * std::numbers::pi / 180; };
  const Vector3d a1 = Vector3d(0, 0, 1), a2 = Vector3d(0.2, 1, 0.1).normalized(),
                 a3 = Vector3d(1, 0.5, -0.3).normalized();
  const Affine3d j1 = origin({0.05, 0, 0.2}, {0, 0, 0});
  const Affine3d l1 = j1 * AngleAxisd(rad(q_deg[0]), a1);
  const Affine3d j2 = l1 * origin({0, 0.02, 0.25}, {0.3, -0.2, 0.5});
  const Affine3d l2 = j2 * AngleAxisd(rad(q_deg[1]), a2);
  const Affine3d l2b = l2 * origin({0.2, 0, 0}, {0, 0.4, 0});
  const Affine3d j3 = l2b * origin({0.05, 0, 0}, {0, 0, -0.7});
  const Affine3d l3 = j3 * AngleAxisd(rad(q_deg[2]), a3);
  struct Mass {
    double m;
    Vector3d c;
    int after;  // carried by joints 0..after
  };
  const Mass masses[] = {{1.5, l1 * Vector3d(0.03, 0.01, 0.1), 0},
                         {0.8, l2 * Vector3d(0.12, 0, 0.01), 1},
                         {0.3, l2b * Vector3d(0.01, 0.02, 0), 1},
                         {0.5, l3 * Vector3d(0.1, -0.02, 0.03), 2}};
  const Vector3d pivots[] = {j1.translation(), j2.translation(), j3.translation()};
  const Vector3d axes[] = {j1.linear() * a1, j2.linear() * a2, j3.linear() * a3};
  Expected e;
  for (int i = 0; i < 3; ++i) {
    Vector3d moment = Vector3d::Zero();
    for (const Mass& m : masses) {
      if (m.after >= i) moment += (m.c - pivots[i]).cross(Vector3d(0, 0, m.m * g));
    }
    e.tau.push_back(axes[i].dot(moment));
  }
  e.s1 = l1 * Vector3d(0, 0, 0.05);
  e.s3 = l3 * Vector3d(0.15, 0, 0);
  e.c3a = l3 * Vector3d(0.1, 0, 0);
  e.c3b = l3 * Vector3d(0.2, 0, 0);
  return e;
}

UrdfRobotSpec arm_spec() {
  UrdfRobotSpec s;
  s.urdf_text = kArm;
  s.base_link = "base";
  s.tip_link = "l3";
  s.scene = Scene{};
  return s;
}

TEST(UrdfArm, TorquesMatchADirectSumOfMoments) {
  const auto robot = make_urdf_robot(arm_spec());
  ASSERT_TRUE(robot.is_ok()) << robot.status().to_string();
  ASSERT_EQ((*robot)->dof(), 3);
  // j1's axis is vertical: no gravity torque at any pose, so the default torque joint is j2.
  EXPECT_EQ(nlohmann::json::parse((*robot)->to_json())["torque_joint"], "j2");
  const auto axes = (*robot)->default_axes(5);
  EXPECT_NEAR(axes[0].min_deg, -2.0 * 180 / std::numbers::pi, 1e-8);
  EXPECT_EQ(axes[2].min_deg, -180);  // continuous
  EXPECT_EQ(axes[2].max_deg, 180);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> angle(-85, 85);
  auto ev = (*robot)->make_evaluator(FieldKind::kEffort);
  for (int t = 0; t < test::scaled(500, 100); ++t) {
    const std::vector<double> q{angle(rng), angle(rng), 2 * angle(rng)};
    const Expected e = by_hand(q);
    double tau1 = 0, max_t = 0, effort = 0;
    bool f1, f2, f3;
    ASSERT_TRUE((*robot)->evaluate(q, FieldKind::kTau1, &tau1, &f1).is_ok());
    ASSERT_TRUE((*robot)->evaluate(q, FieldKind::kMaxTorque, &max_t, &f2).is_ok());
    ASSERT_TRUE(ev->evaluate(q, &effort, &f3).is_ok());
    EXPECT_NEAR(tau1, e.tau[1], 1e-9);
    EXPECT_NEAR(max_t, std::max({std::abs(e.tau[0]), std::abs(e.tau[1]), std::abs(e.tau[2])}), 1e-9);
    EXPECT_NEAR(effort, e.tau[0] * e.tau[0] + e.tau[1] * e.tau[1] + e.tau[2] * e.tau[2], 1e-9);
    EXPECT_NEAR(e.tau[0], 0.0, 1e-12);
  }
  UrdfRobotSpec named = arm_spec();
  named.torque_joint = "j3";
  double v;
  bool f;
  const std::vector<double> q{10, 20, 30};
  ASSERT_TRUE(make_urdf_robot(named).value()->evaluate(q, FieldKind::kTau1, &v, &f).is_ok());
  EXPECT_NEAR(v, by_hand(q).tau[2], 1e-9);
}

// Where l3's collision shape is, as computed by hand: the distance from l1's sphere centre to
// l3's shape's centre (a point, or a capsule's axis), and the lowest x of that centre.
struct Contact {
  double distance, lowest_x;
};

// Random poses of the arm (its shapes of radius 0.05 on l3 and 0.17 on l1, the truss at x <
// -0.2): forbidden exactly when the two shapes meet (distance < 0.22) or l3's reaches the truss
// (lowest_x < -0.15). Poses within 1e-6 of either edge are skipped; both cases must occur.
template <typename ContactOf>
void expect_collisions(const RobotModel& robot, std::mt19937_64& rng, ContactOf contact_of) {
  std::uniform_real_distribution<double> a1(-114, 114), a2(-85, 85), a3(-180, 180);
  int touching = 0, truss = 0;
  const int trials = test::scaled(3000, 500);
  for (int t = 0; t < trials; ++t) {
    const std::vector<double> q{a1(rng), a2(rng), a3(rng)};
    const Contact c = contact_of(by_hand(q));
    const bool touch = c.distance < 0.22, in_truss = c.lowest_x < -0.15;
    if (std::min(std::abs(c.distance - 0.22), std::abs(c.lowest_x + 0.15)) < 1e-6) continue;
    ASSERT_EQ(robot.is_forbidden(q), touch || in_truss) << t;
    touching += touch;
    truss += in_truss;
  }
  EXPECT_GT(touching, 0);
  EXPECT_GT(truss, 0);
}

TEST(UrdfArm, SphereCollisionsMatchCentreDistances) {
  UrdfRobotSpec spec = arm_spec();
  spec.scene.truss_x = -0.2;
  const auto robot = make_urdf_robot(spec).value();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> a1(-114, 114), a2(-85, 85), a3(-180, 180);
  // l1's sphere stays on j1's axis at x = 0.05 (0.05 - 0.17 > -0.2); l3's reaches the truss when
  // its centre's x is below -0.2 + 0.05.
  expect_collisions(*robot, rng, [](const Expected& e) { return Contact{(e.s1 - e.s3).norm(), e.s3.x()}; });
  // An allowed pair is never checked.
  spec.allowed_pairs = {{"l3", "l1"}};
  spec.scene = Scene{};
  const auto allowed = make_urdf_robot(spec).value();
  for (int t = 0; t < 300; ++t) EXPECT_FALSE(allowed->is_forbidden(std::vector<double>{a1(rng), a2(rng), a3(rng)}));
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  s.replace(s.find(from), from.size(), to);
  return s;
}

// Distance from p to the segment [a, b].
double segment_distance(const Vector3d& p, const Vector3d& a, const Vector3d& b) {
  const Vector3d d = b - a;
  const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * d)).norm();
}

// l3's sphere replaced by a capsule along l3's x axis (urdfdom has no capsule; cspz reads it):
// radius 0.05, its axis from x = 0.1 to 0.2 (length 0.1, centred at 0.15, the origin's z axis
// turned onto x). It meets l1's sphere (radius 0.17) when that sphere's centre comes within
// 0.22 of the axis, and the truss x < -0.2 when an axis end's x is below -0.15.
TEST(UrdfArm, CapsuleCollisionsMatchSegmentDistances) {
  UrdfRobotSpec spec = arm_spec();
  spec.urdf_text = replaced(kArm, "<origin xyz=\"0.15 0 0\"/><geometry><sphere radius=\"0.05\"/>",
                            "<origin xyz=\"0.15 0 0\" rpy=\"0 1.5707963267948966 0\"/><geometry>"
                            "<capsule radius=\"0.05\" length=\"0.1\"/>");
  spec.scene.truss_x = -0.2;
  const auto robot = make_urdf_robot(spec);
  ASSERT_TRUE(robot.is_ok()) << robot.status().to_string();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> a1(-114, 114), a2(-85, 85), a3(-180, 180);
  expect_collisions(**robot, rng, [](const Expected& e) {
    return Contact{segment_distance(e.s1, e.c3a, e.c3b), std::min(e.c3a.x(), e.c3b.x())};
  });
  // The file's model (the URDF text with its capsule) gives the same answers.
  const auto back = robot_from_json((*robot)->to_json()).value();
  for (int t = 0; t < 300; ++t) {
    const std::vector<double> q{a1(rng), a2(rng), a3(rng)};
    EXPECT_EQ(back->is_forbidden(q), (*robot)->is_forbidden(q));
  }
}

TEST(UrdfArm, JsonRoundTrip) {
  UrdfRobotSpec spec = arm_spec();
  spec.allowed_pairs = {{"l1", "l3"}};
  const auto robot = make_urdf_robot(spec).value();
  const auto back = robot_from_json(robot->to_json());
  ASSERT_TRUE(back.is_ok()) << back.status().to_string();
  EXPECT_EQ((*back)->to_json(), robot->to_json());
}

// One bad spec each: the error code and the words its message must hold.
struct BadSpec {
  const char* name;
  void (*spoil)(UrdfRobotSpec*);
  StatusCode code;
  const char* words;
};

class UrdfArmBadInput : public ::testing::TestWithParam<BadSpec> {};

TEST_P(UrdfArmBadInput, IsRejectedWithAClearMessage) {
  UrdfRobotSpec spec = arm_spec();
  GetParam().spoil(&spec);
  const auto r = make_urdf_robot(spec);
  ASSERT_FALSE(r.is_ok()) << GetParam().words;
  EXPECT_EQ(r.status().code(), GetParam().code) << r.status().to_string();
  EXPECT_NE(r.status().message().find(GetParam().words), std::string::npos) << r.status().message();
  EXPECT_EQ(exit_code_for(r.status()), 2);
}

INSTANTIATE_TEST_SUITE_P(
    UrdfArm, UrdfArmBadInput,
    ::testing::Values(
        BadSpec{"UnknownTip", [](UrdfRobotSpec* s) { s->tip_link = "hand"; }, StatusCode::kNotFound, "hand"},
        BadSpec{"TipAboveBase",
                [](UrdfRobotSpec* s) {
                  s->base_link = "l3";
                  s->tip_link = "l1";
                },
                StatusCode::kInvalidArgument, "not below base"},
        BadSpec{"PrismaticJoint",
                [](UrdfRobotSpec* s) {
                  s->urdf_text = replaced(kArm, "name=\"j2\" type=\"revolute\"", "name=\"j2\" type=\"prismatic\"");
                },
                StatusCode::kUnsupported, "prismatic"},
        BadSpec{"MeshNotGiven",
                [](UrdfRobotSpec* s) {
                  s->urdf_text = replaced(kArm, "<sphere radius=\"0.05\"/>", "<mesh filename=\"hand.stl\"/>");
                },
                StatusCode::kInvalidArgument, "mesh collision shape 'hand.stl', which UrdfRobotSpec::meshes lacks"},
        // A collision shape urdfdom cannot read (it logs it and drops the shape) is an error, not a
        // link without collisions.
        BadSpec{"UnreadableShape",
                [](UrdfRobotSpec* s) {
                  s->urdf_text = replaced(kArm, "<sphere radius=\"0.05\"/>", "<cone radius=\"0.05\" length=\"0.1\"/>");
                },
                StatusCode::kInvalidArgument, "skips: Unknown geometry type 'cone'"},
        BadSpec{"NegativeCapsuleRadius",
                [](UrdfRobotSpec* s) {
                  s->urdf_text =
                      replaced(kArm, "<sphere radius=\"0.05\"/>", "<capsule radius=\"-0.05\" length=\"0.1\"/>");
                },
                StatusCode::kInvalidArgument, "link 'l3': capsule radius must be positive"},
        BadSpec{"BadOrigin",
                [](UrdfRobotSpec* s) {
                  s->urdf_text =
                      replaced(kArm, "<origin xyz=\"0.15 0 0\"/><geometry><sphere radius=\"0.05\"/>",
                               "<origin xyz=\"0.15 0\"/><geometry><capsule radius=\"0.05\" length=\"0.1\"/>");
                },
                StatusCode::kInvalidArgument, "origin xyz \"0.15 0\" is not three finite numbers"},
        // The model's JSON carries the URDF text, and JSON text is UTF-8.
        BadSpec{"NotUtf8",
                [](UrdfRobotSpec* s) { s->urdf_text = replaced(kArm, "<robot", "<!-- \xff\xfe -->\n<robot"); },
                StatusCode::kInvalidArgument, "is not valid UTF-8"},
        BadSpec{"NotXml", [](UrdfRobotSpec* s) { s->urdf_text = "<robot name=\"x\"><link name=\"a\"/>"; },
                StatusCode::kInvalidArgument, "cannot parse"},
        BadSpec{"UnknownTorqueJoint", [](UrdfRobotSpec* s) { s->torque_joint = "j9"; }, StatusCode::kNotFound, "j9"},
        BadSpec{"UnknownAllowedLink",
                [](UrdfRobotSpec* s) {
                  s->allowed_pairs = {{"l1", "gripper"}};
                },
                StatusCode::kNotFound, "gripper"},
        BadSpec{"NoMovableJoint", [](UrdfRobotSpec* s) { s->tip_link = "base"; }, StatusCode::kInvalidArgument,
                "no movable joint"},
        // A link its own parent (urdfdom accepts it): the walk up from the tip would never end.
        BadSpec{"LinkItsOwnParent",
                [](UrdfRobotSpec* s) {
                  s->urdf_text = replaced(kArm, "<parent link=\"l2b\"/><child link=\"l3\"/>",
                                          "<parent link=\"l3\"/><child link=\"l3\"/>");
                },
                StatusCode::kInvalidArgument, "form a cycle"}),
    [](const ::testing::TestParamInfo<BadSpec>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace cspz
