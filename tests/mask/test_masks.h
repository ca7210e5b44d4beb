// Synthetic forbidden masks for the mask codec's tests: every shape the codec must handle.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "cspz/field.h"
#include "cspz/grid.h"

namespace cspz::testing {

struct NamedMask {
  std::string name;
  SampledSpace space;
};

inline SampledSpace blank_space(std::vector<int64_t> samples) {
  std::vector<Axis> axes;
  for (int64_t s : samples) axes.push_back(Axis{-90.0, s > 1 ? 90.0 : -90.0, s});
  SampledSpace sp;
  sp.grid = Grid::make(axes).value();
  sp.field.assign(static_cast<size_t>(sp.grid.size()), 0.0f);
  sp.forbidden.assign(static_cast<size_t>(sp.grid.size()), 0);
  return sp;
}

// A union of balls and a half-space in index space: smooth boundaries.
inline SampledSpace smooth_space(std::vector<int64_t> samples, uint32_t seed) {
  SampledSpace sp = blank_space(samples);
  const int n = sp.grid.rank();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  struct Ball {
    std::vector<double> c;
    double r;
  };
  std::vector<Ball> balls(3);
  for (Ball& b : balls) {
    for (int a = 0; a < n; ++a) b.c.push_back(u(rng) * static_cast<double>(samples[static_cast<size_t>(a)]));
    b.r = (0.2 + 0.3 * u(rng)) * static_cast<double>(samples[0]);
  }
  std::vector<double> normal(static_cast<size_t>(n));
  for (double& w : normal) w = u(rng) - 0.5;
  for (int64_t f = 0; f < sp.grid.size(); ++f) {
    const Coord v = sp.grid.voxel_of(f);
    double side = 0;
    for (int a = 0; a < n; ++a)
      side += normal[static_cast<size_t>(a)] *
              (static_cast<double>(v[a]) - 0.8 * static_cast<double>(samples[static_cast<size_t>(a)]));
    bool forbidden = side > 0;
    for (const Ball& b : balls) {
      double d2 = 0;
      for (int a = 0; a < n; ++a) d2 += std::pow(static_cast<double>(v[a]) - b.c[static_cast<size_t>(a)], 2);
      forbidden = forbidden || d2 < b.r * b.r;
    }
    sp.forbidden[static_cast<size_t>(f)] = forbidden ? 1 : 0;
  }
  return sp;
}

inline SampledSpace random_space(std::vector<int64_t> samples, double p, uint32_t seed) {
  SampledSpace sp = blank_space(samples);
  std::mt19937 rng(seed);
  std::bernoulli_distribution bit(p);
  for (auto& v : sp.forbidden) v = bit(rng) ? 1 : 0;
  return sp;
}

// Shapes that keep every rank's test small (a few thousand voxels).
inline std::vector<int64_t> shape_for_rank(int rank) {
  static const int64_t edge[] = {0, 300, 40, 17, 9, 6, 4, 3, 3};
  return std::vector<int64_t>(static_cast<size_t>(rank), edge[rank]);
}

inline std::vector<NamedMask> all_test_masks() {
  std::vector<NamedMask> out;
  for (int rank = 1; rank <= 8; ++rank) {
    out.push_back(
        {"smooth rank " + std::to_string(rank), smooth_space(shape_for_rank(rank), 7u + static_cast<uint32_t>(rank))});
    out.push_back({"random rank " + std::to_string(rank),
                   random_space(shape_for_rank(rank), 0.3, 11u + static_cast<uint32_t>(rank))});
  }
  out.push_back({"smooth uneven 23x9x14", smooth_space({23, 9, 14}, 5)});
  out.push_back({"sparse random 5-D", random_space({7, 5, 6, 4, 5}, 0.02, 3)});
  SampledSpace all_free = blank_space({12, 12, 12});
  out.push_back({"all free", all_free});
  SampledSpace all_forbidden = blank_space({12, 12, 12});
  std::fill(all_forbidden.forbidden.begin(), all_forbidden.forbidden.end(), 1);
  out.push_back({"all forbidden", all_forbidden});
  SampledSpace one = blank_space({9, 9, 9, 9});
  one.forbidden[static_cast<size_t>(one.grid.size() / 2 + 3)] = 1;
  out.push_back({"one voxel", one});
  SampledSpace single = blank_space({1});
  single.forbidden[0] = 1;
  out.push_back({"one-voxel grid", single});
  return out;
}

// The context that the walks' documented missing-neighbour rule makes of the neighbours' values
// (template order; -1: missing): a missing one reads as the first present one (0 when none is),
// and bit K (K = value.size(), the face bit) says that some neighbour was missing.
inline uint32_t documented_mask_context(const std::vector<int>& value) {
  int first_present = 0;
  for (const int v : value) {
    if (v >= 0) {
      first_present = v;
      break;
    }
  }
  uint32_t ctx = 0;
  for (size_t k = 0; k < value.size(); ++k) {
    ctx |= static_cast<uint32_t>(value[k] < 0 ? first_present : value[k]) << k;
    if (value[k] < 0) ctx |= uint32_t{1} << value.size();
  }
  return ctx;
}

}  // namespace cspz::testing
