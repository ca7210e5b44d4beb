// The paper's roadmap: local plans between every pair of nodes, then Dijkstra.
#include <algorithm>
#include <limits>

#include "cspz/planner.h"
#include "planner/endpoints.h"
#include "planner/local_planner.h"
#include "planner/neighbourhood.h"

namespace cspz {

namespace {

constexpr double kNotConnected = std::numeric_limits<double>::infinity();

// Dijkstra on a dense symmetric weight matrix from node 0 to node n-1. Returns the node
// sequence (empty when unreachable). Ties go to the smaller node index.
std::vector<int> cheapest_node_path(const std::vector<double>& weight, int n) {
  std::vector<double> dist(static_cast<size_t>(n), kNotConnected);
  std::vector<int> previous(static_cast<size_t>(n), -1);
  std::vector<bool> done(static_cast<size_t>(n), false);
  dist[0] = 0.0;
  for (;;) {
    int u = -1;
    for (int i = 0; i < n; ++i) {
      if (!done[i] && dist[i] < kNotConnected && (u < 0 || dist[i] < dist[u])) u = i;
    }
    if (u < 0) return {};
    if (u == n - 1) break;
    done[u] = true;
    for (int v = 0; v < n; ++v) {
      const double w = weight[static_cast<size_t>(u) * n + v];
      if (done[v] || w == kNotConnected) continue;
      if (dist[u] + w < dist[v]) {
        dist[v] = dist[u] + w;
        previous[v] = u;
      }
    }
  }
  std::vector<int> nodes;
  for (int v = n - 1; v >= 0; v = previous[v]) nodes.push_back(v);
  std::reverse(nodes.begin(), nodes.end());
  return nodes;
}

}  // namespace

Result<RoadmapPlan> plan_roadmap(const SpaceView& space, const Coord& start, const Coord& goal,
                                 std::span<const Coord> anchors) {
  CSPZ_RETURN_IF_ERROR(detail::check_endpoint(space, start, "start"));
  CSPZ_RETURN_IF_ERROR(detail::check_endpoint(space, goal, "goal"));
  const Grid& grid = space.grid();
  for (const Coord& a : anchors) CSPZ_RETURN_IF_ERROR(detail::check_endpoint(space, a, "anchor"));

  std::vector<Coord> nodes;
  nodes.reserve(anchors.size() + 2);
  nodes.push_back(start);
  nodes.insert(nodes.end(), anchors.begin(), anchors.end());
  nodes.push_back(goal);
  const int n = static_cast<int>(nodes.size());

  const detail::Neighbourhood hood(grid);
  const detail::GreedyLocalPlanner local(grid, hood);
  RoadmapPlan plan;
  std::vector<double> weight(static_cast<size_t>(n) * n, kNotConnected);
  for (int i = 0; i < n; ++i) {
    weight[static_cast<size_t>(i) * n + i] = 0.0;
    for (int j = i + 1; j < n; ++j) {
      detail::LocalPlanOutcome out;
      CSPZ_RETURN_IF_ERROR(local.plan(space, nodes[i], nodes[j], &out, nullptr));
      ++plan.pairs;
      if (!out.connected) continue;
      ++plan.edges;
      weight[static_cast<size_t>(i) * n + j] = out.cost;
      weight[static_cast<size_t>(j) * n + i] = out.cost;
    }
  }

  const std::vector<int> route = cheapest_node_path(weight, n);
  if (route.empty()) return plan;
  plan.found = true;
  // Rebuild the voxels of the chosen edges; an edge between nodes i < j was planned from i.
  std::vector<Coord> segment;
  plan.path.voxels.push_back(start);
  for (size_t k = 0; k < route.size(); ++k) {
    plan.vertices.push_back(nodes[route[k]]);
    if (k == 0) continue;
    const int u = route[k - 1];
    const int v = route[k];
    detail::LocalPlanOutcome out;
    CSPZ_RETURN_IF_ERROR(local.plan(space, nodes[std::min(u, v)], nodes[std::max(u, v)], &out, &segment));
    if (u > v) std::reverse(segment.begin(), segment.end());
    plan.path.voxels.insert(plan.path.voxels.end(), segment.begin() + 1, segment.end());
    plan.path.cost += weight[static_cast<size_t>(u) * n + v];
  }
  return plan;
}

}  // namespace cspz
