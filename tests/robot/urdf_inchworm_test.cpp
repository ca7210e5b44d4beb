// Two independent implementations checking each other: the built-in inchworm against its URDF
// sampled through urdfdom, KDL and FCL.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "cspz/robot.h"
#include "cspz/sampler.h"
#include "default_inchworm.h"
#include "test_scale.h"

namespace cspz {
namespace {

struct V {
  double x, y;
};

// Closest distance between segments ab and cd by minimising over the two parameters (clamped
// projections, both ways round): independent of the model's vertex-based formula.
double segment_distance(V a, V b, V c, V d) {
  auto at = [](V p, V q, double t) { return V{p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)}; };
  auto project = [](V p, V a, V b) {
    const double ux = b.x - a.x, uy = b.y - a.y;
    return std::clamp(((p.x - a.x) * ux + (p.y - a.y) * uy) / (ux * ux + uy * uy), 0.0, 1.0);
  };
  double best = 1e9;
  // Crossing segments: solve a + s (b - a) = c + t (d - c).
  const double den = (b.x - a.x) * (d.y - c.y) - (b.y - a.y) * (d.x - c.x);
  if (den != 0) {
    const double s = ((c.x - a.x) * (d.y - c.y) - (c.y - a.y) * (d.x - c.x)) / den;
    const double t = ((c.x - a.x) * (b.y - a.y) - (c.y - a.y) * (b.x - a.x)) / den;
    if (s >= 0 && s <= 1 && t >= 0 && t <= 1) return 0;
  }
  for (double s : {0.0, 1.0}) {
    const V p = at(a, b, s), q = at(c, d, project(p, c, d));
    best = std::min(best, std::hypot(p.x - q.x, p.y - q.y));
  }
  for (double t : {0.0, 1.0}) {
    const V q = at(c, d, t), p = at(a, b, project(q, a, b));
    best = std::min(best, std::hypot(p.x - q.x, p.y - q.y));
  }
  return best;
}

// How far the configuration is from changing its verdict: the smallest |distance - limit| over
// every condition of doc/design.md.
double clearance(const InchwormParams& p, const std::vector<double>& q) {
  const auto pts = inchworm_joint_positions(p, q);
  const int n = p.links;
  double c = 1e9;
  for (int k = 0; k < n; ++k) {
    const V a{pts[k].x, pts[k].y}, b{pts[k + 1].x, pts[k + 1].y};
    c = std::min(c, std::abs(std::min(a.x, b.x) - p.radius));  // truss at x = 0
    // The default box, as the distance from the segment to the rectangle.
    const V corners[4] = {{0, 0.2}, {0.08, 0.2}, {0.08, 0.24}, {0, 0.24}};
    double box_d = 1e9;
    for (int e = 0; e < 4; ++e) box_d = std::min(box_d, segment_distance(a, b, corners[e], corners[(e + 1) % 4]));
    c = std::min(c, std::abs(box_d - p.radius));
    for (int j = 0; j + 1 < k; ++j) {
      c = std::min(c,
                   std::abs(segment_distance(a, b, {pts[j].x, pts[j].y}, {pts[j + 1].x, pts[j + 1].y}) - 2 * p.radius));
    }
  }
  return c;
}

void compare(int links, int64_t samples) {
  InchwormParams p;
  p.links = links;
  const auto builtin = make_inchworm(p, Scene::default_scene()).value();
  const auto urdf = make_urdf_robot(testing::urdf_inchworm_spec(links));
  ASSERT_TRUE(urdf.is_ok()) << urdf.status().to_string();
  ASSERT_EQ((*urdf)->dof(), links);
  // The default torque joint is joint 1 (its axis is horizontal).
  EXPECT_EQ(nlohmann::json::parse((*urdf)->to_json())["torque_joint"], "joint_1");

  const Grid grid = Grid::make(builtin->default_axes(samples)).value();
  ASSERT_EQ(Grid::make((*urdf)->default_axes(samples)).value(), grid);  // limits read back as -90..90
  SampleOptions o;
  o.threads = 2;
  const SampledSpace a = sample_in_memory(*builtin, grid, o).value();
  const SampledSpace b = sample_in_memory(**urdf, grid, o).value();

  auto urdf_eval = (*urdf)->make_evaluator(FieldKind::kEffort);
  auto builtin_eval = builtin->make_evaluator(FieldKind::kEffort);
  std::vector<double> q(static_cast<size_t>(links));
  int64_t mask_differs = 0;
  double worst_torque = 0;
  for (int64_t i = 0; i < grid.size(); ++i) {
    grid.angles_of(grid.voxel_of(i), q);
    double tb = 0, tu = 0;
    bool fb, fu;
    ASSERT_TRUE(builtin->evaluate(q, FieldKind::kTau1, &tb, &fb).is_ok());
    ASSERT_TRUE((*urdf)->evaluate(q, FieldKind::kTau1, &tu, &fu).is_ok());
    worst_torque = std::max(worst_torque, std::abs(tb - tu));
    if (i % 7 == 0) {  // the other fields on a subset
      double eb, eu;
      ASSERT_TRUE(builtin_eval->evaluate(q, &eb, &fb).is_ok());
      ASSERT_TRUE(urdf_eval->evaluate(q, &eu, &fu).is_ok());
      EXPECT_NEAR(eb, eu, 1e-9) << i;
    }
    if (a.forbidden[i] != b.forbidden[i]) {
      ++mask_differs;
      EXPECT_LT(clearance(p, q), 1e-6) << "voxel " << i << ": built-in " << int(a.forbidden[i]) << ", URDF "
                                       << int(b.forbidden[i]);
    }
  }
  EXPECT_LT(worst_torque, 1e-9) << links << " links";
  EXPECT_LE(mask_differs, grid.size() / 1000) << links << " links";
  EXPECT_GT(b.forbidden_fraction(), 0.0);
}

// The robot as a file stores it (JSON text) and back: the same description, the same axes, and
// bit for bit the same field and mask at every voxel of a grid (a lossy round trip of a number
// in the URDF text or the scene would move a contact boundary).
TEST(UrdfInchworm, JsonTextRoundTripRebuildsTheSameRobot) {
  const auto robot = testing::urdf_inchworm(4);
  const std::string stored = robot->to_json();
  const auto back = robot_from_json(stored);
  ASSERT_TRUE(back.is_ok()) << back.status().to_string();
  EXPECT_EQ((*back)->to_json(), stored);
  EXPECT_EQ(nlohmann::json::parse(stored)["urdf"], inchworm_urdf(InchwormParams{.links = 4}));
  const Grid grid = Grid::make(robot->default_axes(test::scaled(19, 9))).value();
  ASSERT_EQ(Grid::make((*back)->default_axes(test::scaled(19, 9))).value(), grid);
  IndexBox all;
  for (int a = 0; a < grid.rank(); ++a) all.hi[a] = grid.axis(a).samples;
  const auto n = static_cast<size_t>(grid.size());
  std::vector<float> field_a(n), field_b(n);
  std::vector<uint8_t> mask_a(n), mask_b(n);
  ASSERT_TRUE(robot->make_evaluator(FieldKind::kEffort)->evaluate_box(grid, all, field_a, mask_a).is_ok());
  ASSERT_TRUE((*back)->make_evaluator(FieldKind::kEffort)->evaluate_box(grid, all, field_b, mask_b).is_ok());
  EXPECT_EQ(std::memcmp(field_a.data(), field_b.data(), n * sizeof(float)), 0);
  EXPECT_EQ(mask_a, mask_b);
  EXPECT_GT(std::count(mask_a.begin(), mask_a.end(), uint8_t{1}), 0);
}

TEST(UrdfInchworm, ThreeLinksReproduceTheBuiltInModel) { compare(3, test::scaled(19, 10)); }
TEST(UrdfInchworm, FiveLinksReproduceTheBuiltInModel) { compare(5, test::scaled(7, 5)); }
TEST(UrdfInchworm, SixLinksReproduceTheBuiltInModel) { compare(6, test::scaled(5, 4)); }

}  // namespace
}  // namespace cspz
