#include "planner/endpoints.h"

namespace cspz::detail {

Status check_endpoint(const SpaceView& space, const Coord& voxel, const std::string& role) {
  const Grid& grid = space.grid();
  if (!grid.contains(voxel)) {
    return Status::invalid_argument(role + " voxel " + voxel_to_string(voxel, grid.rank()) + " is outside the grid");
  }
  bool free = false;
  CSPZ_RETURN_IF_ERROR(space.is_free_at(voxel, &free));
  if (!free) {
    return Status::invalid_argument(role + " voxel " + voxel_to_string(voxel, grid.rank()) + " is forbidden");
  }
  return Status::ok();
}

}  // namespace cspz::detail
