// The 3^n - 1 neighbourhood of a voxel and the joint-space metric on the grid, shared by the
// local planner, the roadmap and the grid search.
#pragma once

#include <cstdint>
#include <vector>

#include "cspz/grid.h"

namespace cspz::detail {

// One neighbour offset: -1, 0 or +1 samples on each axis, not all 0.
struct NeighbourOffset {
  Coord step{};             // the offset in samples (entries past the rank are 0)
  int64_t flat = 0;         // the offset of the flat index
  double length_rad = 0.0;  // the move's joint-space length
};

class Neighbourhood {
 public:
  explicit Neighbourhood(const Grid& grid);

  // Every offset, in lexicographic order of (step[0], ..., step[rank-1]) with -1 < 0 < +1.
  const std::vector<NeighbourOffset>& offsets() const { return offsets_; }
  // The square of each axis's sample step in radians.
  double step_rad_squared(int axis) const { return step_rad_squared_[static_cast<size_t>(axis)]; }
  int rank() const { return rank_; }

  // The squared joint-space distance in radians between two voxels. Computed from integer
  // differences, so the same pair always gives the same double.
  double distance_squared(const Coord& a, const Coord& b) const;
  // The joint-space length of the move a -> b in radians, or -1 when a and b are not
  // neighbours (0 when equal).
  double move_length(const Coord& a, const Coord& b) const;

 private:
  int rank_ = 0;
  std::vector<double> step_rad_squared_;
  std::vector<NeighbourOffset> offsets_;
};

// The cost of the move a -> b: length * (|value a| + |value b|) / 2 (cspz/planner.h).
inline double move_cost(double length_rad, float value_a, float value_b) {
  const double fa = value_a < 0 ? -static_cast<double>(value_a) : static_cast<double>(value_a);
  const double fb = value_b < 0 ? -static_cast<double>(value_b) : static_cast<double>(value_b);
  return length_rad * 0.5 * (fa + fb);
}

}  // namespace cspz::detail
