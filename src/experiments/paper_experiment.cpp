#include "experiments/paper_experiment.h"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "experiments/inchworm_setup.h"
#include "experiments/plot_scripts.h"
#include "experiments/sections.h"

namespace cspz::detail {
namespace {

constexpr const char* kNoCodec =
    "the DCT codec (include/cspz/compressor.h, branch codec) is not in this build; rerun once it is";
constexpr const char* kNoZfp = "the codec's zfp benchmark (bench/codec_vs_zfp) is not in this build";

// What sections.json records of one section.
class SectionLog {
 public:
  explicit SectionLog(const ExperimentLog& log) : log_(log) {}

  Status run(const std::string& name, const std::function<Status()>& body) {
    log_(name + ": running");
    const auto t0 = std::chrono::steady_clock::now();
    const Status s = body();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!s.is_ok()) return s.with_context(name);
    sections_[name] = {{"status", "done"}, {"seconds", seconds}};
    return Status::ok();
  }
  void missing(const std::string& name, const std::string& why) {
    log_(name + ": not run: " + why);
    sections_[name] = {{"status", "missing"}, {"note", why}};
  }
  void note(const std::string& name, const std::string& text) { sections_[name]["note"] = text; }
  const nlohmann::json& sections() const { return sections_; }

 private:
  const ExperimentLog& log_;
  nlohmann::json sections_ = nlohmann::json::object();
};

Status write_json(const nlohmann::json& j, const std::string& path) {
  std::ofstream out(path, std::ios::trunc);
  out << j.dump(2) << "\n";
  out.flush();
  return out ? Status::ok() : Status::io_error(path + ": write failed");
}

nlohmann::json options_json(const PaperOptions& o) {
  return {{"table_joints", o.table_joints},       {"samples_per_joint", o.samples_per_joint},
          {"thresholds", o.thresholds},           {"max_errors", o.max_errors},
          {"figure6_threshold", o.figure6_threshold}, {"entropy_joints", o.entropy_joints},
          {"entropy_steps_deg", o.entropy_steps_deg}, {"slice_joints", o.slice_joints},
          {"slice_joint1_deg", o.slice_joint1_deg}, {"slice_thresholds", o.slice_thresholds},
          {"roadmap_joints", o.roadmap_joints},   {"anchors", o.anchors},
          {"roadmap_seeds", o.roadmap_seeds},     {"roadmap_max_error", o.roadmap_max_error}};
}

Status run_slices(const PaperOptions& options, const std::string& dir) {
  CSPZ_ASSIGN_OR_RETURN(const InchwormSetup setup, make_inchworm_setup(options.slice_joints, options.samples_per_joint));
  CSPZ_ASSIGN_OR_RETURN(const SampledSpace raw, sample_setup(setup, options.threads));
  const DataLevel levels[] = {{"raw", "", static_cast<int64_t>(raw.field.size() * sizeof(float)), &raw}};
  return write_slices(options, raw, levels, dir);
}

Status run_roadmap(const PaperOptions& options, const std::string& dir) {
  CSPZ_ASSIGN_OR_RETURN(const InchwormSetup setup, make_inchworm_setup(options.roadmap_joints, options.samples_per_joint));
  CSPZ_ASSIGN_OR_RETURN(const SampledSpace raw, sample_setup(setup, options.threads));
  return run_roadmap_section(options, setup, raw, nullptr, dir);
}

}  // namespace

Status run_paper_experiment(const PaperOptions& options, const ExperimentLog& log) {
  CSPZ_RETURN_IF_ERROR(options.validate());
  const std::string& dir = options.out_dir;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Status::io_error(dir + ": cannot create the folder: " + ec.message());

  SectionLog sections(log);
  sections.missing("tables", kNoCodec);
  CSPZ_RETURN_IF_ERROR(sections.run("entropy", [&] { return run_entropy_section(options, dir); }));
  CSPZ_RETURN_IF_ERROR(sections.run("slices", [&] { return run_slices(options, dir); }));
  sections.note("slices", std::string("raw data only: ") + kNoCodec);
  CSPZ_RETURN_IF_ERROR(sections.run("roadmap", [&] { return run_roadmap(options, dir); }));
  sections.note("roadmap", std::string("raw data only: ") + kNoCodec);
  sections.missing("zfp", kNoZfp);

  CSPZ_RETURN_IF_ERROR(
      write_json({{"options", options_json(options)}, {"sections", sections.sections()}}, dir + "/sections.json"));
  if (!options.plots) return Status::ok();
  log("plots: running experiments/paper_report.py");
  return run_plot_script("paper_report.py", {dir});
}

}  // namespace cspz::detail
