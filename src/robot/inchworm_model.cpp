#include "robot/inchworm_model.h"

#include <cmath>
#include <string>

#include "container/json_fields.h"
#include "robot/box_walk.h"
#include "robot/inchworm_chain.h"
#include "robot/sample_table.h"
#include "robot/scene_json.h"

namespace cspz {

Status InchwormParams::validate() const {
  if (links < 1 || links > kInchwormMaxLinks) {
    return Status::invalid_argument("inchworm needs 1.." + std::to_string(kInchwormMaxLinks) + " links, not " +
                                    std::to_string(links));
  }
  const double positive[] = {link_length, radius, gravity};
  for (double v : positive) {
    if (!std::isfinite(v) || v <= 0)
      return Status::invalid_argument("inchworm lengths, radius and gravity must be positive");
  }
  const double masses[] = {link_mass, servo_mass, foot_mass};
  for (double v : masses) {
    if (!std::isfinite(v) || v < 0) return Status::invalid_argument("inchworm masses must be finite and not negative");
  }
  if (!std::isfinite(joint1_x)) return Status::invalid_argument("inchworm joint1_x must be finite");
  if (!std::isfinite(joint_min_deg) || !std::isfinite(joint_max_deg) || !(joint_min_deg < joint_max_deg)) {
    return Status::invalid_argument("inchworm joint range needs finite joint_min_deg < joint_max_deg");
  }
  return Status::ok();
}

namespace detail {
namespace {

class InchwormEvaluator final : public ConfigEvaluator {
 public:
  InchwormEvaluator(const InchwormParams& params, const Scene& scene, FieldKind kind)
      : chain_(params, scene), kind_(kind), has_truss_(scene.truss_x.has_value()) {}

  Status evaluate(std::span<const double> q_deg, double* value, bool* forbidden) override {
    bool f = false;
    for (int k = 0; k < chain_.links(); ++k) {
      const double q = radians(q_deg[k]);
      chain_.place(k, std::cos(q), std::sin(q));
      f = f || chain_.link_collides(k);
    }
    *value = chain_.value(kind_);
    *forbidden = f;
    return Status::ok();
  }

  Status evaluate_box(const Grid& grid, const IndexBox& box, std::span<float> field,
                      std::span<uint8_t> forbidden) override {
    bind_grid(grid);
    walk_box(grid.rank(), box, *this, field.data(), forbidden.data());
    return Status::ok();
  }

  void bind_grid(const Grid& grid) override {
    // cos/sin of every sample of every axis, computed as evaluate() computes them.
    turns_.build(grid, [](double q) { return Vec2{std::cos(q), std::sin(q)}; });
  }

  bool forbidden_voxel(const Coord& voxel) override { return walk_voxel_forbidden(chain_.links(), voxel, *this); }

  // In InchwormModel::part_pairs' order.
  Status contacts(std::span<const double> q_deg, std::span<uint8_t> touching) override {
    const int n = chain_.links();
    for (int k = 0; k < n; ++k) {
      const double q = radians(q_deg[k]);
      chain_.place(k, std::cos(q), std::sin(q));
    }
    size_t p = 0;
    for (int j = 0; j < n; ++j) {
      for (int k = j + 1; k < n; ++k) touching[p++] = chain_.touches_link(k, j) ? 1 : 0;
    }
    for (int k = 0; k < n; ++k) {
      if (has_truss_) touching[p++] = chain_.touches_truss(k) ? 1 : 0;
      for (int b = 0; b < chain_.boxes(); ++b) touching[p++] = chain_.touches_box(k, b) ? 1 : 0;
    }
    return Status::ok();
  }

  // The BoxWalk walker.
  bool place(int joint, int64_t sample, bool prefix_forbidden) {
    const Vec2& turn = turns_.at(joint, sample);
    chain_.place(joint, turn.x, turn.y);
    return prefix_forbidden || chain_.link_collides(joint);
  }
  float leaf_value() const { return static_cast<float>(chain_.value(kind_)); }

