#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cspz/planner.h"
#include "cspz/space.h"
#include "experiments/csv_table.h"
#include "experiments/pose_table.h"
#include "experiments/sections.h"

namespace cspz::experiments {
namespace {

std::vector<double> degrees_of(const Grid& grid, const Coord& voxel) {
  std::vector<double> deg(static_cast<size_t>(grid.rank()));
  grid.angles_of(voxel, deg);
  return deg;
}

void add_plan_poses(const InchwormParams& params, const Grid& grid, const std::string& label, const RoadmapPlan& plan,
                    CsvTable* poses) {
  std::vector<std::vector<double>> configs;
  std::vector<bool> vertex;
  for (const Coord& v : plan.path.voxels) {
    configs.push_back(degrees_of(grid, v));
    vertex.push_back(std::find(plan.vertices.begin(), plan.vertices.end(), v) != plan.vertices.end());
  }
  add_poses(params, label, configs, vertex, poses);
}

Status write_task(const ClimbingTask& task, const Grid& grid, const Scene& scene, const RestoredView& restored,
                  const std::string& path) {
  const nlohmann::json j = {{"start_deg", degrees_of(grid, task.start)},
                            {"goal_deg", degrees_of(grid, task.goal)},
                            {"start_foot", task.start_foot},
                            {"goal_foot", task.goal_foot},
                            {"scene", nlohmann::json::parse(scene.to_json())},
                            {"restored", {{"rate", restored.rate}, {"bytes", restored.bytes}}}};
  std::ofstream out(path, std::ios::trunc);
  out << j.dump(2) << "\n";
  out.flush();
  return out ? Status::ok() : Status::io_error(path + ": write failed");
}

}  // namespace

Status run_roadmap_section(const PaperOptions& options, const InchwormSetup& setup, const SampledSpace& raw,
                           const RestoredView& restored, const std::string& dir) {
  const InMemorySpace raw_view(raw);
  CSPZ_ASSIGN_OR_RETURN(const ClimbingScene climbing, climbing_scene_of(setup.scene));
  CSPZ_ASSIGN_OR_RETURN(const ClimbingTask task, choose_climbing_task(raw_view, inchworm_foot(setup.params), climbing));
  CsvTable table({"seed", "anchors", "found_raw", "found_restored", "same_vertices", "identical", "cost_raw",
                  "cost_restored", "cost_relative_difference", "summed_abs_field_raw", "summed_abs_field_restored",
                  "summed_abs_field_difference", "cost_restored_path_on_raw"});
  CsvTable poses = make_pose_table(raw.grid.rank());
  for (size_t s = 0; s < options.roadmap_seeds.size(); ++s) {
    const RoadmapOptions roadmap{options.anchors, options.roadmap_seeds[s]};
    std::vector<std::string> row{cell(static_cast<int64_t>(roadmap.seed)), cell(roadmap.anchors)};
    CSPZ_ASSIGN_OR_RETURN(const RoadmapComparison c,
                          compare_roadmaps(raw_view, *restored.view, task.start, task.goal, roadmap));
    row.insert(row.end(), {cell(c.raw.found), cell(c.restored.found), cell(c.same_vertices), cell(c.identical),
                           cell(c.raw.path.cost), cell(c.restored.path.cost), cell(c.cost_relative_difference),
                           cell(c.summed_abs_field_raw), cell(c.summed_abs_field_restored),
                           cell(c.summed_abs_field_difference), cell(c.cost_restored_path_on_raw)});
    if (s == 0) {
      add_plan_poses(setup.params, raw.grid, "raw", c.raw, &poses);
      add_plan_poses(setup.params, raw.grid, "restored", c.restored, &poses);
    }
    table.add_row(std::move(row));
  }
  CSPZ_RETURN_IF_ERROR(table.write(dir + "/roadmap.csv"));
  CSPZ_RETURN_IF_ERROR(poses.write(dir + "/roadmap_path.csv"));
  return write_task(task, raw.grid, setup.scene, restored, dir + "/roadmap_task.json");
}

}  // namespace cspz::experiments
