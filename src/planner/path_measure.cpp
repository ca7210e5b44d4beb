#include <cmath>
#include <string>

#include "cspz/planner.h"
#include "planner/neighbourhood.h"

namespace cspz {

Result<PathMeasure> measure_path(const SpaceView& space, std::span<const Coord> voxels) {
  const Grid& grid = space.grid();
  const detail::Neighbourhood hood(grid);
  PathMeasure m;
  float previous = 0.0f;
  for (size_t i = 0; i < voxels.size(); ++i) {
    if (!grid.contains(voxels[i])) {
      return Status::invalid_argument("path voxel " + std::to_string(i) + " is outside the grid");
    }
    float value = 0.0f;
    CSPZ_RETURN_IF_ERROR(space.value_at(voxels[i], &value));
    m.summed_abs_field += std::fabs(static_cast<double>(value));
    if (i > 0) {
      const double length = hood.move_length(voxels[i - 1], voxels[i]);
      if (length < 0) {
        return Status::invalid_argument("path voxels " + std::to_string(i - 1) + " and " + std::to_string(i) +
                                        " are not neighbours");
      }
      m.cost += detail::move_cost(length, previous, value);
    }
    previous = value;
  }
  return m;
}

}  // namespace cspz
