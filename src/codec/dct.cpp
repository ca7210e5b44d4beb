#include "codec/dct.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <numbers>
#include <vector>

namespace cspz::detail {

namespace {

struct MatrixPair {
  std::vector<double> d;
  std::vector<float> f;
};

const MatrixPair& matrices(int64_t n) {
  static std::mutex mu;
  static std::map<int64_t, std::unique_ptr<MatrixPair>> cache;
  std::lock_guard<std::mutex> lock(mu);
  auto& slot = cache[n];
  if (!slot) {
    slot = std::make_unique<MatrixPair>();
    slot->d.resize(static_cast<size_t>(n * n));
    slot->f.resize(static_cast<size_t>(n * n));
    const double s0 = std::sqrt(1.0 / static_cast<double>(n));
    const double s1 = std::sqrt(2.0 / static_cast<double>(n));
    for (int64_t k = 0; k < n; ++k) {
      for (int64_t i = 0; i < n; ++i) {
        // Reduce the angle's integer part exactly: (2i + 1) k mod 4n.
        const int64_t m = ((2 * i + 1) * k) % (4 * n);
        const double c = std::cos(std::numbers::pi * static_cast<double>(m) / static_cast<double>(2 * n));
        const double v = (k == 0 ? s0 : s1) * c;
        slot->d[static_cast<size_t>(k * n + i)] = v;
        slot->f[static_cast<size_t>(k * n + i)] = static_cast<float>(v);
      }
    }
  }
  return *slot;
}

// One pass of the separable transform, which also rotates the axes: `in` is (in_len, rest) in
// C order and is transformed along its first axis; `out` is (rest, out_len), so that after
// one pass per axis the axes are back in their original order and every pass reads its
// transform axis as the outermost one (long contiguous rows, vectorised over `rest`).
//   out[r * out_len + m] = sum_j mat[m * mat_row + j * mat_col] * in[j * rest + r]
// Tiles of kTile values of r are transformed into `tile` (out_len x kTile) and written out
// transposed. Each output element sums in the same order in every code path (no fused
// multiply-add under ISO C++'s -ffp-contract=off), so results do not depend on the clone.
constexpr int64_t kTile = 64;

template <typename T>
inline void rotate_pass_impl(const T* in, T* out, int64_t in_len, int64_t rest, int64_t out_len, const T* mat,
                             int64_t mat_row, int64_t mat_col, T* tile) {
  for (int64_t r0 = 0; r0 < rest; r0 += kTile) {
    const int64_t w = std::min(kTile, rest - r0);
    for (int64_t m = 0; m < out_len; ++m) {
      T* t = tile + m * kTile;
      const T* row = mat + m * mat_row;
      const T c0 = row[0];
      const T* s0 = in + r0;
      if (w == kTile) {
        for (int64_t i = 0; i < kTile; ++i) t[i] = c0 * s0[i];
        for (int64_t j = 1; j < in_len; ++j) {
          const T c = row[j * mat_col];
          const T* s = in + j * rest + r0;
          for (int64_t i = 0; i < kTile; ++i) t[i] += c * s[i];
        }
      } else {
        for (int64_t i = 0; i < w; ++i) t[i] = c0 * s0[i];
        for (int64_t j = 1; j < in_len; ++j) {
          const T c = row[j * mat_col];
          const T* s = in + j * rest + r0;
          for (int64_t i = 0; i < w; ++i) t[i] += c * s[i];
        }
      }
    }
    for (int64_t i = 0; i < w; ++i) {
      T* o = out + (r0 + i) * out_len;
      for (int64_t m = 0; m < out_len; ++m) o[m] = tile[m * kTile + i];
    }
  }
}

__attribute__((target_clones("avx2", "default"))) void rotate_pass(const float* in, float* out, int64_t in_len,
                                                                   int64_t rest, int64_t out_len, const float* mat,
                                                                   int64_t mat_row, int64_t mat_col, float* tile) {
  rotate_pass_impl(in, out, in_len, rest, out_len, mat, mat_row, mat_col, tile);
}

__attribute__((target_clones("avx2", "default"))) void rotate_pass(const double* in, double* out, int64_t in_len,
                                                                   int64_t rest, int64_t out_len, const double* mat,
                                                                   int64_t mat_row, int64_t mat_col, double* tile) {
  rotate_pass_impl(in, out, in_len, rest, out_len, mat, mat_row, mat_col, tile);
}

// Runs one rotating pass per axis, from `src` (extents in_shape) to extents out_shape, through
// the buffers a and b; the result ends in `a`. `transpose` picks C (forward) or C^T (inverse).
// REQUIRES: a and b hold prod(max(in_shape, out_shape)) elements; src may be a.
template <typename T>
void run_passes(int rank, const Coord& in_shape, const Coord& out_shape, const T* src, T* a, T* b, bool transpose) {
  int64_t total = 1;
  for (int d = 0; d < rank; ++d) total *= in_shape[d];
  std::vector<T> tile;
  // Passes on axes of length 1 on both sides change nothing and are skipped; the others
  // alternate between the buffers, never writing where they read, and end in `a` when the
  // source is not `a` itself (otherwise a final copy may be needed).
  int passes = 0;
  for (int d = 0; d < rank; ++d) passes += (in_shape[d] == 1 && out_shape[d] == 1) ? 0 : 1;
  T* dst = (src == a || passes % 2 == 0) ? b : a;
  T* other = dst == a ? b : a;
  for (int d = 0; d < rank; ++d) {
    const int64_t n_in = in_shape[d], n_out = out_shape[d];
    if (n_in == 1 && n_out == 1) continue;
    const int64_t rest = total / n_in;
    const int64_t n = transpose ? n_out : n_in;
    const T* mat = dct_matrix<T>(n).data();
    tile.resize(static_cast<size_t>(n_out * kTile));
    if (transpose) {
      rotate_pass(src, dst, n_in, rest, n_out, mat, 1, n, tile.data());
    } else {
      rotate_pass(src, dst, n_in, rest, n_out, mat, n, 1, tile.data());
    }
    total = rest * n_out;
    src = dst;
    std::swap(dst, other);
  }
  if (src != a) std::copy(src, src + total, a);
}

}  // namespace

std::span<const double> dct_matrix_double(int64_t n) { return matrices(n).d; }
std::span<const float> dct_matrix_float(int64_t n) { return matrices(n).f; }

template <typename T>
void dct_forward(int rank, const Coord& shape, std::span<T> data, std::span<T> scratch) {
  run_passes<T>(rank, shape, shape, data.data(), data.data(), scratch.data(), false);
}

template <typename T>
void dct_inverse(int rank, const Coord& shape, const Coord& coef_shape, std::span<const T> coefs, std::span<T> out,
                 std::span<T> scratch) {
  run_passes<T>(rank, coef_shape, shape, coefs.data(), out.data(), scratch.data(), true);
}

template void dct_forward<float>(int, const Coord&, std::span<float>, std::span<float>);
template void dct_forward<double>(int, const Coord&, std::span<double>, std::span<double>);
template void dct_inverse<float>(int, const Coord&, const Coord&, std::span<const float>, std::span<float>,
                                 std::span<float>);
template void dct_inverse<double>(int, const Coord&, const Coord&, std::span<const double>, std::span<double>,
                                  std::span<double>);

}  // namespace cspz::detail
