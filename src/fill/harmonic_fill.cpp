// The harmonic fill: a discrete Laplace equation over the forbidden voxels.
#include "fill/conjugate_gradients.h"

namespace cspz::detail {

// The equations: at each forbidden voxel v with in-block axis neighbours N(v),
//   (L x)_v = sum over u in N(v) of (x_u - x_v) = 0,
// where x_u is the fixed value of a free u. A missing neighbour at a block face is left out of
// the sum, which is the same as a mirror image of v across the face (a reflective, Neumann
// edge: the half-sample even extension that the DCT-II assumes). With A = -L restricted to the
// forbidden voxels (A_vv = |N(v)|), A is symmetric positive definite because every forbidden
// region touches a free voxel, and b - A x = (L x) at the forbidden voxels.
SolveReport solve_harmonic(std::span<float> values, int64_t m, FillBuffers& buffers, const SolveLimits& limits) {
  const BlockStencil& stencil = buffers.stencil;
  const int32_t* q = buffers.queue.data();
  return with_static_rank(stencil.rank(), [&](auto rank) {
    constexpr int R = decltype(rank)::value;
    buffers.residual.resize(static_cast<size_t>(m));
    for (int64_t k = 0; k < m; ++k) buffers.residual[k] = static_cast<float>(stencil.laplacian<R>(values.data(), q[k]));
    const auto diagonal = [&](int64_t k) { return static_cast<double>(stencil.degree(q[k])); };
    const auto apply = [&](const float* p, float* ap) {
      for (int64_t k = 0; k < m; ++k) ap[k] = static_cast<float>(-stencil.laplacian<R>(p, q[k]));
    };
    return conjugate_gradients(values, m, buffers, apply, diagonal, limits);
  });
}

void fill_harmonic(std::span<float> values, std::span<const uint8_t> forbidden, FillBuffers& buffers) {
  const int64_t m = fill_neighbour(values, forbidden, buffers);
  SolveLimits limits;
  if (!solve_limits(values, forbidden, buffers.stencil, kHarmonicIterationsPerEdge, &limits)) return;
  const SolveReport report = solve_harmonic(values, m, buffers, limits);
  buffers.last_iterations = report.iterations;
  buffers.last_relative_residual = limits.range > 0.0 ? report.worst / limits.range : 0.0;
}

}  // namespace cspz::detail
