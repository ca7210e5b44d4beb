// Motion planners over a configuration space read through a SpaceView: the paper's roadmap
// (random anchors, a greedy local planner between every pair, Dijkstra), an optimal grid search,
// and OMPL's sampling planners. All of them read voxels one at a time, so they run the same way
// on a raw array in memory and on a compressed file's reader. doc/planning.md states every rule
// (the neighbourhood, the cost, how anchors are drawn) in prose.
//
// The cost of a motion. Planners move between neighbouring voxels: voxels that differ by one
// sample on one or more joints (the 3^n - 1 neighbourhood). A move from voxel a to voxel b costs
//   length(a, b) * (|field(a)| + |field(b)|) / 2,
// where length is the Euclidean joint-space distance in radians (one sample step on each joint
// that changes). A path's cost is the sum of its moves' costs: the trapezoidal line integral of
// |field| along the path, in field units times radians. For a move along one joint it is the
// paper's "sum of |field| over the voxels passed, times the step", each end voxel counted half.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "cspz/grid.h"
#include "cspz/space.h"
#include "cspz/status.h"

namespace cspz {

// A path through free voxels, each consecutive pair neighbours (or equal start and goal).
struct VoxelPath {
  std::vector<Coord> voxels;  // start first, goal last; empty when there is no path
  double cost = 0.0;          // the sum of the moves' costs (see above)
};

// The cost of a path of neighbouring voxels on `space`, and the plain sum of |field| over its
// voxels (the paper's summed torque along a path). REQUIRES: consecutive voxels are neighbours.
struct PathMeasure {
  double cost = 0.0;
  double summed_abs_field = 0.0;
};
Result<PathMeasure> measure_path(const SpaceView& space, std::span<const Coord> voxels);

// ---- the paper's roadmap planner ----

struct RoadmapOptions {
  int anchors = 50;   // K random free voxels besides start and goal
  uint64_t seed = 1;  // the seed of the anchor draw (see draw_anchors)
};

// Draws `count` distinct voxels uniformly at random from the voxels free in every view, without
// listing the free space: a std::mt19937_64 seeded with `seed` yields 64-bit words; a word w is
// accepted when w < floor(2^64 / N) * N (N = grid size; so w % N is exactly uniform), gives the
// flat index w % N, and that voxel is kept when it is free in every view and not drawn before.
// The result depends only on the seed, the grid and the masks. An error when the free space is
// too small to yield `count` voxels in 1000 * count + 10^6 words.
// REQUIRES: every view has the same grid; views is not empty.
Result<std::vector<Coord>> draw_anchors(std::span<const SpaceView* const> views, int count, uint64_t seed);

struct RoadmapPlan {
  bool found = false;
  std::vector<Coord> vertices;  // start, the anchors the path visits in order, goal
  VoxelPath path;               // the voxels of the local plans joined, with their cost
  int64_t pairs = 0;            // local plans attempted (node pairs)
  int64_t edges = 0;            // local plans that connected
};

// Builds the roadmap over nodes {start, anchors..., goal} (in this order) with the greedy local
// planner from node i to node j for every i < j, then runs Dijkstra from start to goal.
// An error when start or goal is outside the grid or forbidden; found = false when no chain of
// connected local plans joins them.
Result<RoadmapPlan> plan_roadmap(const SpaceView& space, const Coord& start, const Coord& goal,
                                 std::span<const Coord> anchors);

// The same anchors (drawn free in both views), the same start and goal, planned on raw and on
// restored data.
struct RoadmapComparison {
  std::vector<Coord> anchors;
  RoadmapPlan raw;
  RoadmapPlan restored;
  bool same_vertices = false;  // the two vertex sequences are equal
  bool identical = false;      // the two voxel paths are equal (implies same_vertices)
  // (cost_restored - cost_raw) / cost_raw; 0 when both are 0. Meaningful when both found.
  double cost_relative_difference = 0.0;
  // Summed |field| along each path, each on its own data, and restored minus raw.
  double summed_abs_field_raw = 0.0;
  double summed_abs_field_restored = 0.0;
  double summed_abs_field_difference = 0.0;
  // The restored-data path measured on raw data: what following it really costs.
  double cost_restored_path_on_raw = 0.0;
};
// REQUIRES: raw and restored have the same grid (an error otherwise).
Result<RoadmapComparison> compare_roadmaps(const SpaceView& raw, const SpaceView& restored, const Coord& start,
                                           const Coord& goal, const RoadmapOptions& options);

// ---- the grid planner ----

struct GridPlannerOptions {
  // Give up (stopped_early) after expanding this many voxels; 0: no limit.
  int64_t max_expansions = 0;
  // lambda >= 0, in field units: the search minimises cost + lambda * path length (radians).
  // With lambda > 0 it is A* with the heuristic lambda * distance to the goal, which expands
  // far fewer voxels; 0 gives the cheapest path under the cost alone (plain Dijkstra).
  double length_cost = 0.0;
};

// What a grid search touched.
struct GridSearchStats {
  int64_t voxels_expanded = 0;  // voxels popped from the queue and expanded
  int64_t voxels_read = 0;      // distinct voxels whose free bit was read
  int64_t values_read = 0;      // distinct voxels whose value was read (free ones only)
};

struct GridPlan {
  bool found = false;
  bool stopped_early = false;  // max_expansions reached before the goal (found is false)
  VoxelPath path;              // path.cost is the cost above, without the length term
};

// A* over the free voxels in the 3^n - 1 neighbourhood, minimising the path cost above plus
// length_cost times the path's length (Dijkstra when length_cost is 0).
// Voxels are read lazily (only neighbours of expanded voxels) and each at most once; memory
// grows with the voxels touched, not with the grid. Ties are broken by the smaller flat index,
// so the result is deterministic. `stats` may be null.
Result<GridPlan> plan_grid(const SpaceView& space, const Coord& start, const Coord& goal,
                           const GridPlannerOptions& options, GridSearchStats* stats);

// ---- OMPL ----

enum class OmplPlannerKind { kPrmStar, kLazyPrmStar, kRrtConnect };

// "prm-star", "lazy-prm-star", "rrt-connect"; an error naming the choices otherwise.
Result<OmplPlannerKind> ompl_planner_from_name(const std::string& name);
const char* ompl_planner_name(OmplPlannerKind kind);

struct OmplOptions {
  OmplPlannerKind planner = OmplPlannerKind::kRrtConnect;
  double time_seconds = 1.0;  // the planner's time budget
  uint32_t seed = 1;          // OMPL's global seed (0 is mapped to 1: OMPL rejects 0)
};

struct OmplPlan {
  bool found = false;  // an exact solution
  // Waypoints in degrees, start first. Each straight segment between waypoints passes only
  // through free voxels (every voxel whose nearest-sample cell it meets; see doc/planning.md).
  std::vector<std::vector<double>> waypoints_deg;
  double cost = 0.0;  // OMPL's integral of |field| over the path, field units times radians
};

// Plans from `start_deg` to `goal_deg` (rank() angles each) on a RealVectorStateSpace in degrees
// bounded by the grid. A state is valid when its nearest voxel is free; a motion is valid when
// every voxel cell the segment crosses is free. An error when start or goal is outside the grid
// or forbidden. Repeated runs with one seed draw the same samples; with a time budget the
// result of the optimising planners also depends on how far they got.
Result<OmplPlan> plan_with_ompl(const SpaceView& space, std::span<const double> start_deg,
                                std::span<const double> goal_deg, const OmplOptions& options);

// ---- the default climbing task ----

// Where the free foot is for a configuration (rank() angles in degrees): x horizontal away from
// the truss, y up, metres. The robot model provides it (forward kinematics).
using FootPosition = std::function<std::array<double, 2>(std::span<const double> q_deg)>;

// The scene facts the task needs.
struct ClimbingScene {
  double truss_face_x = 0.0;     // the truss fills x < truss_face_x
  double contact_band = 0.03;    // a foot within this distance of the truss face touches it
  double obstacle_top_y = 0.24;  // the top of the obstacle box
};

struct ClimbingTask {
  Coord start{};  // the free foot touching the truss at its lowest free configuration
  Coord goal{};   // the free foot touching the truss at its lowest free configuration above the box
  std::array<double, 2> start_foot{};
  std::array<double, 2> goal_foot{};
};

// The default task for a space sampled from the built-in inchworm, whose model and scene are
// `robot_json` (as stored with the space): the foot from the model's forward kinematics, the
// truss face from the scene, contact_band = two capsule radii, and obstacle_top_y = the highest
// top of the scene's boxes. kInvalidArgument for another robot, or a scene
// without a truss or a box.
Result<ClimbingTask> default_climbing_task(const SpaceView& space, const std::string& robot_json);

// Start: among free voxels whose foot x lies within [truss_face_x, truss_face_x + contact_band],
// the one with the lowest foot y. Goal: among those with foot y > obstacle_top_y, the one with
// the lowest foot y. Ties go to the smaller flat index. An error when either set is empty. Scans
// the grid once in C order, computing every voxel's foot, and asks `space` whether a voxel is
// free only where its foot would make it a better start or goal than the ones found so far.
Result<ClimbingTask> choose_climbing_task(const SpaceView& space, const FootPosition& foot, const ClimbingScene& scene);

}  // namespace cspz
