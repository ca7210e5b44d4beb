#include "rawio/space_check.h"

#include <cmath>

#include "cspz/field.h"

namespace cspz::detail {

Status check_box_values(const std::string& source, const Grid& grid, const IndexBox& box, std::span<const float> field,
                        std::span<const uint8_t> forbidden) {
  const int rank = grid.rank();
  Coord c = box.lo;
  for (size_t k = 0; k < field.size(); ++k) {
    const bool bad_mask = forbidden[k] > 1;
    if (bad_mask || (!forbidden[k] && !std::isfinite(field[k]))) {
      const std::string where = " at voxel " + voxel_to_string(c, rank);
      if (bad_mask) {
        return Status::invalid_argument(source + ": mask value " + std::to_string(forbidden[k]) + where +
                                        " is neither 0 (free) nor 1 (forbidden)");
      }
      return Status::invalid_argument(source + ": field is " + (std::isnan(field[k]) ? "NaN" : "infinite") + where +
                                      ", which the mask calls free");
    }
    next_coord(rank, box.lo, box.hi, c);
  }
  return Status::ok();
}

Status check_box_arrays(const Grid& grid, const IndexBox& box, size_t field_size, size_t forbidden_size) {
  for (int a = 0; a < grid.rank(); ++a) {
    if (box.lo[a] < 0 || box.hi[a] > grid.shape()[a] || box.lo[a] >= box.hi[a]) {
      return Status::invalid_argument("box [" + std::to_string(box.lo[a]) + ", " + std::to_string(box.hi[a]) +
                                      ") on axis " + std::to_string(a + 1) + " is empty or outside the grid");
    }
  }
  const auto n = static_cast<size_t>(box.voxels(grid.rank()));
  if (field_size != n || forbidden_size != n) {
    return Status::invalid_argument("box of " + std::to_string(n) + " voxels given arrays of " +
                                    std::to_string(field_size) + " and " + std::to_string(forbidden_size));
  }
  return Status::ok();
}

std::vector<Axis> default_axes(const std::vector<int64_t>& shape) {
  std::vector<Axis> axes;
  for (const int64_t n : shape) axes.push_back(n == 1 ? Axis{0, 0, 1} : Axis{-90, 90, n});
  return axes;
}

}  // namespace cspz::detail
