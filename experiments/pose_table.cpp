#include "experiments/pose_table.h"

namespace cspz::experiments {

CsvTable make_pose_table(int joints) {
  std::vector<std::string> columns{"label", "index", "vertex"};
  for (int j = 1; j <= joints; ++j) columns.push_back("q" + std::to_string(j));
  for (int j = 0; j <= joints; ++j) {
    columns.push_back("x" + std::to_string(j));
    columns.push_back("y" + std::to_string(j));
  }
  return CsvTable(std::move(columns));
}

void add_poses(const InchwormParams& params, const std::string& label,
               const std::vector<std::vector<double>>& configurations_deg, const std::vector<bool>& vertex_flags,
               CsvTable* table) {
  for (size_t i = 0; i < configurations_deg.size(); ++i) {
    const std::vector<double>& q = configurations_deg[i];
    std::vector<std::string> row{label, cell(static_cast<int64_t>(i)), cell(!vertex_flags.empty() && vertex_flags[i])};
    for (const double a : q) row.push_back(cell(a));
    for (const PlanarPoint& p : inchworm_joint_positions(params, q)) {
      row.push_back(cell(p.x));
      row.push_back(cell(p.y));
    }
    table->add_row(std::move(row));
  }
}

}  // namespace cspz::experiments
