// What `cspz experiment paper` runs: the paper's experiments, each a section writing CSV files
// into the output folder (doc: experiments/README.md lists every file and column).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "cspz/status.h"

namespace cspz::experiments {

// The sections of the experiment, in the order they run.
inline const std::vector<std::string> kPaperSections{"tables", "entropy", "slices", "roadmap", "zfp"};

// Called with a line of progress ("entropy: step 5 degrees", ...).
using ExperimentLog = std::function<void(const std::string& line)>;

struct PaperOptions {
  std::string out_dir;
  int threads = 0;  // sampling and compression threads; 0: one per core
  // The sections to run, from kPaperSections (empty: all); sections.json marks the rest skipped.
  std::vector<std::string> only;
  bool plots = true;  // run experiments/paper_report.py at the end (PNGs and report.md)

  // Tables 1 and 2 (compressed bytes, normalised MSE) and Figure 6 (error against joints).
  std::vector<int> table_joints;
  int64_t samples_per_joint = 19;  // 10-degree steps over -90..90
  std::vector<double> thresholds{0.01, 0.1, 1, 5, 10, 20};
  std::vector<double> max_errors{1e-2, 1e-3, 1e-4};
  double figure6_threshold = 1.0;
  // A space of more voxels than this is never held in memory: it is sampled into the streaming
  // compressor (analytic mask) and sampled again for its errors. 2^28: 7 joints of 19 samples
  // (894 million voxels) stream, 6 joints (47 million) do not.
  int64_t stream_above_voxels = int64_t{1} << 28;

  // The zfp comparison (zfp.csv) at each of max_errors, on these joint counts (held in memory:
  // zfp needs the whole array).
  std::vector<int> zfp_joints;

  // Figure 4: entropy of the torque map of `entropy_joints` joints at each step (degrees).
  int entropy_joints = 4;
  std::vector<double> entropy_steps_deg;

  // Figure 3: slices of the `slice_joints`-joint map (joint 1 fixed at these angles), restored
  // at each of these thresholds.
  int slice_joints = 3;
  std::vector<double> slice_joint1_deg{-60, 0, 60};
  std::vector<double> slice_thresholds{1, 10, 20};

  // Figure 7: the default climbing step on the `roadmap_joints`-joint map, raw and restored at
  // --max-error roadmap_max_error, for each seed.
  int roadmap_joints = 6;
  int anchors = 50;
  std::vector<uint64_t> roadmap_seeds{1};
  double roadmap_max_error = 1e-3;

  // The paper's configuration: 3..7 joints (3..6 with quick).
  static PaperOptions paper(bool quick);
  // Checks the ranges (joints 1..8, steps dividing 180, positive thresholds); names the problem.
  Status validate() const;
};

}  // namespace cspz::experiments
