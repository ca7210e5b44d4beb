// The picture of a planned motion: the configurations of a `cspz plan --json` result drawn as
// poses of the default inchworm (doc/design.md, as many links as the path has joints) in the
// default scene. Writes motion_poses.csv (pose_table.h) and motion_scene.json into a folder, then
// runs experiments/motion_report.py, which draws motion.png and writes report.md there.
#pragma once

#include <string>

#include "cspz/status.h"

namespace cspz::experiments {

// `plan_json_text` is the output of `cspz plan --json` (keys "path", "cost", ...). An error when
// it is not such an object or its path is empty or has configurations of differing lengths.
Status write_motion_figure(const std::string& plan_json_text, const std::string& dir, bool plots);

}  // namespace cspz::experiments
