// cspz plan: plan a motion on a raw or compressed configuration space, optionally comparing the
// plan with one made on the raw data.
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "command.h"
#include "cspz/planner.h"
#include "cspz/raw_io.h"
#include "cspz/reader.h"

namespace cspz::tool {
namespace {

constexpr int kExitNoPath = 3;

constexpr const char* kPlanFooter = R"(Angles are degrees, comma-separated, one per joint (--from 10,-20,0,0,30,90).
The roadmap and grid planners start and end at the voxels nearest to --from and --to; the OMPL
planners (prm-star, lazy-prm-star, rrt-connect) use the angles as given. Without --from/--to the
default climbing step of the inchworm is planned (doc/planning.md).
Costs are the integral of |field| along the path, in field units times radians.

Exit status: 0 a path was found; 1 other failure; 2 bad usage or input (unreadable file, start
or goal outside the grid or forbidden, unknown planner); 3 no path (with --compare: on either
data set).)";

struct PlanArgs {
  std::string input;
  std::string from;
  std::string to;
  std::string planner = "roadmap";
  int anchors = 50;
  uint64_t seed = 1;
  std::string compare;
  bool json = false;
  double time_seconds = 1.0;
  int64_t max_expansions = 1000000;
  double length_cost = 0.0;
};

// A configuration space opened from a file, and what travels with it.
struct OpenedSpace {
  std::unique_ptr<SampledSpace> raw;  // the arrays, when the file is raw HDF5
  std::unique_ptr<SpaceView> view;
  const Reader* reader = nullptr;  // view, when the file is a .cspz
  FieldInfo info;
  std::string robot_json;
};

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

Result<OpenedSpace> open_space(const std::string& path) {
  OpenedSpace opened;
  if (ends_with(path, ".cspz")) {
    CSPZ_ASSIGN_OR_RETURN(std::unique_ptr<Reader> reader, Reader::open(path));
    opened.reader = reader.get();
    opened.info = reader->metadata().info;
    opened.robot_json = reader->metadata().robot_json;
    opened.view = std::move(reader);
    return opened;
  }
  CSPZ_ASSIGN_OR_RETURN(SampledSpace raw, read_space(path));
  opened.raw = std::make_unique<SampledSpace>(std::move(raw));
  opened.view = std::make_unique<InMemorySpace>(*opened.raw);
  opened.info = opened.raw->info;
  opened.robot_json = opened.raw->robot_json;
  return opened;
}

Result<std::vector<double>> parse_angles(const std::string& text, const std::string& flag, int rank) {
  std::vector<double> deg;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    size_t used = 0;
    double v = NAN;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !std::isfinite(v)) {
      return Status::invalid_argument(flag + ": '" + item + "' is not an angle in degrees");
    }
    deg.push_back(v);
  }
  if (static_cast<int>(deg.size()) != rank) {
    return Status::invalid_argument(flag + " has " + std::to_string(deg.size()) + " angles; the space has " +
                                    std::to_string(rank) + " joints");
  }
  return deg;
}

std::vector<double> degrees_of(const Grid& grid, const Coord& voxel) {
  std::vector<double> deg(static_cast<size_t>(grid.rank()));
  grid.angles_of(voxel, deg);
  return deg;
}

nlohmann::json degrees_of(const Grid& grid, const std::vector<Coord>& voxels) {
  nlohmann::json list = nlohmann::json::array();
  for (const Coord& v : voxels) list.push_back(degrees_of(grid, v));
  return list;
}

// The start and goal in degrees: from the flags, or the default climbing task.
Result<std::pair<std::vector<double>, std::vector<double>>> endpoints_deg(const PlanArgs& args,
                                                                          const OpenedSpace& space) {
  const Grid& grid = space.view->grid();
  if (args.from.empty() != args.to.empty()) return Status::invalid_argument("give both --from and --to, or neither");
  if (args.from.empty()) {
    Result<ClimbingTask> task = default_climbing_task(*space.view, space.robot_json);
    if (!task) return Status(task.status().code(), task.status().message() + "; give --from and --to");
    return std::pair{degrees_of(grid, task->start), degrees_of(grid, task->goal)};
  }
  CSPZ_ASSIGN_OR_RETURN(auto from, parse_angles(args.from, "--from", grid.rank()));
  CSPZ_ASSIGN_OR_RETURN(auto to, parse_angles(args.to, "--to", grid.rank()));
  for (const auto& [deg, flag] : {std::pair{&from, "--from"}, std::pair{&to, "--to"}}) {
    for (int k = 0; k < grid.rank(); ++k) {
      if (!grid.axis(k).contains((*deg)[k])) {
        return Status::invalid_argument(std::string(flag) + ": joint " + std::to_string(k + 1) + " angle " +
                                        std::to_string((*deg)[k]) + " is outside the grid's " +
                                        std::to_string(grid.axis(k).min_deg) + ".." +
                                        std::to_string(grid.axis(k).max_deg));
      }
    }
  }
  return std::pair{std::move(from), std::move(to)};
}

