#include "experiments/paper_experiment.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "experiments/compressed_map.h"
#include "experiments/csv_table.h"
#include "experiments/inchworm_setup.h"
#include "experiments/plot_scripts.h"
#include "experiments/sections.h"

namespace cspz::experiments {
namespace {

// What sections.json records of one section.
class SectionLog {
 public:
  SectionLog(const ExperimentLog& log, const std::vector<std::string>& only) : log_(log), only_(only) {}

  // Runs the section unless options.only leaves it out.
  Status run(const std::string& name, const std::function<Status()>& body) {
    if (!only_.empty() && std::find(only_.begin(), only_.end(), name) == only_.end()) {
      sections_[name] = {{"status", "skipped"}, {"note", "not asked for (--only)"}};
      return Status::ok();
    }
    log_(name + ": running");
    const auto t0 = std::chrono::steady_clock::now();
    const Status s = body();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!s.is_ok()) return s.with_context(name);
    sections_[name] = {{"status", "done"}, {"seconds", seconds}};
    return Status::ok();
  }
  const nlohmann::json& sections() const { return sections_; }

 private:
  const ExperimentLog& log_;
  const std::vector<std::string>& only_;
  nlohmann::json sections_ = nlohmann::json::object();
};

Status write_json(const nlohmann::json& j, const std::string& path) {
  std::ofstream out(path, std::ios::trunc);
  out << j.dump(2) << "\n";
  out.flush();
  return out ? Status::ok() : Status::io_error(path + ": write failed");
}

nlohmann::json options_json(const PaperOptions& o) {
  return {{"table_joints", o.table_joints},
          {"samples_per_joint", o.samples_per_joint},
          {"thresholds", o.thresholds},
          {"max_errors", o.max_errors},
          {"figure6_threshold", o.figure6_threshold},
          {"stream_above_voxels", o.stream_above_voxels},
          {"zfp_joints", o.zfp_joints},
          {"entropy_joints", o.entropy_joints},
          {"entropy_steps_deg", o.entropy_steps_deg},
          {"slice_joints", o.slice_joints},
          {"slice_joint1_deg", o.slice_joint1_deg},
          {"slice_thresholds", o.slice_thresholds},
          {"roadmap_joints", o.roadmap_joints},
          {"anchors", o.anchors},
          {"roadmap_seeds", o.roadmap_seeds},
          {"roadmap_max_error", o.roadmap_max_error}};
}

Status run_tables(const PaperOptions& options, const ExperimentLog& log, const std::string& dir) {
  CsvTable table(compression_columns());
  for (const int joints : options.table_joints) {
    log("tables: " + std::to_string(joints) + " joints");
    CSPZ_ASSIGN_OR_RETURN(const InchwormSetup setup, make_inchworm_setup(joints, options.samples_per_joint));
    if (setup.grid.size() > options.stream_above_voxels) {
      CSPZ_RETURN_IF_ERROR(add_streamed_compression_rows(options, setup, log, &table));
      continue;
    }
    CSPZ_ASSIGN_OR_RETURN(const SampledSpace raw, sample_setup(setup, options.threads));
    CSPZ_RETURN_IF_ERROR(add_compression_rows(options, raw, &table));
  }
  return table.write(dir + "/compression.csv");
}

Status run_slices(const PaperOptions& options, const std::string& dir) {
  CSPZ_ASSIGN_OR_RETURN(const InchwormSetup setup,
                        make_inchworm_setup(options.slice_joints, options.samples_per_joint));
  CSPZ_ASSIGN_OR_RETURN(const SampledSpace raw, sample_setup(setup, options.threads));
  std::vector<SampledSpace> restored;
  std::vector<int64_t> bytes;
  CSPZ_ASSIGN_OR_RETURN(const EncodedMask mask, encode_experiment_mask(raw));
  for (const double t : options.slice_thresholds) {
    CSPZ_ASSIGN_OR_RETURN(const CompressedMap map, compress_to_memory(raw, mask, {RateMode::kThreshold, t},
                                                                      FieldLayout::kWholeAxes, options.threads));
    CSPZ_ASSIGN_OR_RETURN(SampledSpace s, decode_whole(map));
    restored.push_back(std::move(s));
    bytes.push_back(static_cast<int64_t>(map.file.size()));
  }
  std::vector<DataLevel> levels{{"raw", "", static_cast<int64_t>(raw.field.size() * sizeof(float)), &raw}};
  for (size_t i = 0; i < restored.size(); ++i) {
    const RateControl rate{RateMode::kThreshold, options.slice_thresholds[i]};
    levels.push_back({"T=" + cell(rate.value), rate_text(rate), bytes[i], &restored[i]});
  }
  return write_slices(options, raw, levels, dir);
}

Status run_roadmap(const PaperOptions& options, const std::string& dir) {
  CSPZ_ASSIGN_OR_RETURN(const InchwormSetup setup,
                        make_inchworm_setup(options.roadmap_joints, options.samples_per_joint));
  CSPZ_ASSIGN_OR_RETURN(const SampledSpace raw, sample_setup(setup, options.threads));
  const RateControl rate{RateMode::kMaxError, options.roadmap_max_error};
  CSPZ_ASSIGN_OR_RETURN(const EncodedMask mask, encode_experiment_mask(raw));
  CSPZ_ASSIGN_OR_RETURN(const CompressedMap map,
                        compress_to_memory(raw, mask, rate, FieldLayout::kBlocks8, options.threads));
  CSPZ_ASSIGN_OR_RETURN(const auto reader, open_map(map));
  const RestoredView restored{rate_text(rate), static_cast<int64_t>(map.file.size()), reader.get()};
  return run_roadmap_section(options, setup, raw, restored, dir);
}

}  // namespace

Status run_paper_experiment(const PaperOptions& options, const ExperimentLog& log) {
  CSPZ_RETURN_IF_ERROR(options.validate());
  const std::string& dir = options.out_dir;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Status::io_error(dir + ": cannot create the folder: " + ec.message());

  SectionLog sections(log, options.only);
  CSPZ_RETURN_IF_ERROR(sections.run("tables", [&] { return run_tables(options, log, dir); }));
  CSPZ_RETURN_IF_ERROR(sections.run("entropy", [&] { return run_entropy_section(options, dir); }));
  CSPZ_RETURN_IF_ERROR(sections.run("slices", [&] { return run_slices(options, dir); }));
  CSPZ_RETURN_IF_ERROR(sections.run("roadmap", [&] { return run_roadmap(options, dir); }));
  CSPZ_RETURN_IF_ERROR(sections.run("zfp", [&] { return run_zfp_section(options, log, dir); }));

  CSPZ_RETURN_IF_ERROR(
      write_json({{"options", options_json(options)}, {"sections", sections.sections()}}, dir + "/sections.json"));
  if (!options.plots) return Status::ok();
  log("plots: running experiments/paper_report.py");
  return run_plot_script("paper_report.py", {dir});
}

}  // namespace cspz::experiments
