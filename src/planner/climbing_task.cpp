// The default task: the climbing step the paper describes, picked from the free space.
#include <vector>

#include "cspz/planner.h"

namespace cspz {

Result<ClimbingTask> choose_climbing_task(const SpaceView& space, const FootPosition& foot,
                                          const ClimbingScene& scene) {
  const Grid& grid = space.grid();
  const int rank = grid.rank();
  std::vector<double> q(static_cast<size_t>(rank));
  ClimbingTask task;
  bool have_start = false;
  bool have_goal = false;
  Coord voxel{};
  grid.angles_of(voxel, q);
  // Invariant: voxel is the voxel of flat index f (C order, last axis fastest), q its angles.
  for (int64_t f = 0; f < grid.size(); ++f) {
    if (f > 0) {
      const int changed = next_coord(rank, Coord{}, grid.shape(), voxel);
      for (int a = changed; a < rank; ++a) q[static_cast<size_t>(a)] = grid.axis(a).angle_deg(voxel[a]);
    }
    // The foot first: only a configuration that touches the truss and would be a better start
    // or goal needs the mask.
    const std::array<double, 2> p = foot(q);
    const bool touches = p[0] >= scene.truss_face_x && p[0] <= scene.truss_face_x + scene.contact_band;
    if (!touches) continue;
    const bool better_start = !have_start || p[1] < task.start_foot[1];
    const bool better_goal = p[1] > scene.obstacle_top_y && (!have_goal || p[1] < task.goal_foot[1]);
    if (!better_start && !better_goal) continue;
    bool free = false;
    CSPZ_RETURN_IF_ERROR(space.is_free_at(voxel, &free));
    if (!free) continue;
    if (better_start) {
      have_start = true;
      task.start = voxel;
      task.start_foot = p;
    }
    if (better_goal) {
      have_goal = true;
      task.goal = voxel;
      task.goal_foot = p;
    }
  }
  if (!have_start) return Status::invalid_argument("no free configuration puts the free foot on the truss");
  if (!have_goal) {
    return Status::invalid_argument("no free configuration puts the free foot on the truss above the obstacle");
  }
  return task;
}

}  // namespace cspz
