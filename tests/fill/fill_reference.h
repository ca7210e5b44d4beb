// Slow, literal implementations of the fill rules, written independently of src/fill/ (flat
// indices decoded by division, neighbours found from coordinates), for the tests to compare.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "cspz/grid.h"

namespace cspz::test {

struct Block {
  int rank = 1;
  Coord shape{1, 1, 1, 1, 1, 1, 1, 1};
  std::vector<float> values;
  std::vector<uint8_t> forbidden;
  int64_t voxels() const { return static_cast<int64_t>(values.size()); }
};

// The in-block axis neighbours of `voxel`: axis 0 first, lower before upper.
std::vector<int64_t> neighbours_of(const Block& block, int64_t voxel);

// A block of the given shape whose free values are a smooth function plus `noise`, and whose
// voxels are forbidden with probability `forbidden_probability` (forbidden values are NaN).
Block random_block(int rank, const Coord& shape, double forbidden_probability, double noise, std::mt19937& rng);

// Mean fill: regions by repeated minimum-label propagation; bounding voxels collected in a set.
std::vector<double> reference_mean_fill(const Block& block);
// Neighbour fill: literal passes over the whole block until every voxel is valued.
std::vector<double> reference_neighbour_fill(const Block& block);

// The exact solution of a fill's linear system A x_F = b over the forbidden voxels F, and
// ||A^-1||_inf, which bounds |x - exact| by ||A^-1||_inf * max |A x - b| for any x.
struct DenseSolve {
  std::vector<double> values;
  double inverse_norm = 0.0;
};
// Harmonic fill: the Laplace system assembled as a dense matrix and solved by Eigen.
DenseSolve reference_harmonic_fill(const Block& block);
// Biharmonic fill: the Neumann Laplacian L of the whole block as a dense matrix, then
// (L L)_FF x_F = -(L L)_F,free x_free solved by Eigen.
DenseSolve reference_biharmonic_fill(const Block& block);

// Sum over in-block neighbours u of (x_u - x_v), in double.
double laplacian_at(const Block& block, const std::vector<double>& x, int64_t voxel);
// The same Laplacian applied twice.
double bilaplacian_at(const Block& block, const std::vector<double>& x, int64_t voxel);

}  // namespace cspz::test
