// The sections of the paper experiment that need no codec of their own: each writes CSV files
// into a folder. Restored data (decoded from a compressed file) is handed in by the caller.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "cspz/compressor.h"
#include "cspz/field.h"
#include "cspz/space.h"
#include "cspz/status.h"
#include "experiments/csv_table.h"
#include "experiments/inchworm_setup.h"
#include "experiments/paper_options.h"

namespace cspz::experiments {

// Data as a planner or a plot sees it: the raw arrays or a decoded file.
struct DataLevel {
  std::string label;                    // "raw", "t=10", "e=0.001", ...
  std::string rate;                     // the rate control that made it ("" for raw)
  int64_t bytes = 0;                    // the bytes that store it (float32 array for raw)
  const SampledSpace* space = nullptr;  // field and mask on the raw grid
};

// compression.csv (Tables 1 and 2, Figure 6): one row per rate control (every threshold, then
// every max-error) for the space: joints, voxels, free_voxels, rate_mode (threshold|max-error),
// rate_value, file_bytes (the whole .cspz), field_bytes, mask_bytes (their sections' blocks),
// ratio_vs_float32 (4 bytes a voxel / file_bytes), ratio_vs_8bit (1 byte a voxel / file_bytes),
// normalised_mse and normalised_max_error (restoration_error.h, from a full decode through the
// reader), mask_codec (the mask section's codec), seconds (making the file: the mask's one encoding included).
std::vector<std::string> compression_columns();
Status add_compression_rows(const PaperOptions& options, const SampledSpace& raw, CsvTable* table);
// The same rows for a space too large to hold (options.stream_above_voxels): sampled into the
// streaming compressor with an analytic mask (mask_bytes 0), then sampled again block by block
// and compared with the file's reader for the errors.
Status add_streamed_compression_rows(const PaperOptions& options, const InchwormSetup& setup, const ExperimentLog& log,
                                     CsvTable* table);

// "--threshold T" or "--max-error E", as a user would write the rate control.
std::string rate_text(const RateControl& rate);

// zfp.csv, the codec issue's comparison on the same arrays: for each of options.zfp_joints and
// each of options.max_errors, zfp (fixed accuracy, held to the same normalised max error over
// free voxels; peers/zfp_peer.h): joints, voxels, max_error, zfp_bytes, zfp_tolerance,
// zfp_max_error, zfp_tries, zfp_compress_seconds, zfp_decompress_seconds. The report sets them
// beside the max-error rows of compression.csv.
Status run_zfp_section(const PaperOptions& options, const ExperimentLog& log, const std::string& dir);

// entropy.csv: step_deg, samples, voxels, free_voxels, value_entropy_bits,
// difference_entropy_bits, differences (quantised_entropy.h defines the entropies).
Status run_entropy_section(const PaperOptions& options, const std::string& dir);

// slice_levels.csv: level, rate, bytes, normalised_mse, normalised_max_error;
// slices.csv: level, joint1_deg, joint2_deg, joint3_deg, value, free — the voxels whose joint 1
// is nearest to each of options.slice_joint1_deg, for every level (the first level is raw).
// REQUIRES: raw is 3-joint; levels[0].space == &raw.
Status write_slices(const PaperOptions& options, const SampledSpace& raw, std::span<const DataLevel> levels,
                    const std::string& dir);

// Restored data as a planner reads it: a compressed file through its reader.
struct RestoredView {
  std::string rate;   // the rate control that made it
  int64_t bytes = 0;  // the file's bytes
  const SpaceView* view = nullptr;
};

// The default climbing step planned with the roadmap on raw data and on restored data with the
// same anchors, for every seed of options.roadmap_seeds.
// roadmap.csv: seed, anchors, found_raw, found_restored, same_vertices, identical, cost_raw,
//   cost_restored, cost_relative_difference, summed_abs_field_raw, summed_abs_field_restored,
//   summed_abs_field_difference, cost_restored_path_on_raw ;
// roadmap_path.csv: the first seed's paths as robot poses (pose_table.h), labels raw / restored;
// roadmap_task.json: start and goal (degrees and foot positions), the scene, the restored data's rate and bytes.
Status run_roadmap_section(const PaperOptions& options, const InchwormSetup& setup, const SampledSpace& raw,
                           const RestoredView& restored, const std::string& dir);

}  // namespace cspz::experiments
