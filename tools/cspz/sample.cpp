// cspz sample: sample a robot's configuration space into a raw HDF5 file, streaming blocks.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "command.h"
#include "cspz/raw_io.h"
#include "cspz/robot.h"
#include "cspz/sampler.h"
#include "degenerate_space.h"
#include "robot_flags.h"

namespace cspz::tool {
namespace {

constexpr const char* kSampleFooter = R"(Robots: --robot inchworm --dof N (the climber of doc/design.md, N = 1..8), or
--urdf FILE --base LINK --tip LINK (a serial chain of revolute/continuous/fixed joints; joint
ranges from the URDF limits, continuous joints -180..180; gravity torques by KDL, collisions
by FCL on sphere/box/cylinder shapes and on meshes (STL, DAE, ...: package://NAME/... read
from --package-path DIR/NAME/..., the URDF's scale applied, the triangles carried in the file);
--allow-pair A,B never checks links A and B; --srdf FILE
never checks the SRDF's disable_collisions pairs whose links are on the chain, and says on
stderr how many others it ignored and why; doc/robots.md).
Grid: --samples K per joint (default 19: 10 degree steps over -90..90), both ends of every
range sampled. --step DEG instead gives each joint the fewest samples whose spacing is at most
DEG: samples = ceil(range / DEG) + 1 (180 degrees at --step 40: 6 samples, 36 degrees apart).
Fields: tau1 (the signed holding torque at joint 1, or at --torque-joint; default: the first
joint whose gravity torque is not identically zero), max-torque (max |tau_i|), effort
(sum tau_i^2).
Scene: --scene FILE (JSON, doc/scene.md; for URDF robots in the base's x-z plane, z up);
default: for the inchworm the truss x < 0 and the box x in [0, 0.08], y in [0.20, 0.24], for
URDF robots no obstacles. The file's robot model records the scene.
Warning: when more than 99% of the space is forbidden (or none of it), stderr says so and names
the pairs or scene objects that touch in most forbidden configurations (of 2000 random grid
samples); --json carries it as "warning".
The output is identical for any --threads. Exit status: 0 written; 2 bad usage or input
(nothing is written); 1 other failure.)";

struct SampleArgs {
  RobotFlags robot;
  int64_t samples = 0;  // 0: not given
  double step = 0;      // 0: not given
  std::string field = "tau1";
  int threads = 0;
  std::string output;
  bool json = false;
};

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
  CSPZ_ASSIGN_OR_RETURN(BuiltRobot robot, build_robot(a.robot));
  const std::unique_ptr<RobotModel>& model = robot.model;
  CSPZ_ASSIGN_OR_RETURN(const Grid grid, build_grid(a, *model));
  if (robot.srdf) print_note("sample", srdf_summary(a.robot.srdf, *robot.srdf));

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
              {"scene", nlohmann::json::parse(model->scene().to_json())},
              {"seconds", seconds},
              {"warning", nullptr}};
  if (robot.srdf) (*summary)["srdf"] = srdf_json(a.robot.srdf, *robot.srdf);
  if (auto w = degenerate_space_warning(*model, grid, consumer.forbidden(), a.threads)) {
    print_note("sample", "warning: " + (*w)["message"].get<std::string>());
    (*summary)["warning"] = std::move(*w);
  }
  return Status::ok();
}

CommandRegistration reg{
    "sample", 10, [](CLI::App& root, int& exit_code) {
      auto* cmd = root.add_subcommand("sample", "Sample a robot's configuration space into a raw HDF5 file");
      cmd->footer(kSampleFooter);
      auto a = std::make_shared<SampleArgs>();
      add_robot_flags(*cmd, a->robot, /*builtin=*/true);
      cmd->add_option("--samples", a->samples, "Samples per joint, >= 2 (default 19)");
      cmd->add_option("--step", a->step, "Largest spacing between samples, degrees (instead of --samples)");
      cmd->add_option("--field", a->field, "tau1, max-torque or effort")->capture_default_str();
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
          std::printf("wrote %s: %lld configurations, %.4f%% forbidden, field %s (%s), scene: %s, %.2f s\n",
                      a->output.c_str(), static_cast<long long>(summary["configurations"].get<int64_t>()),
                      100.0 * summary["forbidden_fraction"].get<double>(), summary["field"].get<std::string>().c_str(),
                      summary["unit"].get<std::string>().c_str(),
                      Scene::from_json(summary["scene"].dump()).value().describe().c_str(),
                      summary["seconds"].get<double>());
        }
        exit_code = 0;
      });
    }};

}  // namespace
}  // namespace cspz::tool
