// Filling the forbidden voxels of a block before its DCT.
//
// Forbidden voxels are "don't care": the codec measures errors on free voxels only. Inside a
// block that holds both kinds, the forbidden voxels get values chosen so that the block is cheap
// to code: a jump at the edge of the forbidden region would spread energy over every frequency.
// doc/fill.md describes each method step by step.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string_view>

#include "cspz/grid.h"
#include "cspz/status.h"

namespace cspz {

enum class FillMethod {
  // The paper's naive fill: every forbidden voxel of a connected forbidden region gets the
  // average of the free voxels bounding that region.
  kMean,
  // The paper's neighbour fill: passes that give every not-yet-valued forbidden voxel the mean
  // of its already-valued axis neighbours, until every voxel has a value.
  kNeighbour,
  // The harmonic (Laplace) extension: the discrete Laplacian is zero at every forbidden voxel,
  // free voxels are Dirichlet data, block faces are reflective (the DCT-II's even extension).
  kHarmonic,
  // The biharmonic extension: the fill minimising the sum of squared Laplacians over the block
  // (reflective faces), i.e. sum_k lambda_k^2 c_k^2 over its DCT-II coefficients c_k.
  kBiharmonic,
};

// The name used on the command line (`--fill mean|neighbour|harmonic|biharmonic`).
const char* fill_method_name(FillMethod method);
// "mean, neighbour, harmonic, biharmonic": for help texts.
std::string fill_method_names();
// An invalid-argument error naming the choices when `name` is none of them.
Result<FillMethod> parse_fill_method(std::string_view name);

// Buffers that fill_forbidden reuses from call to call, so that filling block after block
// allocates only when a block is larger than any before it. One scratch per thread.
class FillScratch {
 public:
  FillScratch();
  ~FillScratch();
  FillScratch(FillScratch&&) noexcept;
  FillScratch& operator=(FillScratch&&) noexcept;

  // Conjugate-gradient iterations of the last (bi)harmonic fill (0 after the other methods;
  // the biharmonic fill counts its harmonic start too).
  int last_iterations() const;
  // max |r_v| / A_vv over forbidden voxels when the last (bi)harmonic solve stopped (for the
  // harmonic fill: the distance of u_v from the mean of its axis neighbours), divided by the
  // range of the block's free values; 0 when that range is 0 or after the other methods.
  double last_relative_residual() const;

  // The buffers themselves, defined inside the library for the fills and their tests.
  struct Buffers;
  Buffers& buffers() { return *buffers_; }

 private:
  std::unique_ptr<Buffers> buffers_;
};

// A (bi)harmonic solve stops when max |r_v| / A_vv (above) is at most this fraction of the
// block's free-value range, ...
inline constexpr double kFillTolerance = 1e-4;
// ... or after this many conjugate-gradient iterations times the sum of the block's edges
// (the iterations CG needs grow with the diameter of the forbidden region, and with its
// square for the biharmonic system).
inline constexpr int kHarmonicIterationsPerEdge = 4;
inline constexpr int kBiharmonicIterationsPerEdge = 40;

// Gives the forbidden voxels of one block values that make it cheap to code with a DCT.
// `values` and `forbidden` are dense C-order arrays over the block's true shape (shape[a] for
// a < rank); a nonzero `forbidden` entry marks a forbidden voxel. Free voxels are left
// bit-for-bit unchanged and are the only values read; whatever the forbidden voxels held
// (NaN included) is overwritten. A block without a free voxel becomes 0 everywhere; a block
// without a forbidden voxel is untouched. `scratch` may be null (then buffers are allocated
// for this call).
// REQUIRES: 1 <= rank <= kMaxRank; shape[a] >= 1; values.size() == forbidden.size() ==
// product of shape[0..rank) < 2^31; free values finite.
void fill_forbidden(FillMethod method, int rank, const Coord& shape, std::span<float> values,
                    std::span<const uint8_t> forbidden, FillScratch* scratch);

}  // namespace cspz
