// The sections of the paper experiment that need no codec of their own: each writes CSV files
// into a folder. Restored data (decoded from a compressed file) is handed in by the caller.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "cspz/field.h"
#include "cspz/status.h"
#include "experiments/inchworm_setup.h"
#include "experiments/paper_options.h"

namespace cspz::detail {

// Data as a planner or a plot sees it: the raw arrays or a decoded file.
struct DataLevel {
  std::string label;  // "raw", "t=10", "e=0.001", ...
  std::string rate;   // the rate control that made it ("" for raw)
  int64_t bytes = 0;  // the bytes that store it (float32 array for raw)
  const SampledSpace* space = nullptr;  // field and mask on the raw grid
};

// entropy.csv: step_deg, samples, voxels, free_voxels, value_entropy_bits,
// difference_entropy_bits, differences (quantised_entropy.h defines the entropies).
Status run_entropy_section(const PaperOptions& options, const std::string& dir);

// slice_levels.csv: level, rate, bytes, normalised_mse, normalised_max_error;
// slices.csv: level, joint1_deg, joint2_deg, joint3_deg, value, free — the voxels whose joint 1
// is nearest to each of options.slice_joint1_deg, for every level (the first level is raw).
// REQUIRES: raw is 3-joint; levels[0].space == &raw.
Status write_slices(const PaperOptions& options, const SampledSpace& raw, std::span<const DataLevel> levels,
                    const std::string& dir);

// The default climbing step planned with the roadmap on raw data and (when restored is given)
// on restored data with the same anchors, for every seed of options.roadmap_seeds.
// roadmap.csv: seed, anchors, found_raw, found_restored, same_vertices, identical, cost_raw,
//   cost_restored, cost_relative_difference, summed_abs_field_raw, summed_abs_field_restored,
//   summed_abs_field_difference, cost_restored_path_on_raw (restored cells empty without restored);
// roadmap_path.csv: the first seed's paths as robot poses (pose_table.h), labels raw / restored;
// roadmap_task.json: start and goal (degrees and foot positions), the scene, the restored level.
Status run_roadmap_section(const PaperOptions& options, const InchwormSetup& setup, const SampledSpace& raw,
                           const DataLevel* restored, const std::string& dir);

}  // namespace cspz::detail