// What one planner run produced, in the form the output needs.
struct PlanReport {
  bool found = false;
  nlohmann::json path = nlohmann::json::array();  // configurations in degrees
  double cost = 0.0;
  nlohmann::json details = nlohmann::json::object();  // planner-specific figures
  std::vector<Coord> voxels;                          // roadmap and grid: the voxel path
};

PlanReport report_of(const Grid& grid, const RoadmapPlan& plan) {
  PlanReport r;
  r.found = plan.found;
  r.path = degrees_of(grid, plan.path.voxels);
  r.cost = plan.path.cost;
  r.voxels = plan.path.voxels;
  r.details = {{"vertices", degrees_of(grid, plan.vertices)}, {"pairs", plan.pairs}, {"edges", plan.edges}};
  return r;
}

Result<PlanReport> run_grid(const SpaceView& view, const Coord& start, const Coord& goal, const PlanArgs& args) {
  GridSearchStats stats;
  CSPZ_ASSIGN_OR_RETURN(
      const GridPlan plan,
      plan_grid(view, start, goal, GridPlannerOptions{args.max_expansions, args.length_cost}, &stats));
  if (plan.stopped_early) {
    return Status::internal("the grid search stopped after " + std::to_string(args.max_expansions) +
                            " expansions (--max-expansions) without reaching the goal; a --length-cost above 0 "
                            "focuses the search");
  }
  PlanReport r;
  r.found = plan.found;
  r.path = degrees_of(view.grid(), plan.path.voxels);
  r.cost = plan.path.cost;
  r.voxels = plan.path.voxels;
  r.details = {{"voxels_expanded", stats.voxels_expanded},
               {"voxels_read", stats.voxels_read},
               {"voxels_in_grid", view.grid().size()}};
  return r;
}

Result<PlanReport> run_ompl(const SpaceView& view, const std::vector<double>& from, const std::vector<double>& to,
                            OmplPlannerKind kind, const PlanArgs& args) {
  OmplOptions options;
  options.planner = kind;
  options.time_seconds = args.time_seconds;
  options.seed = static_cast<uint32_t>(args.seed);
  CSPZ_ASSIGN_OR_RETURN(const OmplPlan plan, plan_with_ompl(view, from, to, options));
  PlanReport r;
  r.found = plan.found;
  for (const auto& q : plan.waypoints_deg) r.path.push_back(q);
  r.cost = plan.cost;
  r.details = {{"time_seconds", args.time_seconds}};
  return r;
}

nlohmann::json comparison_json(const PlanReport& raw, const PlanReport& restored) {
  const double a = raw.cost;
  const double b = restored.cost;
  nlohmann::json c = {{"identical", raw.found == restored.found && raw.voxels == restored.voxels},
                      {"found_raw", raw.found},
                      {"found_restored", restored.found},
                      {"cost_raw", a},
                      {"cost_restored", b}};
  c["cost_relative_difference"] = a == 0.0 ? (b == 0.0 ? 0.0 : INFINITY) : (b - a) / a;
  return c;
}

void print_text(const std::string& planner, const PlanReport& r, const FieldInfo& info) {
  if (!r.found) {
    std::cout << planner << ": no path\n";
    return;
  }
  std::cout << planner << ": path of " << r.path.size() << " configurations, cost " << r.cost << " " << info.unit
            << " rad\n";
  for (const auto& q : r.path) {
    std::cout << " ";
    for (size_t k = 0; k < q.size(); ++k) std::cout << (k ? "," : " ") << q[k].get<double>();
    std::cout << "\n";
  }
}

