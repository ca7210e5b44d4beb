#include "codec/dct.h"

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

// out[o, m, i] = sum_j mat[m * mat_stride + j * mat_col] * in[o, j, i] for an array viewed as
// (outer, in_len, inner) -> (outer, out_len, inner).
template <typename T>
void apply_along_axis(const T* in, T* out, int64_t outer, int64_t in_len, int64_t inner, int64_t out_len,
                      const T* mat, int64_t mat_row, int64_t mat_col) {
  if (inner == 1) {
    for (int64_t o = 0; o < outer; ++o) {
      const T* src = in + o * in_len;
      T* dst = out + o * out_len;
      for (int64_t m = 0; m < out_len; ++m) {
        const T* row = mat + m * mat_row;
        T acc = 0;
        for (int64_t j = 0; j < in_len; ++j) acc += row[j * mat_col] * src[j];
        dst[m] = acc;
      }
    }
    return;
  }
  for (int64_t o = 0; o < outer; ++o) {
    const T* src = in + o * in_len * inner;
    T* dst_base = out + o * out_len * inner;
    for (int64_t m = 0; m < out_len; ++m) {
      T* dst = dst_base + m * inner;
      const T* row = mat + m * mat_row;
      {
        const T c = row[0];
        for (int64_t i = 0; i < inner; ++i) dst[i] = c * src[i];
      }
      for (int64_t j = 1; j < in_len; ++j) {
        const T c = row[j * mat_col];
        const T* s = src + j * inner;
        for (int64_t i = 0; i < inner; ++i) dst[i] += c * s[i];
      }
    }
  }
}

}  // namespace

std::span<const double> dct_matrix_double(int64_t n) { return matrices(n).d; }
std::span<const float> dct_matrix_float(int64_t n) { return matrices(n).f; }

template <typename T>
void dct_forward(int rank, const Coord& shape, std::span<T> data, std::span<T> scratch) {
  T* cur = data.data();
  T* other = scratch.data();
  int64_t total = 1;
  for (int a = 0; a < rank; ++a) total *= shape[a];
  int64_t outer = 1;
  for (int a = 0; a < rank; ++a) {
    const int64_t n = shape[a];
    const int64_t inner = total / (outer * n);
    if (n > 1) {
      const T* mat = dct_matrix<T>(n).data();
      apply_along_axis(cur, other, outer, n, inner, n, mat, n, 1);
      std::swap(cur, other);
    }
    outer *= n;
  }
  if (cur != data.data()) std::copy(cur, cur + total, data.data());
}

template <typename T>
void dct_inverse(int rank, const Coord& shape, const Coord& coef_shape, std::span<const T> coefs,
                 std::span<T> out, std::span<T> scratch) {
  // Axis a turns extent coef_shape[a] into shape[a]; the array is (shape[<a], K[a], K[>a]).
  // Alternate between out and scratch so that the last pass writes into out.
  const T* src = coefs.data();
  T* bufs[2] = {out.data(), scratch.data()};
  int next = (rank % 2 == 1) ? 0 : 1;
  int64_t outer = 1;
  int64_t inner_total = 1;
  for (int a = 0; a < rank; ++a) inner_total *= coef_shape[a];
  for (int a = 0; a < rank; ++a) {
    const int64_t n = shape[a];
    const int64_t k = coef_shape[a];
    inner_total /= k;
    T* dst = bufs[next];
    // mat[m][j] = C[j][m]: row m of the transpose, element j at stride n.
    const T* mat = dct_matrix<T>(n).data();
    apply_along_axis(src, dst, outer, k, inner_total, n, mat, 1, n);
    src = dst;
    next ^= 1;
    outer *= n;
  }
}

template void dct_forward<float>(int, const Coord&, std::span<float>, std::span<float>);
template void dct_forward<double>(int, const Coord&, std::span<double>, std::span<double>);
template void dct_inverse<float>(int, const Coord&, const Coord&, std::span<const float>, std::span<float>,
                                 std::span<float>);
template void dct_inverse<double>(int, const Coord&, const Coord&, std::span<const double>, std::span<double>,
                                  std::span<double>);

}  // namespace cspz::detail
