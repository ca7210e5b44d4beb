// The orthonormal DCT-II along every axis of a dense C-order array, as a separable transform
// with precomputed cosine matrices (bench/dct_vs_fftw.cpp measures it against FFTW's REDFT10).
//
// Along one axis of length N:   X[k] = s(k) * sum_n x[n] * cos(pi * (n + 1/2) * k / N),
// s(0) = sqrt(1/N), s(k > 0) = sqrt(2/N); the inverse is x[n] = sum_k X[k] * C[k][n] with the
// same matrix C, transposed. The inverse may be "pruned" to a box [0, K_a) of coefficients.
// The codec decodes with dct_inverse_tree (tree_inverse.h), which prunes to the nonzero
// coefficients themselves; this dense inverse is its reference in the tests.
#pragma once

#include <cstdint>
#include <span>

#include "cspz/grid.h"

namespace cspz::detail {

// The N x N matrix C[k][n] (row k = frequency k), row-major. Matrices are computed once per
// length and kept for the life of the process; the returned span stays valid.
// REQUIRES: n >= 1.
std::span<const double> dct_matrix_double(int64_t n);
std::span<const float> dct_matrix_float(int64_t n);

template <typename T>
std::span<const T> dct_matrix(int64_t n);
template <>
inline std::span<const double> dct_matrix<double>(int64_t n) {
  return dct_matrix_double(n);
}
template <>
inline std::span<const float> dct_matrix<float>(int64_t n) {
  return dct_matrix_float(n);
}

// Forward DCT-II of `data` (shape[0..rank), C order), in place. `scratch` holds at least as
// many elements as `data`.
template <typename T>
void dct_forward(int rank, const Coord& shape, std::span<T> data, std::span<T> scratch);

// Inverse transform: `coefs` is the dense C-order box of shape coef_shape (coef_shape[a] <=
// shape[a]; coefficients outside the box are zero); writes the array of shape `shape` to
// `out`. `scratch` holds at least as many elements as `out`. `coefs` may alias neither.
template <typename T>
void dct_inverse(int rank, const Coord& shape, const Coord& coef_shape, std::span<const T> coefs, std::span<T> out,
                 std::span<T> scratch);

extern template void dct_forward<float>(int, const Coord&, std::span<float>, std::span<float>);
extern template void dct_forward<double>(int, const Coord&, std::span<double>, std::span<double>);
extern template void dct_inverse<float>(int, const Coord&, const Coord&, std::span<const float>, std::span<float>,
                                        std::span<float>);
extern template void dct_inverse<double>(int, const Coord&, const Coord&, std::span<const double>, std::span<double>,
                                         std::span<double>);

}  // namespace cspz::detail
