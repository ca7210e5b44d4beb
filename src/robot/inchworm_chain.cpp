#include "robot/inchworm_chain.h"

#include <algorithm>
#include <cmath>

namespace cspz::detail {

InchwormChain::InchwormChain(const InchwormParams& params, const Scene& scene)
    : n_(params.links),
      length_(params.link_length),
      radius_(params.radius),
      gravity_(params.gravity),
      has_truss_(scene.truss_x.has_value()),
      truss_limit_(scene.truss_x.value_or(0.0) + params.radius),
      self_limit2_(4 * params.radius * params.radius),
      near_mid2_((params.link_length + 2 * params.radius) * (params.link_length + 2 * params.radius)),
      link_mass_(params.link_mass) {
  for (const SceneBox& b : scene.boxes) boxes_.push_back({b.x_min, b.x_max, b.y_min, b.y_max});
  for (int k = 0; k < n_; ++k) end_mass_[k] = k + 1 < n_ ? params.servo_mass : params.foot_mass;
  mass_after_[n_] = 0;
  for (int k = n_ - 1; k >= 0; --k) mass_after_[k] = mass_after_[k + 1] + link_mass_ + end_mass_[k];
  p_[0] = {params.joint1_x, 0.0};
  moment_[0] = 0;
}

void InchwormChain::place(int k, double c, double s) {
  const Vec2 prev = k == 0 ? Vec2{1.0, 0.0} : d_[k - 1];
  const Vec2 d{c * prev.x - s * prev.y, s * prev.x + c * prev.y};
  const Vec2 a = p_[k];
  d_[k] = d;
  p_[k + 1] = {a.x + length_ * d.x, a.y + length_ * d.y};
  mid_[k] = {a.x + 0.5 * length_ * d.x, a.y + 0.5 * length_ * d.y};
  moment_[k + 1] = moment_[k] + link_mass_ * mid_[k].x + end_mass_[k] * p_[k + 1].x;
}

bool InchwormChain::touches_link(int k, int j) const {
  const double dx = mid_[k].x - mid_[j].x, dy = mid_[k].y - mid_[j].y;
  if (dx * dx + dy * dy >= near_mid2_) return false;
  return segment_segment_dist2(p_[k], p_[k + 1], p_[j], p_[j + 1]) < self_limit2_;
}

bool InchwormChain::link_collides(int k) const {
  if (touches_truss(k)) return true;
  for (int b = 0; b < boxes(); ++b) {
    if (touches_box(k, b)) return true;
  }
  for (int j = 0; j + 1 < k; ++j) {
    if (touches_link(k, j)) return true;
  }
  return false;
}

double InchwormChain::torque(int i) const { return gravity_ * ((moment_[n_] - moment_[i]) - mass_after_[i] * p_[i].x); }

double InchwormChain::value(FieldKind kind) const {
  switch (kind) {
    case FieldKind::kTau1:
      return torque(0);
    case FieldKind::kMaxTorque: {
      double m = 0;
      for (int i = 0; i < n_; ++i) m = std::max(m, std::abs(torque(i)));
      return m;
    }
    case FieldKind::kEffort: {
      double e = 0;
      for (int i = 0; i < n_; ++i) e += torque(i) * torque(i);
      return e;
    }
  }
  return 0;
}

}  // namespace cspz::detail
