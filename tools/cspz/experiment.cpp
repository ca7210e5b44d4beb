// cspz experiment: the paper's experiments end to end (`paper`), and the picture of a planned
// motion (`motion`, used by scripts/main-job.sh).
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include "command.h"
#include "experiments/motion_figure.h"
#include "experiments/paper_experiment.h"

namespace cspz::tool {
namespace {

constexpr const char* kPaperFooter =
    R"(Writes CSV files, PNG plots and report.md into --out: Tables 1 and 2 (compressed bytes and
normalised MSE for 3..7 joints, thresholds 0.01..20 and --max-error 1e-2..1e-4), error against
joints (Figure 6), entropy against resolution (Figure 4), slices of the 3-joint map (Figure 3),
the roadmap on raw and restored data (Figure 7), and the comparison with zfp.
--quick stops at 6 joints and plans one seed; without it the 7-joint map streams through and
the roadmap runs for seeds 1..20; --seeds N plans seeds 1..N either way. Plots need python3
with matplotlib (scripts/install-deps.sh).)";

struct PaperArgs {
  std::string out;
  bool quick = false;
  int threads = 0;
  bool no_plots = false;
  int seeds = 0;  // 0: the mode's default
  std::vector<std::string> only;
};

struct MotionArgs {
  std::string plan;
  std::string out;
};

int run_paper(const PaperArgs& args) {
  experiments::PaperOptions options = experiments::PaperOptions::paper(args.quick);
  options.out_dir = args.out;
  options.threads = args.threads;
  options.plots = !args.no_plots;
  options.only = args.only;
  if (args.seeds > 0) {
    options.roadmap_seeds.clear();
    for (int seed = 1; seed <= args.seeds; ++seed) options.roadmap_seeds.push_back(static_cast<uint64_t>(seed));
  }
  const bool progress = stderr_is_terminal();
  const Status s = experiments::run_paper_experiment(options, [progress](const std::string& line) {
    if (progress) std::cerr << "cspz experiment: " << line << "\n";
  });
  if (!s.is_ok()) return finish("experiment", s);
  std::cout << args.out << "/report.md\n";
  return 0;
}

int run_motion(const MotionArgs& args) {
  std::string text;
  if (args.plan == "-") {
    text.assign(std::istreambuf_iterator<char>(std::cin), {});
  } else {
    std::ifstream in(args.plan);
    if (!in) {
      print_error("experiment", args.plan + ": cannot open the file");
      return 2;
    }
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  const Status s = experiments::write_motion_figure(text, args.out, /*plots=*/true);
  if (!s.is_ok()) return finish("experiment", s.with_context(args.plan));
  std::cout << args.out << "/motion.png\n";
  return 0;
}

CommandRegistration registration{
    "experiment", 90, [](CLI::App& root, int& exit_code) {
      CLI::App* cmd = root.add_subcommand("experiment", "Rerun the paper's experiments; draw planned motions");
      cmd->require_subcommand(1);

      auto paper = std::make_shared<PaperArgs>();
      CLI::App* p = cmd->add_subcommand("paper", "The paper's tables and figures as CSV, PNG and report.md");
      p->footer(kPaperFooter);
      p->add_option("--out", paper->out, "output folder (created when missing)")->required();
      p->add_flag("--quick", paper->quick, "stop at 6 joints, one roadmap seed (a few minutes)");
      p->add_option("--threads", paper->threads, "sampling and compression threads (0: one per core)")
          ->capture_default_str()
          ->check(CLI::NonNegativeNumber);
      p->add_option("--seeds", paper->seeds, "plan the roadmap for seeds 1..N (default: 1 with --quick, else 20)")
          ->check(CLI::Range(1, 10000));
      p->add_option("--only", paper->only, "run only these sections: tables, entropy, slices, roadmap, zfp")
          ->delimiter(',');
      p->add_flag("--no-plots", paper->no_plots, "write the CSV files only (no python3 run)");
      p->callback([paper, &exit_code] { exit_code = run_paper(*paper); });

      auto motion = std::make_shared<MotionArgs>();
      CLI::App* m = cmd->add_subcommand("motion", "Draw a `cspz plan --json` path as inchworm poses (motion.png)");
      m->footer(
          "Draws the default inchworm (doc/design.md) with as many links as the path has joints, in the\n"
          "default scene, and writes motion_poses.csv, motion.png and report.md into --out.");
      m->add_option("plan", motion->plan, "PLAN.json from `cspz plan --json` (- for stdin)")->required();
      m->add_option("--out", motion->out, "output folder (created when missing)")->required();
      m->callback([motion, &exit_code] { exit_code = run_motion(*motion); });
    }};

}  // namespace
}  // namespace cspz::tool
