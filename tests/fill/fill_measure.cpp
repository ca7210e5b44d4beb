// A measurement, not a test: how cheap each fill makes the mixed blocks of a space, judged by
// the orthonormal DCT-II of each filled block (FFTW's REDFT10, scaled), with the paper's
// neighbour fill as the peer. Usage:
//   fill_measure synthetic RANK EDGE BLOCK   a smooth field, a nonconvex forbidden region
//   fill_measure inchworm JOINTS BLOCK       the default inchworm map (19 samples a joint)
#include <fftw3.h>

#include <time.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "cspz/field.h"
#include "cspz/fill.h"
#include "cspz/robot.h"
#include "cspz/sampler.h"

namespace {

using cspz::Coord;

constexpr int kMethods = 5;  // "zero" (forbidden voxels set to 0), then the FillMethods
const char* const kNames[kMethods] = {"zero", "mean", "neighbour", "harmonic", "biharmonic"};

struct Totals {
  double high_energy = 0.0;                      // sum of c_k^2 over k with 2 k_a >= n_a on some axis
  int64_t nonzero_coarse = 0, nonzero_fine = 0;  // |c| >= step/2 at two steps
  double bits_coarse = 0.0, bits_fine = 0.0;     // sum of log2(1 + |round(c / step)|)
  double seconds = 0.0;
  int64_t iterations = 0, max_iterations = 0;
};

// The orthonormal DCT-II of a block of one shape: FFTW's plan, the scale of each coefficient
// and whether it is high frequency.
struct BlockDct {
  std::vector<double> in, out, scale;
  std::vector<bool> high;
  fftw_plan plan = nullptr;