 private:
  InchwormChain chain_;
  FieldKind kind_;
  bool has_truss_;
  SampleTable<Vec2> turns_;
};

}  // namespace

std::vector<Axis> InchwormModel::default_axes(int64_t samples) const {
  return std::vector<Axis>(static_cast<size_t>(params_.links),
                           Axis{params_.joint_min_deg, params_.joint_max_deg, samples});
}

std::vector<PartPair> InchwormModel::part_pairs() const {
  auto link = [](int k) { return "link_" + std::to_string(k + 1); };
  std::vector<PartPair> pairs;
  for (int j = 0; j < params_.links; ++j) {
    for (int k = j + 1; k < params_.links; ++k) pairs.push_back({link(j), link(k), false, k == j + 1, k > j + 1});
  }
  for (int k = 0; k < params_.links; ++k) {
    if (scene_.truss_x) pairs.push_back({link(k), "truss", true, false, true});
    for (size_t b = 0; b < scene_.boxes.size(); ++b)
      pairs.push_back({link(k), "box " + std::to_string(b), true, false, true});
  }
  return pairs;
}

std::unique_ptr<ConfigEvaluator> InchwormModel::make_evaluator(FieldKind kind) const {
  return std::make_unique<InchwormEvaluator>(params_, scene_, kind);
}

std::string InchwormModel::to_json() const {
  return nlohmann::json{{"model", "inchworm"},
                        {"links", params_.links},
                        {"link_length", params_.link_length},
                        {"radius", params_.radius},
                        {"joint1_x", params_.joint1_x},
                        {"link_mass", params_.link_mass},
                        {"servo_mass", params_.servo_mass},
                        {"foot_mass", params_.foot_mass},
                        {"gravity", params_.gravity},
                        {"joint_min_deg", params_.joint_min_deg},
                        {"joint_max_deg", params_.joint_max_deg},
                        {"scene", scene_to_json(scene_)}}
      .dump();
}

Result<std::unique_ptr<RobotModel>> inchworm_from_json(const nlohmann::json& j) {
  JsonFields f = JsonFields::document(j, "inchworm model");
  InchwormParams p;
  f.optional_int("links", &p.links);
  f.optional_number("link_length", &p.link_length);
  f.optional_number("radius", &p.radius);
  f.optional_number("joint1_x", &p.joint1_x);
  f.optional_number("link_mass", &p.link_mass);
  f.optional_number("servo_mass", &p.servo_mass);
  f.optional_number("foot_mass", &p.foot_mass);
  f.optional_number("gravity", &p.gravity);
  f.optional_number("joint_min_deg", &p.joint_min_deg);
  f.optional_number("joint_max_deg", &p.joint_max_deg);
  f.ignore("model");
  Scene scene = Scene::default_scene();
  if (const nlohmann::json* sc = f.optional_member("scene")) {
    CSPZ_ASSIGN_OR_RETURN(scene, scene_from_json(*sc));
  }
  CSPZ_RETURN_IF_ERROR(f.finish());
  return make_inchworm(p, scene);
}

}  // namespace detail

Result<std::unique_ptr<RobotModel>> make_inchworm(const InchwormParams& params, const Scene& scene) {
  CSPZ_RETURN_IF_ERROR(params.validate());
  install_robot_models();
  return std::unique_ptr<RobotModel>(std::make_unique<detail::InchwormModel>(params, scene));
}

std::vector<PlanarPoint> inchworm_joint_positions(const InchwormParams& params, std::span<const double> q_deg) {
  detail::InchwormChain chain(params, Scene{});
  std::vector<PlanarPoint> points{{chain.joint(0).x, chain.joint(0).y}};
  for (int k = 0; k < params.links; ++k) {
    const double q = detail::radians(q_deg[k]);
    chain.place(k, std::cos(q), std::sin(q));
    points.push_back({chain.joint(k + 1).x, chain.joint(k + 1).y});
  }
  return points;
}

}  // namespace cspz
