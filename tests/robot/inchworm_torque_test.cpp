// The inchworm's torques against closed forms written out by hand for 1, 2 and 3 links.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "cspz/robot.h"

namespace cspz {
namespace {

constexpr double kG = 9.81, kL = 0.10, kMl = 0.05, kMs = 0.066, kMf = 0.04;

double c(double deg) { return std::cos(deg * std::numbers::pi / 180.0); }

std::unique_ptr<RobotModel> inchworm(int links) {
  InchwormParams p;
  p.links = links;
  return make_inchworm(p, Scene{}).value();
}

double eval(const RobotModel& m, const std::vector<double>& q, FieldKind kind) {
  double v = 0;
  bool f = false;
  EXPECT_TRUE(m.evaluate(q, kind, &v, &f).is_ok());
  return v;
}

// tau_i for the closed forms below, joint by joint.
std::vector<double> closed_form_torques(const std::vector<double>& q) {
  const double c1 = c(q[0]);
  if (q.size() == 1) return {kG * (kMl * kL / 2 + kMf * kL) * c1};
  const double c12 = c(q[0] + q[1]);
  if (q.size() == 2) {
    return {kG * (kMl * kL / 2 * c1 + kMs * kL * c1 + kMl * (kL * c1 + kL / 2 * c12) + kMf * (kL * c1 + kL * c12)),
            kG * (kMl * kL / 2 + kMf * kL) * c12};
  }
  const double c123 = c(q[0] + q[1] + q[2]);
  return {kG * (kMl * kL / 2 * c1 + kMs * kL * c1 + kMl * (kL * c1 + kL / 2 * c12) + kMs * (kL * c1 + kL * c12) +
                kMl * (kL * c1 + kL * c12 + kL / 2 * c123) + kMf * (kL * c1 + kL * c12 + kL * c123)),
          kG * (kMl * kL / 2 * c12 + kMs * kL * c12 + kMl * (kL * c12 + kL / 2 * c123) + kMf * (kL * c12 + kL * c123)),
          kG * (kMl * kL / 2 + kMf * kL) * c123};
}

TEST(InchwormTorque, ClosedFormOneTwoThreeLinks) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(-90, 90);
  for (int links = 1; links <= 3; ++links) {
    const auto model = inchworm(links);
    for (int trial = 0; trial < 200; ++trial) {
      std::vector<double> q(links);
      for (double& a : q) a = angle(rng);
      const std::vector<double> tau = closed_form_torques(q);
      double max_abs = 0, effort = 0;
      for (double t : tau) {
        max_abs = std::max(max_abs, std::abs(t));
        effort += t * t;
      }
      EXPECT_NEAR(eval(*model, q, FieldKind::kTau1), tau[0], 1e-12) << links << " links";
      EXPECT_NEAR(eval(*model, q, FieldKind::kMaxTorque), max_abs, 1e-12) << links << " links";
      EXPECT_NEAR(eval(*model, q, FieldKind::kEffort), effort, 1e-12) << links << " links";
    }
  }
}

TEST(InchwormTorque, StretchedSixLinksByHand) {
  // All joints at 0: link k's midpoint at (k - 0.5) L, joint k + 1 at k L from joint 1.
  double expected = 0;
  for (int k = 1; k <= 6; ++k) expected += kMl * (k - 0.5) * kL + (k < 6 ? kMs : kMf) * k * kL;
  expected *= kG;
  EXPECT_NEAR(eval(*inchworm(6), std::vector<double>(6, 0.0), FieldKind::kTau1), expected, 1e-12);
  // Joint 1 straight up: every mass sits above joint 1, no torque.
  std::vector<double> up(6, 0.0);
  up[0] = 90;
  EXPECT_NEAR(eval(*inchworm(6), up, FieldKind::kTau1), 0.0, 1e-15);
}

TEST(InchwormTorque, BoxWalkMatchesPointEvaluation) {
  const auto model = inchworm(3);
  const Grid grid = Grid::make(model->default_axes(7)).value();
  const IndexBox box{{1, 0, 2}, {5, 7, 6}};
  const int64_t n = box.voxels(3);
  std::vector<float> field(n);
  std::vector<uint8_t> forbidden(n);
  auto ev = model->make_evaluator(FieldKind::kTau1);
  ASSERT_TRUE(ev->evaluate_box(grid, box, field, forbidden).is_ok());
  int64_t i = 0;
  for (int64_t a = box.lo[0]; a < box.hi[0]; ++a)
    for (int64_t b = box.lo[1]; b < box.hi[1]; ++b)
      for (int64_t d = box.lo[2]; d < box.hi[2]; ++d, ++i) {
        const std::vector<double> q{grid.axis(0).angle_deg(a), grid.axis(1).angle_deg(b), grid.axis(2).angle_deg(d)};
        // The same voxel evaluated alone gives the same bits; both match the closed form.
        EXPECT_EQ(field[i], static_cast<float>(eval(*model, q, FieldKind::kTau1))) << i;
        EXPECT_NEAR(field[i], closed_form_torques(q)[0], 1e-7) << i;
      }
}

TEST(InchwormModel, JointPositionsFollowAbsoluteAngles) {
  InchwormParams p;
  p.links = 3;
  const std::vector<double> q{30, -60, 45};
  const auto pts = inchworm_joint_positions(p, q);
  ASSERT_EQ(pts.size(), 4u);
  double x = 0.10, y = 0, theta = 0;
  EXPECT_DOUBLE_EQ(pts[0].x, x);
  for (int k = 0; k < 3; ++k) {
    theta += q[k] * std::numbers::pi / 180;
    x += kL * std::cos(theta);
    y += kL * std::sin(theta);
    EXPECT_NEAR(pts[k + 1].x, x, 1e-15);
    EXPECT_NEAR(pts[k + 1].y, y, 1e-15);
  }
}

TEST(InchwormModel, JsonRoundTripRebuildsTheSameModel) {
  InchwormParams p;
  p.links = 4;
  p.foot_mass = 0.07;
  Scene s;
  s.truss_x = -0.02;
  s.boxes.push_back({0.3, 0.4, -0.1, 0.1});
  const auto model = make_inchworm(p, s).value();
  const auto back = robot_from_json(model->to_json());
  ASSERT_TRUE(back.is_ok()) << back.status().to_string();
  EXPECT_EQ((*back)->to_json(), model->to_json());
  const std::vector<double> q{10, 20, -30, 40};
  EXPECT_EQ(eval(**back, q, FieldKind::kEffort), eval(*model, q, FieldKind::kEffort));
}

TEST(InchwormModel, BadParametersAreRejected) {
  InchwormParams p;
  p.links = 9;
  EXPECT_EQ(make_inchworm(p, Scene{}).status().code(), StatusCode::kInvalidArgument);
  p.links = 0;
  EXPECT_FALSE(make_inchworm(p, Scene{}).is_ok());
  p.links = 3;
  p.radius = -1;
  EXPECT_FALSE(make_inchworm(p, Scene{}).is_ok());
  nlohmann::json j = nlohmann::json::parse(make_inchworm(InchwormParams{}, Scene{}).value()->to_json());
  j["lenght"] = 1;
  const auto r = robot_from_json(j.dump());
  ASSERT_FALSE(r.is_ok());
  EXPECT_NE(r.status().message().find("lenght"), std::string::npos) << r.status().message();
  EXPECT_FALSE(robot_from_json(R"({"model": "snake"})").is_ok());
  EXPECT_EQ(robot_from_json("{not json").status().code(), StatusCode::kInvalidArgument);
}

TEST(FieldKind, NamesRoundTrip) {
  for (FieldKind k : {FieldKind::kTau1, FieldKind::kMaxTorque, FieldKind::kEffort}) {
    EXPECT_EQ(parse_field_kind(field_kind_name(k)).value(), k);
  }
  EXPECT_FALSE(parse_field_kind("torque").is_ok());
  EXPECT_EQ(field_info_for(FieldKind::kEffort).unit, "N^2 m^2");
}

}  // namespace
}  // namespace cspz
