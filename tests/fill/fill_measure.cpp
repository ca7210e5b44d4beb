// A measurement, not a test: how cheap each fill makes the mixed blocks of a synthetic smooth
// field with a nonconvex forbidden region, judged by the orthonormal DCT-II of each filled
// block (FFTW's REDFT10, scaled). Usage: fill_measure [RANK [EDGE [BLOCK]]] (default 4 32 8).
#include <fftw3.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "cspz/fill.h"

namespace {

using cspz::Coord;

struct Totals {
  double high_energy = 0.0;  // sum of c_k^2 over k with max_a k_a >= block/2
  double ac_energy = 0.0;    // sum of c_k^2 over k != 0
  int64_t nonzero_coarse = 0, nonzero_fine = 0;  // |c| >= step/2 at two steps
  double bits_coarse = 0.0, bits_fine = 0.0;     // sum of log2(1 + |round(c / step)|)
  double seconds = 0.0;
  int64_t iterations = 0, max_iterations = 0;
};

// The field on [0, 1]^rank: smooth, with several frequencies per axis.
double field_at(const Coord& c, int rank, int64_t edge) {
  double v = 0.0;
  for (int a = 0; a < rank; ++a) {
    const double x = static_cast<double>(c[a]) / static_cast<double>(edge - 1);
    v += std::sin(2.5 * x + 0.7 * a) * (1.0 + 0.3 * a) + 0.4 * x * x;
  }
  return v;
}

// A crescent (a ball minus a shifted ball) and a slanted slab: nonconvex, several components.
bool forbidden_at(const Coord& c, int rank, int64_t edge) {
  double d1 = 0.0, d2 = 0.0, slab = 0.0;
  for (int a = 0; a < rank; ++a) {
    const double x = static_cast<double>(c[a]) / static_cast<double>(edge - 1);
    d1 += (x - 0.45) * (x - 0.45);
    d2 += (x - 0.6) * (x - 0.6);
    slab += (a % 2 ? -1.0 : 1.0) * x;
  }
  const bool crescent = d1 < 0.16 && d2 > 0.09;
  return crescent || std::abs(slab - 0.15 * rank) < 0.08;
}

}  // namespace

