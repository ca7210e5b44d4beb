// The voxel cells a straight joint-space segment passes through. A voxel's cell is the set of
// configurations whose nearest sample it is (Grid::nearest_voxel): a box half a step either side
// of the sample on every axis.
#pragma once

#include <cmath>
#include <span>

#include "cspz/grid.h"

namespace cspz::detail {

// Calls visit(cell, t) for every cell the segment from `a_deg` to `b_deg` meets, in order, where
// t in [0, 1] is where the segment enters it. Where the segment crosses several cell faces at
// once it steps one axis at a time (lowest axis first), visiting cells that it only touches at
// an edge: conservative. Stops early, returning false, when visit returns false.
// REQUIRES: both points inside the grid (Axis::contains), rank() angles each.
template <typename Visit>
bool for_each_segment_cell(const Grid& grid, std::span<const double> a_deg, std::span<const double> b_deg,
                           Visit&& visit) {
  const int rank = grid.rank();
  Coord cell{};
  Coord end{};
  double next_t[kMaxRank];  // where the segment leaves the current cell along each axis
  double dt[kMaxRank];      // the t between two faces along each axis
  int direction[kMaxRank];
  for (int k = 0; k < rank; ++k) {
    const Axis& ax = grid.axis(k);
    cell[k] = ax.nearest_index(a_deg[k]);
    end[k] = ax.nearest_index(b_deg[k]);
    const double step = ax.step_deg();
    const double u0 = step > 0 ? (a_deg[k] - ax.min_deg) / step : 0.0;
    const double du = step > 0 ? (b_deg[k] - a_deg[k]) / step : 0.0;
    direction[k] = du > 0 ? 1 : (du < 0 ? -1 : 0);
    if (direction[k] == 0) {
      next_t[k] = INFINITY;
      dt[k] = INFINITY;
    } else {
      next_t[k] = (static_cast<double>(cell[k]) + 0.5 * direction[k] - u0) / du;
      dt[k] = 1.0 / std::fabs(du);
    }
  }
  double t = 0.0;
  for (;;) {
    if (!visit(static_cast<const Coord&>(cell), t)) return false;
    int axis = -1;
    for (int k = 0; k < rank; ++k) {
      if (direction[k] != 0 && (axis < 0 || next_t[k] < next_t[axis])) axis = k;
    }
    if (axis < 0 || next_t[axis] > 1.0) break;
    const int64_t moved = cell[axis] + direction[axis];
    if (moved < 0 || moved >= grid.shape()[axis]) break;  // rounding at the grid's edge
    t = next_t[axis];
    cell[axis] = moved;
    next_t[axis] += dt[axis];
  }
  // Rounding can leave the walk one cell short of the end point's cell: visit that too.
  if (cell != end && !visit(static_cast<const Coord&>(end), 1.0)) return false;
  return true;
}

}  // namespace cspz::detail
