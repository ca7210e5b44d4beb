// Robot poses as a CSV table for plotting: each row a configuration of the default inchworm and
// its joint positions from forward kinematics (robot.h), so the plotting script draws the robot
// without knowing its kinematics.
//
// Columns: label, index, vertex, q1..qn (degrees), x0, y0, ..., xn, yn (metres; P_0 is joint 1,
// P_n the free foot's tip). `vertex` is 1 for a roadmap vertex, 0 for a voxel between vertices.
#pragma once

#include <string>
#include <vector>

#include "cspz/robot.h"
#include "experiments/csv_table.h"

namespace cspz::experiments {

CsvTable make_pose_table(int joints);

// Appends one row per configuration, index counting from 0. vertex_flags may be empty (all 0).
// REQUIRES: each configuration has params.links angles; vertex_flags empty or one per config.
void add_poses(const InchwormParams& params, const std::string& label,
               const std::vector<std::vector<double>>& configurations_deg, const std::vector<bool>& vertex_flags,
               CsvTable* table);

}  // namespace cspz::experiments
