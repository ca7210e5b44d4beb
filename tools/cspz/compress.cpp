// cspz compress RAW.h5|X.npy|--robot inchworm --dof N|--urdf FILE ... -o MAP.cspz: the field with the tensor-train
// or the block DCT codec (doc/tt.md, doc/codec.md; by default the smaller), the mask with a mask
// scheme (doc/mask.md): from a file, any scheme (lossless by default); sampled from the robot,
// analytic (the robot is in the file).
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "command.h"
#include "cspz/compressor.h"
#include "cspz/container.h"
#include "cspz/map_file.h"
#include "cspz/mask.h"
#include "cspz/raw_io.h"
#include "cspz/robot.h"
#include "cspz/sampler.h"
#include "robot_flags.h"

namespace cspz::tool {
namespace {

constexpr const char* kCompressFooter = R"(Rate control (give at most one; default --max-error 1e-3):
  --max-error E      max |error| / max|field| <= E on every free voxel (verified per block)
  --max-abs-error A  max |error| <= A on every free voxel, in field units
  --rmse R           RMS error over free voxels / max|field| <= R
  --threshold T      the paper's knob: drop coefficients whose RMS contribution to their block
                     is below T/255 of max|field|, round the rest to multiples of that; 0.01 is
                     near lossless, 20 leaves little more than block means (no guarantee)
  --target-bytes N   the finest uniform step whose field blocks fit in N bytes (files only)
Field codec (--field-codec): tt, the tensor train of the whole grid (doc/tt.md); dct, the block DCT (doc/codec.md);
auto (the default) writes both and keeps the smaller field (tt on a tie), dct alone with --threshold or --block.
Without --block each DCT axis is one block. With a robot (--robot, or --urdf with --base, --tip and optionally --srdf,
--scene: as cspz sample) and --field-codec dct the space is sampled and compressed as a stream (normalisation: the
running max, doc/codec.md); tt and auto sample grids of up to 2^28 voxels in memory.
Fill (--fill): a raw file whose field_defined_at_forbidden attribute is 1 (doc/design.md; cspz sample sets it) keeps
its values at forbidden voxels, as a robot does; other files are filled biharmonically. An explicit --fill wins.
Output: the mask's errors (free space lost: free voxels decoded forbidden / free voxels; forbidden called free:
forbidden voxels decoded free / forbidden voxels) say "not measured" when the mask was never compared with a sampled
one (the analytic mask of a robot, exact by construction); --json gives mask_false_forbidden and mask_false_free,
null when not measured.)";

struct CompressArgs {
  std::string input;
  std::string output;
  RobotFlags robot;
  int64_t samples = 19;
  std::string field = "tau1";
  std::vector<int64_t> block;
  std::string field_codec = "auto";
  double threshold = 0, max_error = 0, max_abs_error = 0, rmse = 0, target_bytes = 0;
  double slope = 0.0;
  std::string norm = "2";
  double dead_zone = 0.5;
  std::string fill;  // empty: keep where the field is defined at forbidden voxels, else biharmonic
  std::string mask;  // empty: analytic with --robot, lossless for files
  std::vector<int64_t> mask_block;
  std::vector<int64_t> mask_tile;
  int64_t mask_budget = 0;
  double mask_tolerance = 0.0;
  int threads = 0;
  bool json = false;
};

Result<CompressOptions> options_from(const CompressArgs& a) {
  CompressOptions o;
  o.block_edge = a.block;
  o.slope = a.slope;
  CSPZ_ASSIGN_OR_RETURN(o.norm, parse_quantizer_norm(a.norm));
  o.dead_zone = a.dead_zone;
  // A file's default is settled once the file is read (run_compress).
  const std::string fill = !a.fill.empty() ? a.fill : (a.robot.given() ? "keep" : "biharmonic");
  if (fill == "keep") {
    o.fill.reset();
  } else {
    CSPZ_ASSIGN_OR_RETURN(o.fill, parse_fill_method(fill));
  }
  o.threads = a.threads;
  CSPZ_ASSIGN_OR_RETURN(o.codec, parse_field_codec(a.field_codec));
  return o;
}

