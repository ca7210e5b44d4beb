// The check every planner makes of its start and goal.
#pragma once

#include <string>

#include "cspz/space.h"
#include "cspz/status.h"

namespace cspz::detail {

// Ok when `voxel` lies inside the space's grid and is free; otherwise an invalid-argument error
// naming the role ("start", "goal") and the voxel.
Status check_endpoint(const SpaceView& space, const Coord& voxel, const std::string& role);

}  // namespace cspz::detail
