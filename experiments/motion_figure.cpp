#include "experiments/motion_figure.h"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <vector>

#include "cspz/robot.h"
#include "cspz/scene.h"
#include "experiments/plot_scripts.h"
#include "experiments/pose_table.h"

namespace cspz::experiments {
namespace {

Result<std::vector<std::vector<double>>> path_of(const std::string& text) {
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) return Status::invalid_argument("the plan is not a JSON object");
  if (!j.contains("path") || !j["path"].is_array() || j["path"].empty()) {
    return Status::invalid_argument("the plan has no path (\"path\": a list of configurations in degrees)");
  }
  std::vector<std::vector<double>> path;
  for (const auto& q : j["path"]) {
    std::vector<double> config;
    if (!q.is_array()) return Status::invalid_argument("a configuration of the path is not a list of angles");
    for (const auto& a : q) {
      if (!a.is_number()) return Status::invalid_argument("a joint angle of the path is not a number");
      config.push_back(a.get<double>());
    }
    if (config.empty() || config.size() > static_cast<size_t>(kInchwormMaxLinks) ||
        (!path.empty() && config.size() != path.front().size())) {
      return Status::invalid_argument("the path's configurations must all have the same 1..8 angles");
    }
    path.push_back(std::move(config));
  }
  return path;
}

}  // namespace

Status write_motion_figure(const std::string& plan_json_text, const std::string& dir, bool plots) {
  CSPZ_ASSIGN_OR_RETURN(const auto path, path_of(plan_json_text));
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Status::io_error(dir + ": cannot create the folder: " + ec.message());
  InchwormParams params;
  params.links = static_cast<int>(path.front().size());
  CsvTable poses = make_pose_table(params.links);
  add_poses(params, "plan", path, {}, &poses);
  CSPZ_RETURN_IF_ERROR(poses.write(dir + "/motion_poses.csv"));
  {
    std::ofstream out(dir + "/motion_scene.json", std::ios::trunc);
    out << nlohmann::json::parse(Scene::default_scene().to_json()).dump(2) << "\n";
    out.flush();
    if (!out) return Status::io_error(dir + "/motion_scene.json: write failed");
  }
  return plots ? run_plot_script("motion_report.py", {dir}) : Status::ok();
}

}  // namespace cspz::experiments
