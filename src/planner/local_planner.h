// The paper's greedy local planner: from the current voxel, step to the free neighbour closest
// in joint space to the target; give up ("not connected") when no free neighbour is closer than
// the current voxel.
#pragma once

#include <vector>

#include "cspz/space.h"
#include "cspz/status.h"
#include "planner/neighbourhood.h"

namespace cspz::detail {

struct LocalPlanOutcome {
  bool connected = false;
  double cost = 0.0;  // the moves' costs summed (cspz/planner.h), when connected
  int64_t moves = 0;  // moves made (up to where it stopped when not connected)
};

class GreedyLocalPlanner {
 public:
  // REQUIRES: `hood` was built for `grid`; both outlive the planner.
  GreedyLocalPlanner(const Grid& grid, const Neighbourhood& hood) : grid_(grid), hood_(hood) {}

  // Plans from `from` to `to`. Among free neighbours inside the grid the one with the smallest
  // distance to `to` wins, ties going to the earlier offset in Neighbourhood order; it is taken
  // only when strictly closer than the current voxel, so the walk ends (the distance falls at
  // every move). `path`, when not null, receives the voxels visited, `from` first.
  // Allocates nothing when `path` is null or already has the capacity.
  // REQUIRES: from and to inside the grid.
  Status plan(const SpaceView& space, const Coord& from, const Coord& to, LocalPlanOutcome* outcome,
              std::vector<Coord>* path) const;

 private:
  const Grid& grid_;
  const Neighbourhood& hood_;
};

}  // namespace cspz::detail
