// The default climbing task of the built-in inchworm: the model's kinematics and scene, read
// from the robot JSON that travels with a sampled space.
#include <algorithm>
#include <array>
#include <cmath>
#include <nlohmann/json.hpp>

#include "cspz/planner.h"
#include "cspz/robot.h"
#include "robot/inchworm_chain.h"
#include "robot/sample_table.h"

namespace cspz {

Result<ClimbingTask> default_climbing_task(const SpaceView& space, const std::string& robot_json) {
  if (robot_json.empty()) return Status::invalid_argument("the space names no robot, so there is no default task");
  if (nlohmann::json::parse(robot_json, nullptr, false).is_discarded()) {
    return Status::invalid_argument("the space's robot description is not JSON");
  }
  CSPZ_ASSIGN_OR_RETURN(const std::unique_ptr<RobotModel> model, robot_from_json(robot_json));
  const InchwormParams* inchworm = model->inchworm_params();
  if (inchworm == nullptr) return Status::invalid_argument("the default task is the inchworm's climbing step");
  const InchwormParams& params = *inchworm;
  const Scene& scene = model->scene();
  if (params.links != space.grid().rank()) {
    return Status::invalid_argument("the robot has " + std::to_string(params.links) + " joints, the space " +
                                    std::to_string(space.grid().rank()));
  }
  if (!scene.truss_x || scene.boxes.empty()) {
    return Status::invalid_argument("the default task needs a truss and an obstacle box in the scene");
  }
  ClimbingScene climbing;
  climbing.truss_face_x = *scene.truss_x;
  climbing.contact_band = 2.0 * params.radius;
  climbing.obstacle_top_y = scene.boxes.front().y_max;
  for (const SceneBox& b : scene.boxes) climbing.obstacle_top_y = std::max(climbing.obstacle_top_y, b.y_max);

  // The chain is placed link by link without allocating (inchworm_joint_positions allocates).
  // The task's scan asks configurations in C order, so that most differ from the previous one
  // in the last angle alone: the links of the unchanged leading angles stay placed (a link's
  // placement depends on its own angle and the links before it only).
  // The cosine and sine of every sample angle are computed once: the scan asks only those.
  detail::InchwormChain chain(params, Scene{});
  const Grid& grid = space.grid();
  detail::SampleTable<detail::Vec2> turns;
  turns.build(grid, [](double q) { return detail::Vec2{std::cos(q), std::sin(q)}; });
  auto place = [&](int k, double q_deg) {
    const Axis& axis = grid.axis(k);
    const int64_t i = std::llround((q_deg - axis.min_deg) / axis.step_deg());
    if (i >= 0 && i < axis.samples && axis.angle_deg(i) == q_deg) {
      const detail::Vec2& turn = turns.at(k, i);
      chain.place(k, turn.x, turn.y);
    } else {
      const double q = detail::radians(q_deg);
      chain.place(k, std::cos(q), std::sin(q));
    }
  };
  std::array<double, kMaxRank> placed_deg{};
  int placed = 0;  // links 0..placed-1 are placed at placed_deg
  const FootPosition foot = [&](std::span<const double> q_deg) {
    int k = 0;
    while (k < placed && q_deg[static_cast<size_t>(k)] == placed_deg[static_cast<size_t>(k)]) ++k;
    for (; k < chain.links(); ++k) {
      place(k, q_deg[static_cast<size_t>(k)]);
      placed_deg[static_cast<size_t>(k)] = q_deg[static_cast<size_t>(k)];
    }
    placed = chain.links();
    const auto tip = chain.joint(chain.links());
    return std::array<double, 2>{tip.x, tip.y};
  };
  return choose_climbing_task(space, foot, climbing);
}

}  // namespace cspz
