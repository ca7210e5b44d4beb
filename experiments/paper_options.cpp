#include "experiments/paper_options.h"

#include <algorithm>
#include <string>

#include "cspz/grid.h"
#include "experiments/inchworm_setup.h"

namespace cspz::experiments {

PaperOptions PaperOptions::paper(bool quick) {
  PaperOptions o;
  o.table_joints = quick ? std::vector<int>{3, 4, 5, 6} : std::vector<int>{3, 4, 5, 6, 7};
  o.zfp_joints = {3, 4, 5, 6};
  // The steps of 5..40 degrees that divide the 180-degree range (both ends sampled).
  o.entropy_steps_deg = {5, 6, 9, 10, 12, 15, 18, 20, 30, 36};
  if (!quick) {
    o.roadmap_seeds.clear();
    for (uint64_t s = 1; s <= 20; ++s) o.roadmap_seeds.push_back(s);
  }
  return o;
}

Status PaperOptions::validate() const {
  if (out_dir.empty()) return Status::invalid_argument("--out: an output folder is required");
  if (threads < 0) return Status::invalid_argument("--threads must not be negative");
  for (const std::string& name : only) {
    if (std::find(kPaperSections.begin(), kPaperSections.end(), name) == kPaperSections.end()) {
      return Status::invalid_argument("--only: no section '" + name + "' (tables, entropy, slices, roadmap, zfp)");
    }
  }
  const auto joints_ok = [](int j) { return j >= 1 && j <= kMaxRank; };
  for (const int j : table_joints) {
    if (!joints_ok(j)) return Status::invalid_argument("table joints must lie in 1..8, not " + std::to_string(j));
  }
  for (const int j : zfp_joints) {
    if (!joints_ok(j)) return Status::invalid_argument("zfp joints must lie in 1..8, not " + std::to_string(j));
  }
  for (const int j : {entropy_joints, slice_joints, roadmap_joints}) {
    if (!joints_ok(j)) return Status::invalid_argument("joints must lie in 1..8, not " + std::to_string(j));
  }
  if (samples_per_joint < 2) return Status::invalid_argument("samples per joint must be at least 2");
  for (const double s : entropy_steps_deg) CSPZ_RETURN_IF_ERROR(samples_for_step(s).status());
  for (const auto* list : {&thresholds, &max_errors, &slice_thresholds}) {
    for (const double t : *list) {
      if (!(t > 0)) return Status::invalid_argument("thresholds and error bounds must be positive");
    }
  }
  if (anchors < 0) return Status::invalid_argument("anchors must not be negative");
  return Status::ok();
}

}  // namespace cspz::experiments
