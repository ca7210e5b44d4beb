// Dijkstra over the free voxels, reading each voxel at most once and only when a neighbour of
// it is expanded.
#include <algorithm>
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
  GridSearchStats own_stats;
  if (stats == nullptr) stats = &own_stats;
  *stats = GridSearchStats{};
  const Grid& grid = space.grid();
  const int rank = grid.rank();
  const detail::Neighbourhood hood(grid);
  TouchedVoxels touched(space, stats);

  using Entry = std::pair<double, int64_t>;  // (cost, flat index): ties go to the smaller index
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  CSPZ_ASSIGN_OR_RETURN(const int64_t start_node, touched.node_of(start, grid.flat_index(start)));
  const int64_t goal_flat = grid.flat_index(goal);
  touched[start_node].cost = 0.0;
  open.emplace(0.0, touched[start_node].flat);

  GridPlan plan;
  int64_t goal_node = -1;
  while (!open.empty()) {
    const auto [cost, flat] = open.top();
    open.pop();
    const Coord voxel = grid.voxel_of(flat);
    CSPZ_ASSIGN_OR_RETURN(const int64_t u, touched.node_of(voxel, flat));
    if (touched[u].closed || cost > touched[u].cost) continue;  // a stale queue entry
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
    for (const detail::NeighbourOffset& o : hood.offsets()) {
      Coord next = voxel;
      bool inside = true;
      for (int a = 0; a < rank && inside; ++a) {
        next[a] += o.step[a];
        inside = next[a] >= 0 && next[a] < grid.shape()[a];
      }
      if (!inside) continue;
      CSPZ_ASSIGN_OR_RETURN(const int64_t v, touched.node_of(next, flat + o.flat));
      SearchNode& nv = touched[v];
      if (!nv.free || nv.closed) continue;
      const double candidate = cost + detail::move_cost(o.length_rad, value_u, nv.value);
      if (candidate < nv.cost) {
        nv.cost = candidate;
        nv.parent = u;
        open.emplace(candidate, nv.flat);
      }
    }
  }
  if (goal_node < 0) return plan;
  plan.found = true;
  plan.path.cost = touched[goal_node].cost;
  for (int64_t i = goal_node; i >= 0; i = touched[i].parent) plan.path.voxels.push_back(grid.voxel_of(touched[i].flat));
  std::reverse(plan.path.voxels.begin(), plan.path.voxels.end());
  return plan;
}

}  // namespace cspz