int run_plan(const PlanArgs& args) {
  const auto fail = [](const Status& s) { return finish("plan", s); };
  const bool roadmap = args.planner == "roadmap";
  const bool grid_search = args.planner == "grid";
  Result<OmplPlannerKind> ompl_kind = OmplPlannerKind::kRrtConnect;
  if (!roadmap && !grid_search) {
    ompl_kind = ompl_planner_from_name(args.planner);
    if (!ompl_kind.is_ok()) {
      return fail(Status::invalid_argument("unknown planner '" + args.planner +
                                           "' (choose roadmap, grid, prm-star, lazy-prm-star, rrt-connect)"));
    }
    if (!args.compare.empty()) return fail(Status::invalid_argument("--compare works with --planner roadmap or grid"));
  }
  if (args.anchors < 0) return fail(Status::invalid_argument("--anchors must not be negative"));

  Result<OpenedSpace> space = open_space(args.input);
  if (!space.is_ok()) return fail(space.status());
  const SpaceView& view = *space->view;
  const Grid& grid = view.grid();
  auto ends = endpoints_deg(args, *space);
  if (!ends.is_ok()) return fail(ends.status());
  const auto& [from, to] = *ends;
  const Coord start = grid.nearest_voxel(from).value();  // inside: checked by endpoints_deg
  const Coord goal = grid.nearest_voxel(to).value();

  Result<OpenedSpace> reference = Status::not_found("no --compare");
  if (!args.compare.empty()) {
    reference = open_space(args.compare);
    if (!reference.is_ok()) return fail(reference.status());
    if (!(reference->view->grid() == grid)) {
      return fail(Status::invalid_argument(args.compare + ": its grid differs from " + args.input + "'s"));
    }
  }

  PlanReport report;
  nlohmann::json compare;
  if (roadmap) {
    const RoadmapOptions options{args.anchors, args.seed};
    if (reference.is_ok()) {
      auto c = compare_roadmaps(*reference->view, view, start, goal, options);
      if (!c.is_ok()) return fail(c.status());
      report = report_of(grid, c->restored);
      compare = comparison_json(report_of(grid, c->raw), report);
      compare["identical"] = c->identical;
      compare["same_vertices"] = c->same_vertices;
      compare["summed_abs_field_difference"] = c->summed_abs_field_difference;
      compare["cost_restored_path_on_raw"] = c->cost_restored_path_on_raw;
    } else {
      const SpaceView* views[] = {&view};
      auto anchors = draw_anchors(views, args.anchors, args.seed);
      if (!anchors.is_ok()) return fail(anchors.status());
      auto plan = plan_roadmap(view, start, goal, *anchors);
      if (!plan.is_ok()) return fail(plan.status());
      report = report_of(grid, *plan);
    }
  } else if (grid_search) {
    auto r = run_grid(view, start, goal, args);
    if (!r.is_ok()) return fail(r.status());
    report = std::move(*r);
    if (reference.is_ok()) {
      auto raw = run_grid(*reference->view, start, goal, args);
      if (!raw.is_ok()) return fail(raw.status().with_context(args.compare));
      compare = comparison_json(*raw, report);
    }
  } else {
    auto r = run_ompl(view, from, to, *ompl_kind, args);
    if (!r.is_ok()) return fail(r.status());
    report = std::move(*r);
  }

  const bool all_found = report.found && (compare.is_null() || compare["found_raw"].get<bool>());
  if (args.json) {
    nlohmann::json out = {{"planner", args.planner},
                          {"found", report.found},
                          {"path", report.path},
                          {"cost", report.cost},
                          {"cost_unit", space->info.unit + " rad"},
                          {"start", degrees_of(grid, start)},
                          {"goal", degrees_of(grid, goal)}};
    out.update(report.details);
    if (space->reader != nullptr) {
      // Since the file was opened: the default task's scan reads every mask block.
      const ContainerMetadata& meta = space->reader->metadata();
      int64_t blocks = 0;
      for (Section sec : kSections) blocks += meta.tiling(sec).value().block_count();
      out["blocks_decoded"] = space->reader->stats().blocks_decoded;
      out["blocks_in_file"] = blocks;
    }
    if (!compare.is_null()) out["compare"] = compare;
    std::cout << out.dump() << "\n";
  } else {
    print_text(args.planner, report, space->info);
    if (!compare.is_null()) std::cout << "compare with " << args.compare << ": " << compare.dump() << "\n";
  }
  if (!all_found) print_error("plan", "no path from start to goal");
  return all_found ? 0 : kExitNoPath;
}

CommandRegistration registration{
    "plan", 70, [](CLI::App& root, int& exit_code) {
      auto args = std::make_shared<PlanArgs>();
      CLI::App* cmd =
          root.add_subcommand("plan", "Plan a motion on a configuration space (raw .h5 or compressed .cspz)");
      cmd->footer(kPlanFooter);
      cmd->add_option("input", args->input, "MAP.cspz, RAW.h5 or X.npy")->required();
      cmd->add_option("--from", args->from, "start configuration, degrees (default: the climbing step's start)");
      cmd->add_option("--to", args->to, "goal configuration, degrees (default: the climbing step's goal)");
      cmd->add_option("--planner", args->planner, "roadmap | grid | prm-star | lazy-prm-star | rrt-connect")
          ->capture_default_str();
      cmd->add_option("--anchors", args->anchors, "roadmap: random anchors besides start and goal")
          ->capture_default_str();
      cmd->add_option("--seed", args->seed, "roadmap: anchor seed; OMPL: its global seed")->capture_default_str();
      cmd->add_option("--compare", args->compare, "RAW.h5: plan on it too (same anchors) and compare the paths");
      cmd->add_option("--time", args->time_seconds, "OMPL planners: time budget in seconds")->capture_default_str();
      cmd->add_option("--max-expansions", args->max_expansions, "grid: give up after this many expansions (0: never)")
          ->capture_default_str();
      cmd->add_option("--length-cost", args->length_cost,
                      "grid: also minimise this many field units per radian of path (A*; 0: Dijkstra)")
          ->capture_default_str();
      cmd->add_flag("--json", args->json, "print one JSON object");
      cmd->callback([args, &exit_code] { exit_code = run_plan(*args); });
    }};

}  // namespace
}  // namespace cspz::tool
