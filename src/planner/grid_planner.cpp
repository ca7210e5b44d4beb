// Dijkstra over the free voxels, reading each voxel at most once and only when a neighbour of
// it is expanded.
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

#include "cspz/planner.h"
#include "planner/endpoints.h"
#include "planner/neighbourhood.h"
#include "planner/voxel_index_map.h"

namespace cspz {

namespace {

constexpr double kUnreached = std::numeric_limits<double>::infinity();

struct SearchNode {
  int64_t flat = 0;
  double cost = kUnreached;  // the cheapest cost from start found so far
  int64_t parent = -1;       // index into the node list
  float value = 0.0f;
  bool free = false;
  bool closed = false;  // Invariant: closed nodes carry their final cost
};

// The voxels a search has touched, by flat index.
class TouchedVoxels {
 public:
  TouchedVoxels(const SpaceView& space, GridSearchStats* stats) : space_(space), stats_(stats) {}

  // The node of `voxel` (flat index `flat`), reading its free bit and value on first touch.
  Result<int64_t> node_of(const Coord& voxel, int64_t flat) {
    const auto [index, inserted] = index_.find_or_insert(flat, static_cast<int64_t>(nodes_.size()));
    if (!inserted) return index;
    SearchNode n;
    n.flat = flat;
    CSPZ_RETURN_IF_ERROR(space_.is_free_at(voxel, &n.free));
    ++stats_->voxels_read;
    if (n.free) {
      CSPZ_RETURN_IF_ERROR(space_.value_at(voxel, &n.value));
      ++stats_->values_read;
    }
    nodes_.push_back(n);
    return index;
  }
  SearchNode& operator[](int64_t i) { return nodes_[static_cast<size_t>(i)]; }

 private:
  const SpaceView& space_;
  GridSearchStats* stats_;
  detail::VoxelIndexMap index_;
  std::vector<SearchNode> nodes_;
};

}  // namespace

Result<GridPlan> plan_grid(const SpaceView& space, const Coord& start, const Coord& goal,
                           const GridPlannerOptions& options, GridSearchStats* stats) {
  CSPZ_RETURN_IF_ERROR(detail::check_endpoint(space, start, "start"));
  CSPZ_RETURN_IF_ERROR(detail::check_endpoint(space, goal, "goal"));
  if (!(options.length_cost >= 0.0) || !std::isfinite(options.length_cost)) {
    return Status::invalid_argument("the grid search's length cost must be finite and not negative");
  }
  GridSearchStats own_stats;
  if (stats == nullptr) stats = &own_stats;
  *stats = GridSearchStats{};
  const Grid& grid = space.grid();
  const int rank = grid.rank();
  const Coord& shape = grid.shape();
  const detail::Neighbourhood hood(grid);
  const double lambda = options.length_cost;
  // A* with h(v) = lambda * distance(v, goal): no move costs less than lambda times its length,
  // so h is consistent and the first time a voxel leaves the queue its cost is final.
  const auto heuristic = [&](const Coord& v) { return lambda * std::sqrt(hood.distance_squared(v, goal)); };
  TouchedVoxels touched(space, stats);

  using Entry = std::pair<double, int64_t>;  // (cost + h, flat index): ties go to the smaller index
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  CSPZ_ASSIGN_OR_RETURN(const int64_t start_node, touched.node_of(start, grid.flat_index(start)));
  const int64_t goal_flat = grid.flat_index(goal);
  touched[start_node].cost = 0.0;
  open.emplace(heuristic(start), touched[start_node].flat);

  GridPlan plan;
  int64_t goal_node = -1;
  while (!open.empty()) {
    const int64_t flat = open.top().second;
    open.pop();
    const Coord voxel = grid.voxel_of(flat);
    CSPZ_ASSIGN_OR_RETURN(const int64_t u, touched.node_of(voxel, flat));
    if (touched[u].closed) continue;  // a stale queue entry
    touched[u].closed = true;
    if (flat == goal_flat) {
      goal_node = u;
      break;
    }
    if (options.max_expansions > 0 && stats->voxels_expanded == options.max_expansions) {
      plan.stopped_early = true;
      return plan;
    }
    ++stats->voxels_expanded;
    const float value_u = touched[u].value;
    const double cost_u = touched[u].cost;
    bool interior = true;  // no neighbour falls outside the grid
    for (int a = 0; a < rank; ++a) interior = interior && voxel[a] > 0 && voxel[a] < shape[a] - 1;
    for (const detail::NeighbourOffset& o : hood.offsets()) {
      Coord next = voxel;
      bool inside = true;
      for (int a = 0; a < rank; ++a) next[a] += o.step[a];
      for (int a = 0; a < rank && !interior && inside; ++a) inside = next[a] >= 0 && next[a] < shape[a];
      if (!inside) continue;
      CSPZ_ASSIGN_OR_RETURN(const int64_t v, touched.node_of(next, flat + o.flat));
      SearchNode& nv = touched[v];
      if (!nv.free || nv.closed) continue;
      const double candidate = cost_u + detail::move_cost(o.length_rad, value_u, nv.value) + lambda * o.length_rad;
      if (candidate < nv.cost) {
        nv.cost = candidate;
        nv.parent = u;
        open.emplace(candidate + heuristic(next), nv.flat);
      }
    }
  }
  if (goal_node < 0) return plan;
  plan.found = true;
  for (int64_t i = goal_node; i >= 0; i = touched[i].parent) plan.path.voxels.push_back(grid.voxel_of(touched[i].flat));
  std::reverse(plan.path.voxels.begin(), plan.path.voxels.end());
  // The path's cost without the length term, from the values read during the search.
  for (int64_t i = goal_node; touched[i].parent >= 0; i = touched[i].parent) {
    const SearchNode& a = touched[touched[i].parent];
    const SearchNode& b = touched[i];
    const double length = hood.move_length(grid.voxel_of(a.flat), grid.voxel_of(b.flat));
    plan.path.cost += detail::move_cost(length, a.value, b.value);
  }
  return plan;
}

}  // namespace cspz