int main(int argc, char** argv) {
  const int rank = argc > 1 ? std::atoi(argv[1]) : 4;
  const int64_t edge = argc > 2 ? std::atoll(argv[2]) : 32;
  const int64_t block = argc > 3 ? std::atoll(argv[3]) : 8;
  if (rank < 1 || rank > cspz::kMaxRank || edge < 2 || block < 1 || edge % block != 0) {
    std::fprintf(stderr, "fill_measure: need 1 <= RANK <= 8, EDGE >= 2, BLOCK dividing EDGE\n");
    return 2;
  }
  int64_t voxels_per_block = 1, blocks = 1;
  Coord shape{1, 1, 1, 1, 1, 1, 1, 1};
  std::vector<int> n(static_cast<size_t>(rank), static_cast<int>(block));
  std::vector<fftw_r2r_kind> kinds(static_cast<size_t>(rank), FFTW_REDFT10);
  for (int a = 0; a < rank; ++a) {
    shape[a] = block;
    voxels_per_block *= block;
    blocks *= edge / block;
  }
  std::vector<double> in(static_cast<size_t>(voxels_per_block)), out(in.size());
  fftw_plan plan = fftw_plan_r2r(rank, n.data(), in.data(), out.data(), kinds.data(), FFTW_ESTIMATE);
  // Orthonormal scale of coefficient k, and whether k is high frequency.
  std::vector<double> scale(in.size());
  std::vector<bool> high(in.size());
  for (int64_t k = 0; k < voxels_per_block; ++k) {
    double s = 1.0;
    bool h = false;
    int64_t rest = k;
    for (int a = rank - 1; a >= 0; --a) {
      const int64_t ka = rest % block;
      rest /= block;
      s *= std::sqrt((ka == 0 ? 1.0 : 2.0) / static_cast<double>(block)) / 2.0;
      h |= 2 * ka >= block;
    }
    scale[k] = s;
    high[k] = h;
  }

  double max_abs = 0.0;
  int64_t mixed = 0;
  const char* names[] = {"zero", "mean", "neighbour", "harmonic", "biharmonic"};
  Totals totals[5];
  std::vector<float> values(in.size());
  std::vector<uint8_t> forbidden(in.size());
  cspz::FillScratch scratch;
  for (int pass = 0; pass < 2; ++pass) {  // pass 0 finds max |field| over free voxels
    for (int64_t b = 0; b < blocks; ++b) {
      Coord origin{};
      int64_t rest = b;
      for (int a = rank - 1; a >= 0; --a) {
        origin[a] = (rest % (edge / block)) * block;
        rest /= edge / block;
      }
      int64_t forbidden_count = 0;
      for (int64_t i = 0; i < voxels_per_block; ++i) {
        Coord c = origin;
        int64_t r = i;
        for (int a = rank - 1; a >= 0; --a) {
          c[a] += r % block;
          r /= block;
        }
        forbidden[i] = forbidden_at(c, rank, edge);
        values[i] = static_cast<float>(field_at(c, rank, edge));
        forbidden_count += forbidden[i];
        if (pass == 0 && !forbidden[i]) max_abs = std::max(max_abs, std::abs(static_cast<double>(values[i])));
      }
      if (pass == 0 || forbidden_count == 0 || forbidden_count == voxels_per_block) continue;
      ++mixed;
      const std::vector<float> original = values;
      for (int m = 0; m < 5; ++m) {
        values = original;
        const auto t0 = std::chrono::steady_clock::now();
        if (m == 0) {
          for (int64_t i = 0; i < voxels_per_block; ++i) values[i] = forbidden[i] ? 0.0f : values[i];
        } else {
          cspz::fill_forbidden(static_cast<cspz::FillMethod>(m - 1), rank, shape, values, forbidden, &scratch);
        }
        totals[m].seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (m > 0) {
          totals[m].iterations += scratch.last_iterations();
          totals[m].max_iterations = std::max<int64_t>(totals[m].max_iterations, scratch.last_iterations());
        }
        double mean = 0.0;
        for (int64_t i = 0; i < voxels_per_block; ++i) mean += values[i];
        mean /= static_cast<double>(voxels_per_block);
        for (int64_t i = 0; i < voxels_per_block; ++i) in[i] = values[i] - mean;
        fftw_execute(plan);
        for (int64_t k = 1; k < voxels_per_block; ++k) {
          const double c = out[k] * scale[k];
          totals[m].ac_energy += c * c;
          if (high[k]) totals[m].high_energy += c * c;
          const double qc = std::round(c / (2e-3 * max_abs)), qf = std::round(c / (2e-4 * max_abs));
          totals[m].nonzero_coarse += qc != 0.0;
          totals[m].nonzero_fine += qf != 0.0;
          totals[m].bits_coarse += std::log2(1.0 + std::abs(qc));
          totals[m].bits_fine += std::log2(1.0 + std::abs(qf));
        }
      }
    }
  }
  fftw_destroy_plan(plan);
  std::printf("rank %d, grid %lld^%d, blocks %lld^%d: %lld mixed of %lld blocks\n", rank,
              static_cast<long long>(edge), rank, static_cast<long long>(block), rank,
              static_cast<long long>(mixed), static_cast<long long>(blocks));
  std::printf("steps: coarse 2e-3, fine 2e-4 of max|field| = %.4g\n", max_abs);
  std::printf("| fill | high-freq energy | AC energy | nonzero coarse | log2 bits coarse | nonzero fine | log2 bits fine | ns/voxel | CG iters mean/max |\n");
  std::printf("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n");
  for (int m = 0; m < 5; ++m) {
    const Totals& t = totals[m];
    std::printf("| %s | %.4g | %.4g | %lld | %.0f | %lld | %.0f | %.1f | %.1f / %lld |\n", names[m], t.high_energy,
                t.ac_energy, static_cast<long long>(t.nonzero_coarse), t.bits_coarse,
                static_cast<long long>(t.nonzero_fine), t.bits_fine,
                1e9 * t.seconds / static_cast<double>(mixed * voxels_per_block),
                static_cast<double>(t.iterations) / static_cast<double>(mixed),
                static_cast<long long>(t.max_iterations));
  }
  return 0;
}
