// TT-cross (src/codec/tt_cross.h) on the inchworm's tau1 at grid steps the sampler cannot
// enumerate: build time, evaluations of the model, bond ranks, and the largest error against the
// model itself, on every voxel where the grid is small enough and at random voxels otherwise.
//
//   build/release/bench/cspz_tt_cross_bench [--dofs 6,7] [--samples 19,37,91,181] [--check 1000000]
//
// The model is evaluated on every core (one evaluator per thread); `--check` random voxels are
// evaluated again for the check (the whole grid when it has at most that many voxels).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "codec/tt_cross.h"
#include "core/parallel_for.h"
#include "core/thread_count.h"
#include "cspz/robot.h"
#include "cspz/scene.h"

namespace {

using namespace cspz;

std::vector<int> parse_list(const std::string& s) {
  std::vector<int> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');) out.push_back(std::stoi(item));
  return out;
}

// The model's tau1 at voxels, on every core, one evaluator per piece.
class ModelSampler {
 public:
  ModelSampler(const RobotModel& model, const Grid& grid) : grid_(grid) {
    const int threads = detail::threads_to_use(0);
    for (int t = 0; t < threads; ++t) evaluators_.push_back(model.make_evaluator(FieldKind::kTau1));
  }
  Status operator()(std::span<const Coord> voxels, std::span<double> values) {
    const auto pieces = static_cast<int64_t>(evaluators_.size());
    const auto n = static_cast<int64_t>(voxels.size());
    return detail::parallel_for(pieces, static_cast<int>(pieces), [&](int64_t p) -> Status {
      std::vector<double> deg(static_cast<size_t>(grid_.rank()));
      ConfigEvaluator& ev = *evaluators_[static_cast<size_t>(p)];
      for (int64_t i = p * n / pieces; i < (p + 1) * n / pieces; ++i) {
        grid_.angles_of(voxels[static_cast<size_t>(i)], deg);
        bool forbidden = false;
        CSPZ_RETURN_IF_ERROR(ev.evaluate(deg, &values[static_cast<size_t>(i)], &forbidden));
      }
      return Status::ok();
    });
  }

 private:
  const Grid& grid_;
  std::vector<std::unique_ptr<ConfigEvaluator>> evaluators_;
};

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> dofs{6, 7}, samples{19, 37, 91, 181};
  int64_t check = 1000000;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--dofs") {
      dofs = parse_list(argv[i + 1]);
    } else if (flag == "--samples") {
      samples = parse_list(argv[i + 1]);
    } else if (flag == "--check") {
      check = std::stoll(argv[i + 1]);
    } else {
      std::fprintf(stderr, "usage: %s [--dofs 6,7] [--samples 19,37,91,181] [--check 1000000]\n", argv[0]);
      return 2;
    }
  }
  std::printf(
      "| joints | samples (step) | voxels | build s | evaluations | sweeps | bond ranks | TT numbers | voxels checked "
      "| max error / max abs |\n");
  std::printf("|---|---|---:|---:|---:|---:|---|---:|---:|---:|\n");
  for (int dof : dofs) {
    InchwormParams p;
    p.links = dof;
    const auto model = make_inchworm(p, Scene::default_scene()).value();
    for (int s : samples) {
      const Grid grid = Grid::make(model->default_axes(s)).value();
      ModelSampler sampler(*model, grid);
      detail::TtCrossOptions options;
      options.tolerance = 1e-7;
      const auto t0 = std::chrono::steady_clock::now();
      const Result<detail::TtCrossResult> r = detail::tt_cross(
          dof, grid.shape(), [&](std::span<const Coord> v, std::span<double> out) { return sampler(v, out); }, options);
      const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (!r.is_ok()) {
        std::fprintf(stderr, "%s\n", r.status().to_string().c_str());
        return 1;
      }
      // The check: every voxel, or `check` uniformly random ones.
      const bool whole = grid.size() <= check;
      const int64_t n = whole ? grid.size() : check;
      std::vector<Coord> voxels(static_cast<size_t>(n));
      std::mt19937_64 rng(7);
      for (int64_t i = 0; i < n; ++i) {
        if (whole) {
          voxels[static_cast<size_t>(i)] = grid.voxel_of(i);
        } else {
          for (int a = 0; a < dof; ++a)
            voxels[static_cast<size_t>(i)][a] = static_cast<int64_t>(rng() % static_cast<uint64_t>(s));
        }
      }
      std::vector<double> truth(voxels.size());
      if (!sampler(voxels, truth).is_ok()) return 1;
      const detail::TtView view = r->cores.view();
      double worst = 0.0, largest = 0.0;
      for (size_t i = 0; i < voxels.size(); ++i) {
        worst = std::max(worst, std::abs(detail::tt_product(view, voxels[i]) - truth[i]));
        largest = std::max(largest, std::abs(truth[i]));
      }
      std::string bonds;
      for (int k = 1; k < dof; ++k) bonds += (k > 1 ? "," : "") + std::to_string(r->cores.bond[k]);
      std::printf("| %d | %d (%.3g deg) | %.3g | %.2f | %lld | %d | %s | %lld | %lld%s | %.2e |\n", dof, s,
                  (grid.axis(0).max_deg - grid.axis(0).min_deg) / (s - 1), static_cast<double>(grid.size()), secs,
                  static_cast<long long>(r->evaluations), r->sweeps, bonds.c_str(),
                  static_cast<long long>(r->cores.parameters()), static_cast<long long>(n), whole ? " (all)" : "",
                  worst / largest);
      std::fflush(stdout);
    }
  }
  return 0;
}
