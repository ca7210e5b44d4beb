// Small configuration spaces for planner tests, and brute-force references computed from the
// raw arrays without the planners' code.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "cspz/field.h"
#include "cspz/grid.h"

namespace cspz::testing {

// A grid of `rank` axes of `samples` samples over [-90, 90] degrees (axis k stretched by
// 1 + k / 4, so steps differ), a field drawn from [-2, 2] and voxels forbidden with
// probability `forbidden`.
inline SampledSpace random_space(int rank, int64_t samples, double forbidden, uint32_t seed) {
  std::vector<Axis> axes;
  for (int k = 0; k < rank; ++k) {
    const double half = 90.0 * (1.0 + k / 4.0);
    axes.push_back({-half, half, samples});
  }
  SampledSpace s;
  s.grid = Grid::make(axes).value();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> value(-2.0f, 2.0f);
  std::bernoulli_distribution blocked(forbidden);
  for (int64_t i = 0; i < s.grid.size(); ++i) {
    s.field.push_back(value(rng));
    s.forbidden.push_back(blocked(rng) ? 1 : 0);
  }
  return s;
}

inline double radians(double deg) { return deg * std::numbers::pi / 180.0; }

// The joint-space length in radians of the move a -> b, from the voxels' angles.
inline double angle_distance(const Grid& g, const Coord& a, const Coord& b) {
  double d2 = 0.0;
  for (int k = 0; k < g.rank(); ++k) {
    const double d = radians(g.axis(k).angle_deg(a[k]) - g.axis(k).angle_deg(b[k]));
    d2 += d * d;
  }
  return std::sqrt(d2);
}

inline bool are_neighbours(const Grid& g, const Coord& a, const Coord& b) {
  bool differ = false;
  for (int k = 0; k < g.rank(); ++k) {
    const int64_t e = a[k] - b[k];
    if (e < -1 || e > 1) return false;
    differ = differ || e != 0;
  }
  return differ;
}

// The cost of a path computed from angles: sum of length * mean |field| of the two ends.
inline double reference_path_cost(const SampledSpace& s, const std::vector<Coord>& path) {
  double c = 0.0;
  for (size_t i = 1; i < path.size(); ++i) {
    const double fa = std::fabs(s.field[static_cast<size_t>(s.grid.flat_index(path[i - 1]))]);
    const double fb = std::fabs(s.field[static_cast<size_t>(s.grid.flat_index(path[i]))]);
    c += angle_distance(s.grid, path[i - 1], path[i]) * (fa + fb) / 2.0;
  }
  return c;
}

// All-pairs cheapest path costs over free voxels (Floyd-Warshall on the neighbour graph), a
// move costing its cost plus length_cost times its length.
inline std::vector<double> floyd_warshall(const SampledSpace& s, double length_cost = 0.0) {
  const auto n = static_cast<size_t>(s.grid.size());
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> d(n * n, inf);
  for (size_t i = 0; i < n; ++i) {
    if (s.forbidden[i]) continue;
    d[i * n + i] = 0.0;
    for (size_t j = 0; j < n; ++j) {
      if (s.forbidden[j]) continue;
      const Coord a = s.grid.voxel_of(static_cast<int64_t>(i));
      const Coord b = s.grid.voxel_of(static_cast<int64_t>(j));
      if (are_neighbours(s.grid, a, b)) {
        d[i * n + j] = reference_path_cost(s, {a, b}) + length_cost * angle_distance(s.grid, a, b);
      }
    }
  }
  for (size_t k = 0; k < n; ++k)
    for (size_t i = 0; i < n; ++i)
      for (size_t j = 0; j < n; ++j) d[i * n + j] = std::min(d[i * n + j], d[i * n + k] + d[k * n + j]);
  return d;
}

// Squared distance weighted by the squared steps (the same real number the planner compares;
// the grid scan, the neighbour test and the tie rule are what this reference re-derives).
inline double weighted_distance(const Grid& g, const Coord& a, const Coord& b) {
  double d = 0.0;
  for (int k = 0; k < g.rank(); ++k) {
    const double h = radians(g.axis(k).step_deg());
    const auto e = static_cast<double>(a[k] - b[k]);
    d += h * h * (e * e);
  }
  return d;
}

// Greedy walk: scan every voxel in flat order; the first free neighbour with the smallest
// distance wins when it is strictly closer than the current voxel.
inline bool reference_greedy(const SampledSpace& s, Coord from, const Coord& to, std::vector<Coord>* path) {
  path->assign(1, from);
  while (from != to) {
    int64_t best = -1;
    double best_d = weighted_distance(s.grid, from, to);
    for (int64_t f = 0; f < s.grid.size(); ++f) {
      const Coord v = s.grid.voxel_of(f);
      if (s.forbidden[static_cast<size_t>(f)] || !are_neighbours(s.grid, from, v)) continue;
      const double d = weighted_distance(s.grid, v, to);
      if (d < best_d) {
        best_d = d;
        best = f;
      }
    }
    if (best < 0) return false;
    from = s.grid.voxel_of(best);
    path->push_back(from);
  }
  return true;
}

}  // namespace cspz::testing
