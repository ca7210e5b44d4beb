// The buffers behind FillScratch, and the per-method fills that use them.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "cspz/fill.h"
#include "fill/block_stencil.h"

namespace cspz {

// Invariant: every vector only grows (resize, never shrink), so a scratch that has seen a block
// of a given size fills further blocks of at most that size without allocating.
struct FillScratch::Buffers {
  detail::BlockStencil stencil;
  std::vector<int32_t> label;           // per voxel: region stamp (mean) or pass number (neighbour)
  std::vector<int32_t> queue;           // voxels in breadth-first order
  std::vector<float> direction;         // per voxel: the CG search direction (0 at free voxels)
  std::vector<float> residual;          // per forbidden voxel, in the order of `queue`
  std::vector<float> inverse_diagonal;  // per forbidden voxel: the CG preconditioner
  std::vector<float> product;           // per forbidden voxel: the system matrix times `direction`
  std::vector<float> laplacian;         // per voxel (biharmonic): the Laplacian of `direction`
  std::vector<int32_t> ring;            // biharmonic: the free voxels next to a forbidden voxel
  int last_iterations = 0;
  double last_relative_residual = 0.0;
};

namespace detail {

using FillBuffers = FillScratch::Buffers;

// The fills proper. REQUIRES (besides fill_forbidden's): buffers.stencil is reset to the
// block's shape; the block has at least one free and one forbidden voxel.
void fill_mean(std::span<float> values, std::span<const uint8_t> forbidden, FillBuffers& buffers);
// Returns the number m of forbidden voxels and leaves buffers.queue[0, m) holding them in the
// order they were valued, buffers.label their pass numbers.
int64_t fill_neighbour(std::span<float> values, std::span<const uint8_t> forbidden, FillBuffers& buffers);
void fill_harmonic(std::span<float> values, std::span<const uint8_t> forbidden, FillBuffers& buffers);
void fill_biharmonic(std::span<float> values, std::span<const uint8_t> forbidden, FillBuffers& buffers);

}  // namespace detail
}  // namespace cspz