Result<MaskOptions> mask_options_from(const CompressArgs& a) {
  MaskOptions o;
  CSPZ_ASSIGN_OR_RETURN(o.scheme,
                        mask_scheme_from_name(!a.mask.empty() ? a.mask : (a.robot.given() ? "analytic" : "lossless")));
  if (a.robot.given() && o.scheme != MaskScheme::kAnalytic) {
    return Status::invalid_argument("--mask " + a.mask +
                                    " needs the whole mask: sample to a file first (cspz sample), or use --mask "
                                    "analytic with --robot or --urdf");
  }
  if (a.mask_budget < 0) return Status::invalid_argument("--mask-budget must be positive");
  if (a.mask_tolerance < 0 || a.mask_tolerance >= 1)
    return Status::invalid_argument("--mask-tolerance must lie in [0, 1)");
  if ((a.mask_budget > 0 || a.mask_tolerance > 0) && o.scheme != MaskScheme::kConservative) {
    return Status::invalid_argument("--mask-budget and --mask-tolerance go with --mask conservative");
  }
  o.block_edge = a.mask_block;
  o.tile_edge = a.mask_tile;
  o.budget_bytes = a.mask_budget;
  o.max_free_loss = a.mask_tolerance;
  o.threads = a.threads;
  return o;
}

Status run_compress(const CompressArgs& a, const CompressOptions& options) {
  CSPZ_ASSIGN_OR_RETURN(const MaskOptions mask_options, mask_options_from(a));
  MapSummary map;
  std::optional<SrdfPairs> srdf;
  if (a.robot.given()) {
    CSPZ_ASSIGN_OR_RETURN(BuiltRobot robot, build_robot(a.robot));
    const std::unique_ptr<RobotModel>& model = robot.model;
    srdf = robot.srdf;
    if (srdf) print_note("compress", srdf_summary(a.robot.srdf, *srdf));
    if (a.samples < 2) return Status::invalid_argument("--samples must be at least 2");
    CSPZ_ASSIGN_OR_RETURN(const Grid grid, Grid::make(model->default_axes(a.samples)));
    SampleOptions so;
    CSPZ_ASSIGN_OR_RETURN(so.field, parse_field_kind(a.field));
    so.threads = a.threads;
    CSPZ_RETURN_IF_ERROR(validate_options(grid, options));
    CSPZ_ASSIGN_OR_RETURN(auto writer, ContainerWriter::create(a.output));
    CSPZ_ASSIGN_OR_RETURN(map, write_sampled_map(*model, grid, so, options, *writer, mask_options.block_edge));
  } else {
    if (a.input.empty())
      return Status::invalid_argument("give a raw file (RAW.h5 or X.npy), --robot inchworm or --urdf FILE");
    SampledSpace space;
    if (is_npy_path(a.input)) {
      CSPZ_ASSIGN_OR_RETURN(space, read_npy(a.input));
    } else {
      CSPZ_ASSIGN_OR_RETURN(space, read_raw(a.input));
    }
    CompressOptions file_options = options;
    if (a.fill.empty() && space.info.defined_at_forbidden) file_options.fill.reset();  // --fill keep
    CSPZ_RETURN_IF_ERROR(validate_options(space.grid, file_options));
    CSPZ_ASSIGN_OR_RETURN(auto writer, ContainerWriter::create(a.output));
    CSPZ_ASSIGN_OR_RETURN(map, write_map(space, file_options, mask_options, *writer));
  }
  const CompressResult& result = map.field;
  const MaskErrors& mask_errors = map.mask_errors;
  // The analytic mask of a robot's stream is never compared with a sampled mask.
  const bool measured = mask_errors.measured_voxels > 0;
  const CompressStats& s = result.stats;
  const double norm = result.params.normalisation > 0 ? result.params.normalisation : 1.0;
  if (a.json) {
    nlohmann::json j{{"output", a.output},
                     {"field_codec", result.codec},
                     {"field_bytes", s.payload_bytes},
                     {"blocks", s.blocks},
                     {"empty_blocks", s.empty_blocks},
                     {"raw_blocks", s.raw_blocks},
                     {"max_abs_free", s.max_abs_free},
                     {"max_abs_error", s.max_abs_error},
                     {"max_error", s.max_abs_error / norm},
                     {"rmse", s.rmse / norm},
                     {"mask", map.mask_codec},
                     {"mask_false_free", nullptr},
                     {"mask_false_forbidden", nullptr}};
    if (measured) {
      j["mask_false_free"] = mask_errors.false_free_fraction();
      j["mask_false_forbidden"] = mask_errors.false_forbidden_fraction();
    }
    if (!result.ranks.empty()) j["field_ranks"] = result.ranks;
    if (srdf) j["srdf"] = srdf_json(a.robot.srdf, *srdf);
    std::cout << j.dump() << "\n";
  } else {
    std::cout << a.output << ": field " << result.codec << ", " << s.payload_bytes << " bytes in " << s.blocks
              << " blocks, max error " << s.max_abs_error / norm << " (normalised), rmse " << s.rmse / norm << "; mask "
              << map.mask_codec;
    if (measured) {
      std::cout << ", free space lost " << mask_errors.false_forbidden_fraction() << ", forbidden called free "
                << mask_errors.false_free_fraction() << "\n";
    } else {
      std::cout << ", mask errors not measured\n";
    }
  }
  return Status::ok();
}

