// A tensor train built from a function's values at voxels the algorithm chooses, without the grid
// (doc/tt.md, "Cross construction"): two-site TT-cross (DMRG cross). Each bond keeps index
// sets, left (prefixes i_0..i_k) and right (suffixes i_{k+1}..i_{d-1}). A sweep visits the bonds
// in turn, evaluates the two-site fibre matrix F(I_{k-1} i_k, i_{k+1} J_{k+1}) at the chosen
// sets, truncates its SVD (the bond's rank, at `tolerance`), and picks the rows (or columns) of
// the leading singular vectors that span the largest volume (maxvol) as the new index set. Left
// to right, core k becomes U U[rows]^-1, the interpolation of the fibre through its chosen rows;
// the last core holds the function's own values at the last left set. The train so built is
// exact at every voxel it was evaluated on and, for a function of TT rank at most the bonds', at
// every voxel.
#pragma once

#include <cstdint>
#include <functional>
#include <span>

#include "codec/tt_decompose.h"
#include "cspz/grid.h"
#include "cspz/status.h"

namespace cspz::detail {

// Fills values[i] with the function at voxels[i] for every i (may run them in parallel).
using TtSampler = std::function<Status(std::span<const Coord> voxels, std::span<double> values)>;

struct TtCrossOptions {
  // A bond keeps the singular values down to this fraction of the fibre matrix's Frobenius norm
  // (the norm of what it drops is at most tolerance times the matrix's).
  double tolerance = 1e-10;
  int max_bond = kMaxTtBondRank;
  // Sweeps (each left to right and back) at most; the cross stops after a sweep in which no bond
  // rank changed and the train's values at the previous sweep's check voxels moved by at most
  // tolerance times their largest magnitude.
  int max_sweeps = 8;
  // The start: this many random right indices per bond, from this seed.
  int start_bond = 2;
  uint64_t seed = 1;
};

struct TtCrossResult {
  TtCores cores;
  int64_t evaluations = 0;  // voxels asked of the sampler (with repeats)
  int sweeps = 0;
};

// REQUIRES: 1 <= rank <= kMaxRank, every shape[a] >= 1.
Result<TtCrossResult> tt_cross(int rank, const Coord& shape, const TtSampler& sampler, const TtCrossOptions& options);

}  // namespace cspz::detail
