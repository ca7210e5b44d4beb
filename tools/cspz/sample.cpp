// cspz sample: sample a robot's configuration space into a raw HDF5 file, streaming blocks.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "command.h"
#include "cspz/raw_io.h"
#include "cspz/robot.h"
#include "cspz/sampler.h"

namespace cspz::tool {
namespace {

constexpr const char* kSampleFooter = R"(Robots: --robot inchworm --dof N (the climber of doc/design.md, N = 1..8), or
--urdf FILE --base LINK --tip LINK (a serial chain of revolute/continuous/fixed joints; joint
ranges from the URDF limits, continuous joints -180..180; gravity torques by KDL, collisions
by FCL on sphere/box/cylinder shapes; --allow-pair A,B never checks links A and B).
Grid: --samples K per joint (default 19: 10 degree steps over -90..90), both ends of every
range sampled. --step DEG instead gives each joint the fewest samples whose spacing is at most
DEG: samples = ceil(range / DEG) + 1 (180 degrees at --step 40: 6 samples, 36 degrees apart).
Fields: tau1 (the signed holding torque at joint 1, or at --torque-joint; default: the first
joint whose gravity torque is not identically zero), max-torque (max |tau_i|), effort
(sum tau_i^2).
Scene: --scene FILE (JSON, doc/scene.md); default: the truss x < 0 and the box
x in [0, 0.08], y in [0.20, 0.24] (for URDF robots: the base's x-z plane, z up).
The output is identical for any --threads. Exit status: 0 written; 2 bad usage or input
(nothing is written); 1 other failure.)";

struct SampleArgs {
  std::string robot;
  int dof = 6;
  std::string urdf;
  std::string base;
  std::string tip;
  std::string torque_joint;
  std::vector<std::string> allow_pairs;
  int64_t samples = 0;  // 0: not given
  double step = 0;      // 0: not given
  std::string field = "tau1";
  std::string scene;
  int threads = 0;
  std::string output;
  bool json = false;
};

Result<std::string> read_text_file(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::not_found("cannot read " + what + " " + path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

Result<std::unique_ptr<RobotModel>> build_model(const SampleArgs& a, const Scene& scene) {
  if (a.robot.empty() == a.urdf.empty()) return Status::invalid_argument("give exactly one of --robot and --urdf");
  if (!a.robot.empty()) {
    if (a.robot != "inchworm")
      return Status::invalid_argument("--robot " + a.robot + ": the built-in robot is 'inchworm'");
    if (!a.base.empty() || !a.tip.empty() || !a.torque_joint.empty() || !a.allow_pairs.empty()) {
      return Status::invalid_argument("--base, --tip, --torque-joint and --allow-pair need --urdf");
    }
    InchwormParams p;
    p.links = a.dof;
    Result<std::unique_ptr<RobotModel>> m = make_inchworm(p, scene);
    if (!m.is_ok()) return m.status().with_context("--dof " + std::to_string(a.dof));
    return m;
  }
  if (a.base.empty() || a.tip.empty()) return Status::invalid_argument("--urdf needs --base LINK and --tip LINK");
  UrdfRobotSpec spec;
  CSPZ_ASSIGN_OR_RETURN(spec.urdf_text, read_text_file(a.urdf, "URDF file"));
  spec.base_link = a.base;
  spec.tip_link = a.tip;
  spec.torque_joint = a.torque_joint;
  spec.scene = scene;
  for (const std::string& pair : a.allow_pairs) {
    const size_t comma = pair.find(',');
    if (comma == std::string::npos || comma == 0 || comma + 1 == pair.size() ||
        pair.find(',', comma + 1) != std::string::npos) {
      return Status::invalid_argument("--allow-pair " + pair + ": expected LINK,LINK");
    }
    spec.allowed_pairs.emplace_back(pair.substr(0, comma), pair.substr(comma + 1));
  }
  Result<std::unique_ptr<RobotModel>> m = make_urdf_robot(spec);
  if (!m.is_ok()) return m.status().with_context(a.urdf);
  return m;
}

Result<Grid> build_grid(const SampleArgs& a, const RobotModel& model) {
  if (a.samples != 0 && a.step != 0) return Status::invalid_argument("give --samples or --step, not both");
  if (a.samples == 0 && a.step == 0) return Grid::make(model.default_axes(19));
  if (a.samples != 0) {
    if (a.samples < 2) {
      return Status::invalid_argument("--samples " + std::to_string(a.samples) +
                                      ": a joint needs at least 2 samples (both ends of its range)");
    }
    return Grid::make(model.default_axes(a.samples));
  }
  if (!(a.step > 0) || !std::isfinite(a.step))
    return Status::invalid_argument("--step must be a positive number of degrees");
  std::vector<Axis> axes = model.default_axes(2);
  for (Axis& ax : axes) {
    // The fewest samples whose spacing is at most the step; the tolerance keeps 180 / 10 at 19.
    const double intervals = std::ceil((ax.max_deg - ax.min_deg) / a.step - 1e-9);
    if (intervals > 1e9) return Status::invalid_argument("--step is too small for the joint ranges");
    ax.samples = std::max<int64_t>(2, static_cast<int64_t>(intervals) + 1);
  }
  return Grid::make(axes);
}

// Streams blocks into the HDF5 writer, counting forbidden voxels.
class RawFileConsumer final : public BlockConsumer {
 public:
  explicit RawFileConsumer(RawWriter& writer) : writer_(writer) {}
  Status consume(int64_t, const IndexBox& box, std::span<const float> field,
                 std::span<const uint8_t> forbidden) override {
    for (uint8_t f : forbidden) forbidden_ += f;
    return writer_.write_box(box, field, forbidden);
  }
  int64_t forbidden() const { return forbidden_; }

 private:
  RawWriter& writer_;
  int64_t forbidden_ = 0;
};

Status run_sample(const SampleArgs& a, nlohmann::json* summary) {
  if (a.output.empty()) return Status::invalid_argument("-o RAW.h5 is required");
  if (a.threads < 0) return Status::invalid_argument("--threads must not be negative");
  CSPZ_ASSIGN_OR_RETURN(const FieldKind kind, parse_field_kind(a.field));
  Scene scene = Scene::default_scene();
  if (!a.scene.empty()) {
    CSPZ_ASSIGN_OR_RETURN(scene, load_scene_file(a.scene));
  }
  CSPZ_ASSIGN_OR_RETURN(auto model, build_model(a, scene));
  CSPZ_ASSIGN_OR_RETURN(const Grid grid, build_grid(a, *model));

  const auto start = std::chrono::steady_clock::now();
  CSPZ_ASSIGN_OR_RETURN(auto writer, RawWriter::create(a.output, grid, field_info_for(kind), model->to_json()));
  RawFileConsumer consumer(*writer);
  SampleOptions options;
  options.field = kind;
  options.threads = a.threads;
  if (stderr_is_terminal()) {
    options.progress = [](int64_t done, int64_t total) {
      std::fprintf(stderr, "\rcspz sample: %5.1f%% of %lld configurations", 100.0 * done / total,
                   static_cast<long long>(total));
      if (done == total) std::fprintf(stderr, "\n");
    };
  }
  CSPZ_RETURN_IF_ERROR(sample_space(*model, grid, sampling_tiling(grid), options, consumer));
  CSPZ_RETURN_IF_ERROR(writer->commit());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  nlohmann::json samples = nlohmann::json::array();
  for (const Axis& ax : grid.axes()) samples.push_back(ax.samples);
  *summary = {{"output", a.output},
              {"robot", nlohmann::json::parse(model->to_json()).at("model")},
              {"joints", grid.rank()},
              {"samples", samples},
              {"configurations", grid.size()},
              {"forbidden", consumer.forbidden()},
              {"forbidden_fraction", static_cast<double>(consumer.forbidden()) / static_cast<double>(grid.size())},
              {"field", field_kind_name(kind)},
              {"unit", field_info_for(kind).unit},
              {"seconds", seconds}};
  return Status::ok();
}

CommandRegistration reg{
    "sample", 10, [](CLI::App& root, int& exit_code) {
      auto* cmd = root.add_subcommand("sample", "Sample a robot's configuration space into a raw HDF5 file");
      cmd->footer(kSampleFooter);
      auto a = std::make_shared<SampleArgs>();
      cmd->add_option("--robot", a->robot, "Built-in robot: inchworm");
      cmd->add_option("--dof", a->dof, "Inchworm joints, 1..8 (the paper: 3..7)")->capture_default_str();
      cmd->add_option("--urdf", a->urdf, "URDF file of a serial robot");
      cmd->add_option("--base", a->base, "URDF: the chain's base link (fixed)");
      cmd->add_option("--tip", a->tip, "URDF: the chain's tip link");
      cmd->add_option("--torque-joint", a->torque_joint, "URDF: the joint whose torque is tau1");
      cmd->add_option("--allow-pair", a->allow_pairs, "URDF: LINK,LINK never checked for collision (repeatable)");
      cmd->add_option("--samples", a->samples, "Samples per joint, >= 2 (default 19)");
      cmd->add_option("--step", a->step, "Largest spacing between samples, degrees (instead of --samples)");
      cmd->add_option("--field", a->field, "tau1, max-torque or effort")->capture_default_str();
      cmd->add_option("--scene", a->scene, "Scene JSON file (doc/scene.md)");
      cmd->add_option("--threads", a->threads, "Worker threads (0: one per core)")->capture_default_str();
      cmd->add_option("-o,--output", a->output, "Output raw HDF5 file");
      cmd->add_flag("--json", a->json, "Print a JSON summary on stdout");
      cmd->callback([&exit_code, a] {
        nlohmann::json summary;
        const Status st = run_sample(*a, &summary);
        if (!st.is_ok()) {
          print_error("sample", st.message());
          exit_code = exit_code_for(st);
          return;
        }
        if (a->json) {
          std::cout << summary.dump(2) << "\n";
        } else {
          std::printf("wrote %s: %lld configurations, %.4f%% forbidden, field %s (%s), %.2f s\n", a->output.c_str(),
                      static_cast<long long>(summary["configurations"].get<int64_t>()),
                      100.0 * summary["forbidden_fraction"].get<double>(), summary["field"].get<std::string>().c_str(),
                      summary["unit"].get<std::string>().c_str(), summary["seconds"].get<double>());
        }
        exit_code = 0;
      });
    }};

}  // namespace
}  // namespace cspz::tool