CommandRegistration reg{
    "compress", 20, [](CLI::App& root, int& exit_code) {
      auto a = std::make_shared<CompressArgs>();
      auto* cmd = root.add_subcommand("compress",
                                      "Compress a configuration space into a .cspz file (tt or block DCT field codec)");
      cmd->footer(kCompressFooter);
      cmd->add_option("input", a->input, "RAW.h5 (doc/design.md's layout) or X.npy; or use --robot or --urdf");
      cmd->add_option("-o,--output", a->output, "The .cspz file to write")->required();
      add_robot_flags(*cmd, a->robot, /*builtin=*/true);
      cmd->add_option("--samples", a->samples, "Samples per joint when sampling (default 19)");
      cmd->add_option("--field", a->field, "Field to sample: tau1, max-torque, effort (default tau1)");
      auto* t = cmd->add_option("--threshold", a->threshold, "The paper's threshold T (see below)");
      auto* e = cmd->add_option("--max-error", a->max_error, "Guaranteed normalised max error E");
      auto* ae = cmd->add_option("--max-abs-error", a->max_abs_error, "Guaranteed absolute max error A");
      auto* r = cmd->add_option("--rmse", a->rmse, "Guaranteed normalised RMS error R");
      auto* n = cmd->add_option("--target-bytes", a->target_bytes, "Field section size target N");
      for (auto* x : {t, e, ae, r, n}) {
        for (auto* y : {t, e, ae, r, n}) {
          if (x != y) x->excludes(y);
        }
      }
      cmd->add_option("--field-codec", a->field_codec, "Field codec: auto, tt, dct (default auto: the smaller)");
      cmd->add_option("--block", a->block,
                      "Block edge in [1, samples], one for all axes or one per axis (default: whole axes)")
          ->delimiter(',');
      cmd->add_option("--slope", a->slope, "Quantiser slope: Q(k) = step (1 + slope ||k||_p) (default 0)");
      cmd->add_option("--norm", a->norm, "Frequency norm p of the quantiser: 1, 2, inf (default 2)");
      cmd->add_option("--dead-zone", a->dead_zone, "|c|/Q(k) below this rounds to 0 (default 0.5: plain rounding)");
      cmd->add_option(
          "--fill", a->fill,
          std::string("Fill of forbidden voxels: ") + fill_method_names() +
              "; or keep: code the values given at forbidden voxels (default: keep with --robot or --urdf, whose "
              "field is defined everywhere, and for files that say their field is defined there, as "
              "cspz sample writes them; biharmonic for other files)");
      cmd->add_option("--mask", a->mask,
                      "Mask scheme: lossless, conservative, hull, analytic (default: lossless for files, analytic with "
                      "--robot or --urdf)");
      cmd->add_option("--mask-block", a->mask_block,
                      "Mask block edge, one for all axes or one per axis (default: doc/mask.md); with a robot the "
                      "analytic mask's blocks, which a reader evaluates whole")
          ->delimiter(',');
      cmd->add_option("--mask-tile", a->mask_tile,
                      "lossless: the edge of the tiles a reader decodes alone, one for all axes or one per axis "
                      "(default: the largest cube of even edge and at most 16384 voxels; larger tiles code "
                      "smaller, smaller ones answer a first query sooner)")
          ->delimiter(',');
      cmd->add_option("--mask-budget", a->mask_budget, "conservative: the most bytes the mask blocks may take");
      cmd->add_option("--mask-tolerance", a->mask_tolerance,
                      "conservative: the largest fraction of free space that may be called forbidden");
      cmd->add_option("--threads", a->threads, "Worker threads (default 0: every core)");
      cmd->add_flag("--json", a->json, "Print the result as JSON");
      cmd->callback([a, t, e, ae, r, n, &exit_code] {
        Status st;
        auto o = options_from(*a);
        if (!o.is_ok()) {
          st = o.status();
        } else {
          CompressOptions opts = *o;
          if (t->count()) opts.rate = {RateMode::kThreshold, a->threshold};
          if (e->count()) opts.rate = {RateMode::kMaxError, a->max_error};
          if (ae->count()) opts.rate = {RateMode::kMaxAbsError, a->max_abs_error};
          if (r->count()) opts.rate = {RateMode::kRmse, a->rmse};
          if (n->count()) opts.rate = {RateMode::kTargetBytes, a->target_bytes};
          st = run_compress(*a, opts);
        }
        exit_code = finish("compress", st);
      });
    }};

}  // namespace
}  // namespace cspz::tool
