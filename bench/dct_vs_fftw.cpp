// The block transform's two candidates on the same arrays: cspz's separable cosine-matrix passes
// against FFTW's multi-dimensional REDFT10 plan (FFTW_MEASURE), forward, float, for the block
// shapes the codec uses. Prints a markdown table for BENCHMARKS.md ("## Field codec").
//
//   cspz_dct_vs_fftw
#include <fftw3.h>

#include <chrono>
#include <cstdio>
#include <vector>

#include "codec/dct.h"

namespace {

using Clock = std::chrono::steady_clock;

double best_of(int reps, const auto& fn) {
  double best = 1e30;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = Clock::now();
    fn();
    best = std::min(best, std::chrono::duration<double>(Clock::now() - t0).count());
  }
  return best;
}

}  // namespace

int main() {
  struct Case {
    int rank;
    int edge;
  };
  const Case cases[] = {{6, 4}, {6, 5}, {6, 8}, {6, 10}, {5, 19}, {6, 19}, {3, 19}};
  std::printf("| block | voxels | cspz matrices (ms) | FFTW REDFT10 (ms) | FFTW / cspz |\n|---|---|---|---|---|\n");
  for (const Case& c : cases) {
    cspz::Coord shape;
    shape.fill(1);
    int64_t n = 1;
    std::vector<int> dims;
    for (int a = 0; a < c.rank; ++a) {
      shape[a] = c.edge;
      n *= c.edge;
      dims.push_back(c.edge);
    }
    // Small blocks are transformed many at a time, as the codec does over a whole map.
    const int64_t batch = std::max<int64_t>(1, (int64_t{1} << 22) / n);
    std::vector<float> data(static_cast<size_t>(n)), scratch(data.size()), out(data.size());
    for (size_t i = 0; i < data.size(); ++i) data[i] = static_cast<float>((i * 7919) % 1000) * 1e-3f;
    const double ours = best_of(3, [&] {
      for (int64_t b = 0; b < batch; ++b) cspz::detail::dct_forward<float>(c.rank, shape, data, scratch);
    });
    std::vector<fftwf_r2r_kind> kinds(static_cast<size_t>(c.rank), FFTW_REDFT10);
    fftwf_plan plan = fftwf_plan_r2r(c.rank, dims.data(), data.data(), out.data(), kinds.data(), FFTW_MEASURE);
    const double fftw = best_of(3, [&] {
      for (int64_t b = 0; b < batch; ++b) fftwf_execute(plan);
    });
    fftwf_destroy_plan(plan);
    std::printf("| %d^%d x %lld | %lld | %.2f | %.2f | %.2f |\n", c.edge, c.rank, static_cast<long long>(batch),
                static_cast<long long>(n), 1e3 * ours, 1e3 * fftw, fftw / ours);
  }
  return 0;
}
