#include "experiments/inchworm_setup.h"

#include <cmath>
#include <string>

#include "cspz/sampler.h"

namespace cspz::experiments {

Result<InchwormSetup> make_inchworm_setup(int joints, int64_t samples_per_joint) {
  if (joints < 1 || joints > kInchwormMaxLinks) {
    return Status::invalid_argument("the inchworm has 1.." + std::to_string(kInchwormMaxLinks) + " joints, not " +
                                    std::to_string(joints));
  }
  if (samples_per_joint < 2) return Status::invalid_argument("a joint needs at least 2 samples");
  InchwormSetup s;
  s.params.links = joints;
  s.scene = Scene::default_scene();
  CSPZ_ASSIGN_OR_RETURN(s.model, make_inchworm(s.params, s.scene));
  CSPZ_ASSIGN_OR_RETURN(s.grid, Grid::make(s.model->default_axes(samples_per_joint)));
  return s;
}

Result<int64_t> samples_for_step(double step_deg) {
  const InchwormParams defaults;
  const double range = defaults.joint_max_deg - defaults.joint_min_deg;
  const double intervals = range / step_deg;
  if (!(step_deg > 0) || std::abs(intervals - std::round(intervals)) > 1e-9) {
    return Status::invalid_argument("a step of " + std::to_string(step_deg) + " degrees does not divide the " +
                                    std::to_string(range) + "-degree joint range");
  }
  return static_cast<int64_t>(std::round(intervals)) + 1;
}

Result<SampledSpace> sample_setup(const InchwormSetup& setup, int threads) {
  SampleOptions options;
  options.threads = threads;
  return sample_in_memory(*setup.model, setup.grid, options);
}

FootPosition inchworm_foot(const InchwormParams& params) {
  return [params](std::span<const double> q_deg) {
    const PlanarPoint tip = inchworm_joint_positions(params, q_deg).back();
    return std::array<double, 2>{tip.x, tip.y};
  };
}

Result<ClimbingScene> climbing_scene_of(const Scene& scene) {
  if (!scene.truss_x.has_value() || scene.boxes.size() != 1) {
    return Status::invalid_argument("the climbing task needs a scene with a truss and one obstacle box");
  }
  ClimbingScene c;
  c.truss_face_x = *scene.truss_x;
  c.obstacle_top_y = scene.boxes.front().y_max;
  return c;
}

}  // namespace cspz::experiments
