// The built-in inchworm model (doc/design.md) and its JSON form.
#pragma once

#include <memory>

#include <nlohmann/json.hpp>

#include "cspz/robot.h"

namespace cspz::detail {

class InchwormModel final : public RobotModel {
 public:
  // REQUIRES: params.validate() is ok.
  InchwormModel(const InchwormParams& params, const Scene& scene) : params_(params), scene_(scene) {}

  int dof() const override { return params_.links; }
  std::vector<Axis> default_axes(int64_t samples) const override;
  std::unique_ptr<ConfigEvaluator> make_evaluator(FieldKind kind) const override;
  std::string to_json() const override;

  const InchwormParams& params() const { return params_; }
  const Scene& scene() const override { return scene_; }
  const InchwormParams* inchworm_params() const override { return &params_; }
  // Links "link_1".."link_n", as inchworm_urdf names them.
  std::vector<PartPair> part_pairs() const override;

 private:
  InchwormParams params_;
  Scene scene_;
};

// Reads the "model": "inchworm" form written by InchwormModel::to_json.
Result<std::unique_ptr<RobotModel>> inchworm_from_json(const nlohmann::json& j);

}  // namespace cspz::detail
