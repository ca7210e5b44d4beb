// The biharmonic fill: the fill that minimises the squared Laplacian of the block.
#include "fill/conjugate_gradients.h"

namespace cspz::detail {

namespace {

// lap[w] = (L x)_w for every w in F (queue[0, m)) and in the ring.
template <int R>
void laplacian_on_support(const BlockStencil& stencil, const float* x, const int32_t* q, int64_t m,
                          const std::vector<int32_t>& ring, float* lap) {
  for (int64_t k = 0; k < m; ++k) lap[q[k]] = static_cast<float>(stencil.laplacian<R>(x, q[k]));
  for (int32_t w : ring) lap[w] = static_cast<float>(stencil.laplacian<R>(x, w));
}

// CG on (L L) over the forbidden voxels; buffers.ring lists the ring.
template <int R>
SolveReport solve_biharmonic(std::span<float> values, int64_t m, FillBuffers& buffers, const SolveLimits& limits) {
  const BlockStencil& stencil = buffers.stencil;
  const int32_t* q = buffers.queue.data();
  buffers.laplacian.resize(values.size());
  float* lap = buffers.laplacian.data();
  laplacian_on_support<R>(stencil, values.data(), q, m, buffers.ring, lap);
  buffers.residual.resize(static_cast<size_t>(m));
  for (int64_t k = 0; k < m; ++k) buffers.residual[k] = static_cast<float>(-stencil.laplacian<R>(lap, q[k]));
  const auto diagonal = [&](int64_t k) {
    const double d = stencil.degree(q[k]);
    return d * d + d;
  };
  const auto apply = [&](const float* p, float* ap) {
    laplacian_on_support<R>(stencil, p, q, m, buffers.ring, lap);
    for (int64_t k = 0; k < m; ++k) ap[k] = static_cast<float>(stencil.laplacian<R>(lap, q[k]));
  };
  return conjugate_gradients(values, m, buffers, apply, diagonal, limits);
}

}  // namespace

// L is the block's Laplacian with reflective faces (harmonic_fill.cpp). The biharmonic fill
// minimises sum over all voxels w of (L x)_w^2 over the forbidden values; since the DCT-II
// diagonalises L (eigenvalue -lambda_k, lambda_k = sum_a 4 sin^2(pi k_a / (2 n_a))), that is
// sum over k of lambda_k^2 c_k^2: high frequencies cost far more than under the harmonic fill,
// which minimises sum lambda_k c_k^2. The minimiser solves (L L x)_v = 0 at every forbidden v:
// A = (L L) restricted to the forbidden voxels, A_vv = |N(v)|^2 + |N(v)|, symmetric positive
// definite (L x = 0 only for constant x, and a constant that is 0 on the free voxels is 0), and
// b - A x = -(L L x) at the forbidden voxels. (L p) is nonzero only on the forbidden voxels and
// the ring of free voxels next to them, so each product costs O(forbidden voxels * rank).
// Starts from the harmonic fill, itself started from the neighbour fill.
void fill_biharmonic(std::span<float> values, std::span<const uint8_t> forbidden, FillBuffers& buffers) {
  const int64_t m = fill_neighbour(values, forbidden, buffers);
  SolveLimits limits;
  if (!solve_limits(values, forbidden, buffers.stencil, kHarmonicIterationsPerEdge, &limits)) return;
  const SolveReport first = solve_harmonic(values, m, buffers, limits);
  const BlockStencil& stencil = buffers.stencil;
  const int32_t* q = buffers.queue.data();
  // The ring: free voxels with a forbidden neighbour; label -2 marks those already listed.
  int32_t* label = buffers.label.data();
  buffers.ring.reserve(values.size());  // the ring never exceeds the block: no growth later
  buffers.ring.clear();
  for (int64_t k = 0; k < m; ++k) {
    stencil.for_each_neighbour(q[k], [&](int64_t u) {
      if (label[u] != 0) return;
      label[u] = -2;
      buffers.ring.push_back(static_cast<int32_t>(u));
    });
  }
  SolveLimits second_limits = limits;
  second_limits.max_iterations = kBiharmonicIterationsPerEdge * (limits.max_iterations / kHarmonicIterationsPerEdge);
  const SolveReport second = with_static_rank(stencil.rank(), [&](auto rank) {
    return solve_biharmonic<decltype(rank)::value>(values, m, buffers, second_limits);
  });
  buffers.last_iterations = first.iterations + second.iterations;
  buffers.last_relative_residual = limits.range > 0.0 ? second.worst / limits.range : 0.0;
}

}  // namespace cspz::detail