  BlockDct(int rank, const Coord& shape) {
    int64_t n = 1;
    std::vector<int> dims(static_cast<size_t>(rank));
    for (int a = 0; a < rank; ++a) n *= dims[a] = static_cast<int>(shape[a]);
    in.resize(static_cast<size_t>(n));
    out.resize(in.size());
    scale.resize(in.size());
    high.resize(in.size());
    std::vector<fftw_r2r_kind> kinds(static_cast<size_t>(rank), FFTW_REDFT10);
    plan = fftw_plan_r2r(rank, dims.data(), in.data(), out.data(), kinds.data(), FFTW_ESTIMATE);
    for (int64_t k = 0; k < n; ++k) {
      double s = 1.0;
      bool h = false;
      int64_t rest = k;
      for (int a = rank - 1; a >= 0; --a) {
        const int64_t ka = rest % shape[a];
        rest /= shape[a];
        s *= std::sqrt((ka == 0 ? 1.0 : 2.0) / static_cast<double>(shape[a])) / 2.0;
        h |= 2 * ka >= shape[a] && shape[a] > 1;
      }
      scale[k] = s;
      high[k] = h;
    }
  }
  ~BlockDct() { fftw_destroy_plan(plan); }
};

// CPU time of this thread: on a shared machine, wall time would count other jobs' turns.
double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

cspz::SampledSpace synthetic(int rank, int64_t edge) {
  std::vector<cspz::Axis> axes(static_cast<size_t>(rank), cspz::Axis{0.0, static_cast<double>(edge - 1), edge});
  cspz::SampledSpace s;
  s.grid = cspz::Grid::make(axes).value();
  s.field.resize(static_cast<size_t>(s.grid.size()));
  s.forbidden.resize(s.field.size());
  for (int64_t i = 0; i < s.grid.size(); ++i) {
    const Coord c = s.grid.voxel_of(i);
    double v = 0.0, d1 = 0.0, d2 = 0.0, slab = 0.0;
    for (int a = 0; a < rank; ++a) {
      const double x = static_cast<double>(c[a]) / static_cast<double>(edge - 1);
      v += std::sin(2.5 * x + 0.7 * a) * (1.0 + 0.3 * a) + 0.4 * x * x;
      d1 += (x - 0.45) * (x - 0.45);
      d2 += (x - 0.6) * (x - 0.6);
      slab += (a % 2 ? -1.0 : 1.0) * x;
    }
    // A crescent (a ball minus a shifted ball) and a slanted slab. Mean squared distances per
    // axis, so that the region keeps about a third of the grid in any rank.
    const bool crescent = d1 / rank < 0.07 && d2 / rank > 0.03;
    s.forbidden[i] = crescent || std::abs(slab / rank - 0.05) < 0.03;
    s.field[i] = static_cast<float>(v);
  }
  return s;
}

void measure(const cspz::SampledSpace& space, int64_t block_edge) {
  const int rank = space.grid.rank();
  const std::vector<int64_t> edge{block_edge};
  const cspz::BlockTiling tiling = cspz::BlockTiling::make(space.grid, edge).value();
  const double max_abs = space.max_abs_free();
  std::map<std::vector<int64_t>, std::unique_ptr<BlockDct>> dcts;
  Totals totals[kMethods];
  int64_t mixed = 0, mixed_voxels = 0, mixed_forbidden = 0;
  std::vector<float> original, values;
  std::vector<uint8_t> forbidden;
  cspz::FillScratch scratch;
  for (int64_t b = 0; b < tiling.block_count(); ++b) {
    const cspz::IndexBox box = tiling.block_box(b);
    const Coord shape = tiling.block_shape(b);
    const auto n = static_cast<size_t>(tiling.block_voxels(b));
    original.resize(n);
    forbidden.resize(n);
    cspz::copy_box_out(space.grid, box, space.field.data(), original.data());
    cspz::copy_box_out(space.grid, box, space.forbidden.data(), forbidden.data());
    size_t forbidden_count = 0;
    for (uint8_t f : forbidden) forbidden_count += f;
    if (forbidden_count == 0 || forbidden_count == n) continue;
    ++mixed;
    mixed_voxels += static_cast<int64_t>(n);
    mixed_forbidden += static_cast<int64_t>(forbidden_count);
    std::unique_ptr<BlockDct>& dct = dcts[std::vector<int64_t>(shape.begin(), shape.begin() + rank)];
    if (!dct) dct = std::make_unique<BlockDct>(rank, shape);
    for (int m = 0; m < kMethods; ++m) {
      values = original;
      const double t0 = thread_cpu_seconds();
      if (m == 0) {
        for (size_t i = 0; i < n; ++i) values[i] = forbidden[i] ? 0.0f : values[i];
      } else {
        cspz::fill_forbidden(static_cast<cspz::FillMethod>(m - 1), rank, shape, values, forbidden, &scratch);
        totals[m].iterations += scratch.last_iterations();
        totals[m].max_iterations = std::max<int64_t>(totals[m].max_iterations, scratch.last_iterations());
      }
      totals[m].seconds += thread_cpu_seconds() - t0;
      double mean = 0.0;
      for (float v : values) mean += v;
      mean /= static_cast<double>(n);
      for (size_t i = 0; i < n; ++i) dct->in[i] = values[i] - mean;
      fftw_execute(dct->plan);
      for (size_t k = 1; k < n; ++k) {
        const double c = dct->out[k] * dct->scale[k];
        if (dct->high[k]) totals[m].high_energy += c * c;
        const double qc = std::round(c / (2e-3 * max_abs)), qf = std::round(c / (2e-4 * max_abs));
        totals[m].nonzero_coarse += qc != 0.0;
        totals[m].nonzero_fine += qf != 0.0;
        totals[m].bits_coarse += std::log2(1.0 + std::abs(qc));
        totals[m].bits_fine += std::log2(1.0 + std::abs(qf));
      }
    }
  }
  std::printf("%lld mixed of %lld blocks (edge %lld), %.1f%% of their voxels forbidden\n",
              static_cast<long long>(mixed), static_cast<long long>(tiling.block_count()),
              static_cast<long long>(block_edge),
              100.0 * static_cast<double>(mixed_forbidden) / static_cast<double>(mixed_voxels));
  std::printf("%.1f%% of the grid forbidden; steps: coarse 2e-3, fine 2e-4 of max|field| = %.4g\n",
              100.0 * space.forbidden_fraction(), max_abs);
  std::printf(
      "| fill | high-freq energy | nonzero coarse | log2 bits coarse (vs neighbour) | nonzero fine | "
      "log2 bits fine (vs neighbour) | CPU ns/voxel (vs neighbour) | CG iters mean/max |\n");
  std::printf("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n");
  const Totals& peer = totals[2];
  for (int m = 0; m < kMethods; ++m) {
    const Totals& t = totals[m];
    std::printf("| %s | %.4g | %lld | %.0f (%.3f) | %lld | %.0f (%.3f) | %.1f (%.2f) | %.1f / %lld |\n", kNames[m],
                t.high_energy, static_cast<long long>(t.nonzero_coarse), t.bits_coarse,
                t.bits_coarse / peer.bits_coarse, static_cast<long long>(t.nonzero_fine), t.bits_fine,
                t.bits_fine / peer.bits_fine, 1e9 * t.seconds / static_cast<double>(mixed_voxels),
                t.seconds / peer.seconds, static_cast<double>(t.iterations) / static_cast<double>(mixed),
                static_cast<long long>(t.max_iterations));
  }
}

int usage() {
  std::fprintf(stderr, "usage: fill_measure synthetic RANK EDGE BLOCK | fill_measure inchworm JOINTS BLOCK\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string source = argc > 1 ? argv[1] : "";
  if (source == "synthetic" && argc == 5) {
    const int rank = std::atoi(argv[2]);
    const int64_t edge = std::atoll(argv[3]), block = std::atoll(argv[4]);
    if (rank < 1 || rank > cspz::kMaxRank || edge < 2 || block < 1 || block > edge) return usage();
    std::printf("synthetic: rank %d, %lld samples an axis\n", rank, static_cast<long long>(edge));
    measure(synthetic(rank, edge), block);
    return 0;
  }
  if (source == "inchworm" && argc == 4) {
    cspz::InchwormParams params;
    params.links = std::atoi(argv[2]);
    const int64_t block = std::atoll(argv[3]);
    auto model = cspz::make_inchworm(params, cspz::Scene::default_scene());
    if (!model.is_ok() || block < 1 || block > 19) return usage();
    auto grid = cspz::Grid::make((*model)->default_axes(19));
    if (!grid.is_ok()) return usage();
    auto space = cspz::sample_in_memory(**model, *grid, cspz::SampleOptions{});
    if (!space.is_ok()) {
      std::fprintf(stderr, "fill_measure: %s\n", space.status().to_string().c_str());
      return 1;
    }
    std::printf("inchworm: %d joints, 19 samples a joint, field tau1\n", params.links);
    measure(*space, block);
    return 0;
  }
  return usage();
}
