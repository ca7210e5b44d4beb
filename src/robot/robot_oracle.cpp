// The robot models' ForbiddenOracle: the analytic mask scheme's answers, from the same
// ConfigEvaluator the sampler runs, so that a decoded block equals the sampled mask.
//
// A voxel asked alone goes to an evaluator bound to the grid, taken from a pool: one per thread
// asking at the same time, the first made with the oracle and the others on first use, each
// kept, so that a query builds no evaluator and allocates nothing.
#include <algorithm>
#include <atomic>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "cspz/forbidden_oracle.h"
#include "cspz/robot.h"

namespace cspz {

namespace {

// The evaluators of the per-voxel answers. A slot is free when its flag is clear; a thread
// that finds every slot taken evaluates on an evaluator of its own, made for that call.
class EvaluatorPool {
 public:
  // The first slot's evaluator is made here, so that a reader's first query evaluates at once.
  EvaluatorPool(const RobotModel& robot, const Grid& grid)
      : robot_(robot), grid_(grid), slots_(std::clamp<size_t>(std::thread::hardware_concurrency(), 2, 64)) {
    slots_.front().evaluator = bound_evaluator();
  }

  bool forbidden_voxel(const Coord& voxel) const {
    for (Slot& slot : slots_) {
      if (slot.busy.test_and_set(std::memory_order_acquire)) continue;
      if (slot.evaluator == nullptr) slot.evaluator = bound_evaluator();
      const bool forbidden = slot.evaluator->forbidden_voxel(voxel);
      slot.busy.clear(std::memory_order_release);
      return forbidden;
    }
    return bound_evaluator()->forbidden_voxel(voxel);
  }

 private:
  struct Slot {
    std::atomic_flag busy;
    std::unique_ptr<ConfigEvaluator> evaluator;  // written by the thread that holds `busy`
  };

  std::unique_ptr<ConfigEvaluator> bound_evaluator() const {
    // The weight kind does not change the collision check; tau1 is the cheapest.
    std::unique_ptr<ConfigEvaluator> e = robot_.make_evaluator(FieldKind::kTau1);
    e->bind_grid(grid_);
    return e;
  }

  const RobotModel& robot_;
  const Grid& grid_;
  mutable std::vector<Slot> slots_;
};

class RobotOracle final : public ForbiddenOracle {
 public:
  RobotOracle(std::unique_ptr<RobotModel> robot, Grid grid)
      : robot_(std::move(robot)), grid_(std::move(grid)), pool_(*robot_, grid_) {}

  Status forbidden_box(const IndexBox& box, std::span<uint8_t> out) const override {
    const auto n = static_cast<size_t>(box.voxels(grid_.rank()));
    if (out.size() < n) return Status::invalid_argument("forbidden_box: the output holds fewer voxels than the box");
    std::vector<float> field(n);
    auto evaluator = robot_->make_evaluator(FieldKind::kTau1);
    return evaluator->evaluate_box(grid_, box, field, out.first(n));
  }

  bool forbidden_voxel(const Coord& voxel) const override { return pool_.forbidden_voxel(voxel); }

 private:
  std::unique_ptr<RobotModel> robot_;
  Grid grid_;
  EvaluatorPool pool_;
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
