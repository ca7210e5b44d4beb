#include "planner/local_planner.h"

namespace cspz::detail {

Status GreedyLocalPlanner::plan(const SpaceView& space, const Coord& from, const Coord& to, LocalPlanOutcome* outcome,
                                std::vector<Coord>* path) const {
  const int rank = grid_.rank();
  const Coord& shape = grid_.shape();
  *outcome = LocalPlanOutcome{};
  if (path != nullptr) {
    path->clear();
    path->push_back(from);
  }
  Coord current = from;
  float current_value = 0.0f;
  CSPZ_RETURN_IF_ERROR(space.value_at(current, &current_value));
  double current_distance = hood_.distance_squared(current, to);
  double w[kMaxRank];  // squared sample steps, in a local array for the inner loop
  for (int a = 0; a < rank; ++a) w[a] = hood_.step_rad_squared(a);

  while (current_distance > 0.0) {
    int64_t e[kMaxRank];  // current - to, per axis
    for (int a = 0; a < rank; ++a) e[a] = current[a] - to[a];
    // Invariant: best is the first offset, in Neighbourhood order, with the smallest distance
    // among the free in-grid neighbours seen so far that are closer than the current voxel.
    const NeighbourOffset* best = nullptr;
    double best_distance = current_distance;
    for (const NeighbourOffset& o : hood_.offsets()) {
      double d = 0.0;
      for (int a = 0; a < rank; ++a) {
        const int64_t k = e[a] + o.step[a];
        d += w[a] * static_cast<double>(k * k);
      }
      if (!(d < best_distance)) continue;
      bool inside = true;
      for (int a = 0; a < rank && inside; ++a) {
        const int64_t c = current[a] + o.step[a];
        inside = c >= 0 && c < shape[a];
      }
      if (!inside) continue;
      Coord next = current;
      for (int a = 0; a < rank; ++a) next[a] += o.step[a];
      bool free = false;
      CSPZ_RETURN_IF_ERROR(space.is_free_at(next, &free));
      if (!free) continue;
      best = &o;
      best_distance = d;
    }
    if (best == nullptr) return Status::ok();  // not connected
    for (int a = 0; a < rank; ++a) current[a] += best->step[a];
    float next_value = 0.0f;
    CSPZ_RETURN_IF_ERROR(space.value_at(current, &next_value));
    outcome->cost += move_cost(best->length_rad, current_value, next_value);
    ++outcome->moves;
    current_value = next_value;
    current_distance = best_distance;
    if (path != nullptr) path->push_back(current);
  }
  outcome->connected = true;
  return Status::ok();
}

}  // namespace cspz::detail
