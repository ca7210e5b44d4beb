// The inchworm's forbidden mask against a brute-force geometric check: forward kinematics from
// absolute angles, each link's axis cut into dense points, distances between points only.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "cspz/robot.h"
#include "test_scale.h"

namespace cspz {
namespace {

constexpr int kPointsPerLink = 33;

enum class Verdict { kFree, kForbidden, kTooClose };

struct P {
  double x, y;
};

// Classifies a configuration by point sampling. With spacing h along each axis, the sampled
// distance d_s of two links satisfies d <= d_s <= d + h, so d_s < limit proves a collision,
// d_s >= limit + h proves freedom, and anything between is too close to call.
Verdict brute_force(const InchwormParams& p, const Scene& scene, const std::vector<double>& q) {
  const int n = p.links;
  std::vector<std::vector<P>> pts(n);
  double x = p.joint1_x, y = 0, theta = 0;
  for (int k = 0; k < n; ++k) {
    theta += q[k] * std::numbers::pi / 180.0;
    const double ux = std::cos(theta), uy = std::sin(theta);
    for (int i = 0; i < kPointsPerLink; ++i) {
      const double t = p.link_length * i / (kPointsPerLink - 1);
      pts[k].push_back({x + t * ux, y + t * uy});
    }
    x += p.link_length * ux;
    y += p.link_length * uy;
  }
  const double h = p.link_length / (kPointsPerLink - 1);
  bool unsure = false;
  auto judge = [&](double sampled, double limit) {
    if (sampled < limit) return true;
    if (sampled < limit + h) unsure = true;
    return false;
  };
  for (int a = 0; a < n; ++a) {
    double min_x = 1e9, box_d = 1e9;
    for (const P& s : pts[a]) {
      min_x = std::min(min_x, s.x);
      for (const SceneBox& b : scene.boxes) {
        const double dx = std::max({b.x_min - s.x, 0.0, s.x - b.x_max});
        const double dy = std::max({b.y_min - s.y, 0.0, s.y - b.y_max});
        box_d = std::min(box_d, std::hypot(dx, dy));
      }
    }
    if (scene.truss_x && min_x - p.radius < *scene.truss_x) return Verdict::kForbidden;  // endpoints are exact
    if (judge(box_d, p.radius)) return Verdict::kForbidden;
    for (int b = a + 2; b < n; ++b) {
      double d = 1e9;
      for (const P& s : pts[a])
        for (const P& t : pts[b]) d = std::min(d, std::hypot(s.x - t.x, s.y - t.y));
      if (judge(d, 2 * p.radius)) return Verdict::kForbidden;
    }
  }
  return unsure ? Verdict::kTooClose : Verdict::kFree;
}

void check_against_brute_force(const InchwormParams& p, const Scene& scene, int trials, uint64_t seed) {
  const auto model = make_inchworm(p, scene).value();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> angle(p.joint_min_deg, p.joint_max_deg);
  int forbidden = 0, free = 0, unsure = 0;
  for (int t = 0; t < trials; ++t) {
    std::vector<double> q(p.links);
    for (double& a : q) a = angle(rng);
    const Verdict v = brute_force(p, scene, q);
    if (v == Verdict::kTooClose) {
      ++unsure;
      continue;
    }
    const bool expected = v == Verdict::kForbidden;
    ASSERT_EQ(model->is_forbidden(q), expected) << p.links << " links, trial " << t;
    (expected ? forbidden : free)++;
  }
  // The check means something only when both verdicts occur and few cases are undecided.
  EXPECT_GT(forbidden, trials / 20) << p.links << " links";
  EXPECT_GT(free, trials / 20) << p.links << " links";
  EXPECT_LT(unsure, trials / 10) << p.links << " links";
}

TEST(InchwormCollision, MatchesBruteForceOnRandomConfigurations) {
  for (int links = 3; links <= 7; ++links) {
    InchwormParams p;
    p.links = links;
    check_against_brute_force(p, Scene::default_scene(), test::scaled(3000, 600), 100 + links);
  }
}

TEST(InchwormCollision, MatchesBruteForceInAnotherScene) {
  InchwormParams p;
  p.links = 5;
  p.radius = 0.02;
  Scene s;
  s.truss_x = 0.03;
  s.boxes = {{0.15, 0.25, 0.05, 0.12}, {0.3, 0.32, -0.3, 0.0}};
  check_against_brute_force(p, s, test::scaled(3000, 600), 42);
}

TEST(InchwormCollision, EachConditionAlone) {
  InchwormParams p;
  p.links = 4;
  Scene truss_only;
  truss_only.truss_x = 0.0;
  const auto m = make_inchworm(p, truss_only).value();
  // Straight down then back towards the truss: joint 3 at x = 0.1 - 0.1 = 0.0.
  EXPECT_TRUE(m->is_forbidden(std::vector<double>{-90, -90, 0, 0}));
  EXPECT_FALSE(m->is_forbidden(std::vector<double>{0, 0, 0, 0}));
  // Folding back onto itself: link 3 comes back over link 1 (90 + 90 turns it to -x).
  EXPECT_TRUE(m->is_forbidden(std::vector<double>{0, 90, 90, 0}));
  Scene box_only;
  box_only.boxes.push_back({0.0, 0.08, 0.20, 0.24});
  const auto b = make_inchworm(p, box_only).value();
  // Straight up from joint 1 at x = 0.1: the capsule's edge at x = 0.085 misses the box.
  EXPECT_FALSE(b->is_forbidden(std::vector<double>{90, 0, 0, 0}));
  // Up two links, then left towards the box at y = 0.2 (joint 3 at (0.1, 0.2)).
  EXPECT_TRUE(b->is_forbidden(std::vector<double>{90, 0, 90, 0}));
}

}  // namespace
}  // namespace cspz
