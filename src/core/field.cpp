#include "cspz/field.h"

#include <cmath>

namespace cspz {

std::string voxel_to_string(const Coord& voxel, int rank) {
  std::string s = "[";
  for (int a = 0; a < rank; ++a) {
    if (a) s += ", ";
    s += std::to_string(voxel[a]);
  }
  return s + "]";
}

Status SampledSpace::validate() const {
  const auto n = static_cast<size_t>(grid.size());
  if (field.size() != n) {
    return Status::invalid_argument("field has " + std::to_string(field.size()) + " values, the grid " +
                                    std::to_string(n));
  }
  if (forbidden.size() != n) {
    return Status::invalid_argument("mask has " + std::to_string(forbidden.size()) + " entries, the grid " +
                                    std::to_string(n));
  }
  for (size_t i = 0; i < n; ++i) {
    if (forbidden[i] > 1) {
      return Status::invalid_argument("mask value " + std::to_string(forbidden[i]) + " at voxel " +
                                      voxel_to_string(grid.voxel_of(static_cast<int64_t>(i)), grid.rank()) +
                                      " is neither 0 (free) nor 1 (forbidden)");
    }
    if (!forbidden[i] && !std::isfinite(field[i])) {
      return Status::invalid_argument("field is " + std::string(std::isnan(field[i]) ? "NaN" : "infinite") +
                                      " at free voxel " +
                                      voxel_to_string(grid.voxel_of(static_cast<int64_t>(i)), grid.rank()));
    }
  }
  return Status::ok();
}

double SampledSpace::forbidden_fraction() const {
  if (forbidden.empty()) return 0.0;
  size_t count = 0;
  for (uint8_t f : forbidden) count += f != 0;
  return static_cast<double>(count) / static_cast<double>(forbidden.size());
}

double SampledSpace::max_abs_free() const {
  double m = 0.0;
  for (size_t i = 0; i < field.size(); ++i) {
    if (!forbidden[i]) m = std::max(m, static_cast<double>(std::fabs(field[i])));
  }
  return m;
}

}  // namespace cspz
