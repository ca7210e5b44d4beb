// The harmonic fill: a discrete Laplace equation over the forbidden voxels, by preconditioned
// conjugate gradients from the neighbour fill.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>

#include "fill/fill_buffers.h"

namespace cspz::detail {

namespace {

// Above this free-value range the fill keeps the neighbour fill: the float sums of CG could
// overflow. No torque or cost field comes near it.
constexpr double kLargestSolvedRange = 1e30;

int degree(const BlockStencil& stencil, int64_t voxel) { return std::popcount(stencil.mask(voxel)); }

}  // namespace

// The equations: at each forbidden voxel v with in-block axis neighbours N(v),
//   sum over u in N(v) of (x_u - x_v) = 0,
// where x_u is the fixed value of a free u. A missing neighbour at a block face is left out of
// the sum, which is the same as a mirror image of v across the face (a reflective, Neumann
// edge: the half-sample even extension that the DCT-II assumes). Moving the free values to the
// right-hand side gives A x = b with A symmetric positive definite (every forbidden region
// touches a free voxel), solved by conjugate gradients preconditioned by A's diagonal (the
// degree |N(v)|), starting from the neighbour fill.
void fill_harmonic(std::span<float> values, std::span<const uint8_t> forbidden, FillBuffers& buffers) {
  const int64_t m = fill_neighbour(values, forbidden, buffers);
  const BlockStencil& stencil = buffers.stencil;
  const size_t n = values.size();
  double lo = INFINITY, hi = -INFINITY;
  for (size_t i = 0; i < n; ++i) {
    if (forbidden[i]) continue;
    lo = std::min(lo, static_cast<double>(values[i]));
    hi = std::max(hi, static_cast<double>(values[i]));
  }
  const double range = hi - lo;
  if (!(range <= kLargestSolvedRange)) return;
  const double stop = kHarmonicTolerance * range;
  int64_t edge_sum = 0;
  for (int a = 0; a < stencil.rank(); ++a) edge_sum += stencil.extent(a);
  const int64_t max_iterations = kHarmonicIterationsPerEdge * edge_sum;

  buffers.direction.resize(n);
  buffers.residual.resize(static_cast<size_t>(m));
  buffers.product.resize(static_cast<size_t>(m));
  const int32_t* q = buffers.queue.data();
  float* p = buffers.direction.data();
  float* r = buffers.residual.data();
  float* ap = buffers.product.data();
  for (size_t i = 0; i < n; ++i) p[i] = 0.0f;

  // r = b - A x, the preconditioned residual z = r / degree is the first direction.
  double rz = 0.0, worst = 0.0;
  for (int64_t k = 0; k < m; ++k) {
    const int32_t v = q[k];
    double sum = 0.0;
    stencil.for_each_neighbour(v, [&](int64_t u) { sum += values[u]; });
    const int d = degree(stencil, v);
    const double res = sum - d * static_cast<double>(values[v]);
    r[k] = static_cast<float>(res);
    p[v] = static_cast<float>(res / d);
    rz += res * res / d;
    worst = std::max(worst, std::abs(res) / d);
  }
  int iterations = 0;
  while (worst > stop && iterations < max_iterations) {
    double pap = 0.0;
    for (int64_t k = 0; k < m; ++k) {
      const int32_t v = q[k];
      double sum = 0.0;
      stencil.for_each_neighbour(v, [&](int64_t u) { sum += p[u]; });
      const double a = degree(stencil, v) * static_cast<double>(p[v]) - sum;
      ap[k] = static_cast<float>(a);
      pap += p[v] * a;
    }
    if (!(pap > 0.0)) break;
    const double alpha = rz / pap;
    double rz_next = 0.0;
    worst = 0.0;
    for (int64_t k = 0; k < m; ++k) {
      const int32_t v = q[k];
      values[v] = static_cast<float>(values[v] + alpha * p[v]);
      const double res = r[k] - alpha * ap[k];
      r[k] = static_cast<float>(res);
      const int d = degree(stencil, v);
      rz_next += res * res / d;
      worst = std::max(worst, std::abs(res) / d);
    }
    const double beta = rz_next / rz;
    for (int64_t k = 0; k < m; ++k) {
      const int32_t v = q[k];
      p[v] = static_cast<float>(r[k] / degree(stencil, v) + beta * p[v]);
    }
    rz = rz_next;
    ++iterations;
  }
  buffers.last_iterations = iterations;
  buffers.last_relative_residual = range > 0.0 ? worst / range : 0.0;
}

}  // namespace cspz::detail
