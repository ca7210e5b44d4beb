// The robot models' ForbiddenOracle: the analytic mask scheme's answers, from the same
// ConfigEvaluator::evaluate_box the sampler runs, so that a decoded block equals the sampled mask.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cspz/forbidden_oracle.h"
#include "cspz/robot.h"

namespace cspz {

namespace {

class RobotOracle final : public ForbiddenOracle {
 public:
  RobotOracle(std::unique_ptr<RobotModel> robot, Grid grid) : robot_(std::move(robot)), grid_(std::move(grid)) {}

  Status forbidden_box(const IndexBox& box, std::span<uint8_t> out) const override {
    const auto n = static_cast<size_t>(box.voxels(grid_.rank()));
    if (out.size() < n) return Status::invalid_argument("forbidden_box: the output holds fewer voxels than the box");
    std::vector<float> field(n);
    // The weight kind does not change the collision check; tau1 is the cheapest.
    auto evaluator = robot_->make_evaluator(FieldKind::kTau1);
    return evaluator->evaluate_box(grid_, box, field, out.first(n));
  }

 private:
  std::unique_ptr<RobotModel> robot_;
  Grid grid_;
};

Result<std::unique_ptr<ForbiddenOracle>> make_robot_oracle(const Grid& grid, std::string_view robot_json) {
  if (robot_json.empty()) return Status::invalid_argument("the space carries no robot model");
  if (nlohmann::json::parse(robot_json, nullptr, /*allow_exceptions=*/false).is_discarded()) {
    return Status::corruption("the robot description is not JSON");
  }
  CSPZ_ASSIGN_OR_RETURN(std::unique_ptr<RobotModel> robot, robot_from_json(robot_json));
  if (robot->dof() != grid.rank()) {
    return Status::invalid_argument("the robot has " + std::to_string(robot->dof()) + " joints but the grid " +
                                    std::to_string(grid.rank()) + " axes");
  }
  return std::unique_ptr<ForbiddenOracle>(std::make_unique<RobotOracle>(std::move(robot), grid));
}

}  // namespace

void install_robot_models() { set_forbidden_oracle_factory(&make_robot_oracle); }

}  // namespace cspz
