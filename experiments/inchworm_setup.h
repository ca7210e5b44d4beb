// The default inchworm (doc/design.md) with n joints on a grid of a given resolution, sampled in
// memory, and what the climbing task needs of it (its foot's position and the scene's facts).
#pragma once

#include <cstdint>
#include <memory>

#include "cspz/field.h"
#include "cspz/planner.h"
#include "cspz/robot.h"
#include "cspz/scene.h"
#include "cspz/status.h"

namespace cspz::experiments {

struct InchwormSetup {
  InchwormParams params;
  Scene scene;
  std::unique_ptr<RobotModel> model;
  Grid grid;
};

// The default inchworm with `joints` links in the default scene, each joint over its default
// range in `samples_per_joint` samples. REQUIRES (checked): 1 <= joints <= kInchwormMaxLinks,
// samples_per_joint >= 2.
Result<InchwormSetup> make_inchworm_setup(int joints, int64_t samples_per_joint);

// The samples per joint that make steps of `step_deg` over the default 180-degree range; an
// error when the step does not divide the range (both ends must be samples).
Result<int64_t> samples_for_step(double step_deg);

// The setup's space sampled in memory on `threads` threads (0: one per core).
Result<SampledSpace> sample_setup(const InchwormSetup& setup, int threads);

// The free foot's position (the tip, the last joint position) for the climbing task.
FootPosition inchworm_foot(const InchwormParams& params);
// The truss face and obstacle top of the scene. REQUIRES (checked): a truss and one box.
Result<ClimbingScene> climbing_scene_of(const Scene& scene);

}  // namespace cspz::experiments
