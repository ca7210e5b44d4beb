// Preconditioned conjugate gradients over the forbidden voxels of a block, shared by the
// harmonic and biharmonic fills.
#pragma once

#include <cmath>
#include <cstdint>
#include <span>

#include "fill/fill_buffers.h"

namespace cspz::detail {

struct SolveLimits {
  double range = 0.0;  // max - min of the block's free values
  double stop = 0.0;   // stop when every |r_k| / A_kk is at most this
  int64_t max_iterations = 0;
};

// Limits for a block: stop at kFillTolerance * range, at most iterations_per_edge times the
// sum of the block's edges. Returns false (solve nothing, keep the starting fill) when the
// range exceeds 1e30, where the float sums of CG could overflow; no torque or cost comes near.
bool solve_limits(std::span<const float> values, std::span<const uint8_t> forbidden, const BlockStencil& stencil,
                  int iterations_per_edge, SolveLimits* limits);

struct SolveReport {
  int iterations = 0;
  double worst = 0.0;  // max_k |r_k| / A_kk when the solve stopped
};

// Solves A x = b for the m unknowns x_k = values[buffers.queue[k]] by conjugate gradients
// preconditioned by A's diagonal, from the x that `values` holds.
// REQUIRES: A symmetric positive definite; buffers.residual[0, m) holds b - A x;
// diagonal(k) == A_kk > 0; apply(p, ap) sets ap[k] = (A p)_k for k < m, given the full-size
// array p that is 0 at every voxel not in buffers.queue[0, m).
template <typename Apply, typename Diagonal>
SolveReport conjugate_gradients(std::span<float> values, int64_t m, FillBuffers& buffers, const Apply& apply,
                                const Diagonal& diagonal, const SolveLimits& limits) {
  const size_t n = values.size();
  buffers.direction.resize(n);
  buffers.product.resize(static_cast<size_t>(m));
  const int32_t* q = buffers.queue.data();
  float* p = buffers.direction.data();
  float* r = buffers.residual.data();
  float* ap = buffers.product.data();
  buffers.inverse_diagonal.resize(static_cast<size_t>(m));
  float* inv = buffers.inverse_diagonal.data();
  for (size_t i = 0; i < n; ++i) p[i] = 0.0f;
  double rz = 0.0, worst = 0.0;
  for (int64_t k = 0; k < m; ++k) {
    inv[k] = static_cast<float>(1.0 / diagonal(k));
    p[q[k]] = r[k] * inv[k];
    rz += static_cast<double>(r[k]) * p[q[k]];
    worst = std::max(worst, static_cast<double>(std::abs(r[k]) * inv[k]));
  }
  SolveReport report;
  while (worst > limits.stop && report.iterations < limits.max_iterations) {
    apply(static_cast<const float*>(p), ap);
    double pap = 0.0;
    for (int64_t k = 0; k < m; ++k) pap += static_cast<double>(p[q[k]]) * ap[k];
    if (!(pap > 0.0)) break;
    const double alpha = rz / pap;
    double rz_next = 0.0;
    worst = 0.0;
    for (int64_t k = 0; k < m; ++k) {
      const int32_t v = q[k];
      values[v] = static_cast<float>(values[v] + alpha * p[v]);
      const double res = r[k] - alpha * ap[k];
      r[k] = static_cast<float>(res);
      rz_next += res * res * inv[k];
      worst = std::max(worst, std::abs(res) * inv[k]);
    }
    const double beta = rz_next / rz;
    for (int64_t k = 0; k < m; ++k) p[q[k]] = static_cast<float>(r[k] * inv[k] + beta * p[q[k]]);
    rz = rz_next;
    ++report.iterations;
  }
  report.worst = worst;
  return report;
}

// The harmonic system's solve (harmonic_fill.cpp), from the fill that `values` holds; the
// biharmonic fill starts from its result. REQUIRES: buffers.queue[0, m) lists the forbidden
// voxels.
SolveReport solve_harmonic(std::span<float> values, int64_t m, FillBuffers& buffers, const SolveLimits& limits);

}  // namespace cspz::detail
