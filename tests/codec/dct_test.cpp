// The separable DCT against a direct O(N^2) sum of cosines and against FFTW's REDFT10, and the
// inverse over a coefficient tree against the dense inverse.
#include <fftw3.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "codec/coefficient_tree.h"
#include "codec/dct.h"
#include "codec/tree_inverse.h"

namespace cspz::detail {
namespace {

struct Shape {
  int rank;
  Coord shape;
  int64_t size() const {
    int64_t s = 1;
    for (int a = 0; a < rank; ++a) s *= shape[a];
    return s;
  }
};

Shape make_shape(std::vector<int64_t> dims) {
  Shape s{static_cast<int>(dims.size()), {}};
  s.shape.fill(1);
  for (size_t a = 0; a < dims.size(); ++a) s.shape[a] = dims[a];
  return s;
}

// Shapes of ranks 1..8 with odd sizes and axes of one sample.
std::vector<Shape> test_shapes() {
  return {make_shape({19}),
          make_shape({7}),
          make_shape({1}),
          make_shape({5, 3}),
          make_shape({4, 9}),
          make_shape({3, 1, 5}),
          make_shape({2, 3, 5, 3}),
          make_shape({3, 2, 1, 3, 2}),
          make_shape({2, 3, 2, 1, 3, 2}),
          make_shape({2, 1, 3, 2, 2, 3, 2}),
          make_shape({2, 3, 1, 2, 3, 2, 1, 3})};
}

std::vector<double> random_values(int64_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> v(static_cast<size_t>(n));
  for (auto& x : v) x = u(rng);
  return v;
}

Coord unflatten(const Shape& s, int64_t flat) {
  Coord c{};
  for (int a = s.rank - 1; a >= 0; --a) {
    c[a] = flat % s.shape[a];
    flat /= s.shape[a];
  }
  return c;
}

// X[k] = sum_x f(x) prod_a s(k_a) cos(pi (x_a + 1/2) k_a / N_a), in long double.
std::vector<double> direct_dct(const Shape& s, const std::vector<double>& f) {
  const int64_t n = s.size();
  std::vector<double> out(static_cast<size_t>(n));
  for (int64_t k = 0; k < n; ++k) {
    const Coord kc = unflatten(s, k);
    long double acc = 0;
    for (int64_t x = 0; x < n; ++x) {
      const Coord xc = unflatten(s, x);
      long double w = 1;
      for (int a = 0; a < s.rank; ++a) {
        const long double N = static_cast<long double>(s.shape[a]);
        const long double scale = kc[a] == 0 ? std::sqrt(1.0L / N) : std::sqrt(2.0L / N);
        w *= scale * std::cos(std::numbers::pi_v<long double> * (xc[a] + 0.5L) * kc[a] / N);
      }
      acc += w * f[static_cast<size_t>(x)];
    }
    out[static_cast<size_t>(k)] = static_cast<double>(acc);
  }
  return out;
}

// FFTW's unnormalised REDFT10 on every axis, scaled to the orthonormal DCT-II.
// FFTW's REDFT10 is 2 sum x cos(...): the factor that makes coefficient k orthonormal.
double orthonormal_scale(const Shape& s, int64_t k) {
  const Coord kc = unflatten(s, k);
  double scale = 1;
  for (int a = 0; a < s.rank; ++a) {
    const double N = static_cast<double>(s.shape[a]);
    scale *= (kc[a] == 0 ? std::sqrt(1.0 / N) : std::sqrt(2.0 / N)) / 2.0;
  }
  return scale;
}

template <typename T>
std::vector<double> fftw_dct(const Shape& s, const std::vector<double>& f);

template <>
std::vector<double> fftw_dct<double>(const Shape& s, const std::vector<double>& f) {
  std::vector<int> n(static_cast<size_t>(s.rank));
  std::vector<fftw_r2r_kind> kinds(static_cast<size_t>(s.rank), FFTW_REDFT10);
  for (int a = 0; a < s.rank; ++a) n[static_cast<size_t>(a)] = static_cast<int>(s.shape[a]);
  std::vector<double> in = f, out(f.size());
  fftw_plan p = fftw_plan_r2r(s.rank, n.data(), in.data(), out.data(), kinds.data(), FFTW_ESTIMATE);
  fftw_execute(p);
  fftw_destroy_plan(p);
  for (int64_t k = 0; k < s.size(); ++k) {
    out[static_cast<size_t>(k)] *= orthonormal_scale(s, k);
  }
  return out;
}

template <>
std::vector<double> fftw_dct<float>(const Shape& s, const std::vector<double>& f) {
  std::vector<int> n(static_cast<size_t>(s.rank));
  std::vector<fftwf_r2r_kind> kinds(static_cast<size_t>(s.rank), FFTW_REDFT10);
  for (int a = 0; a < s.rank; ++a) n[static_cast<size_t>(a)] = static_cast<int>(s.shape[a]);
  std::vector<float> in(f.begin(), f.end()), out(f.size());
  fftwf_plan p = fftwf_plan_r2r(s.rank, n.data(), in.data(), out.data(), kinds.data(), FFTW_ESTIMATE);
  fftwf_execute(p);
  fftwf_destroy_plan(p);
  std::vector<double> res(f.size());
  for (int64_t k = 0; k < s.size(); ++k) {
    res[static_cast<size_t>(k)] = out[static_cast<size_t>(k)] * orthonormal_scale(s, k);
  }
  return res;
}

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

template <typename T>
std::vector<double> ours_forward(const Shape& s, const std::vector<double>& f) {
  std::vector<T> data(f.begin(), f.end()), scratch(f.size());
  dct_forward<T>(s.rank, s.shape, data, scratch);
  return {data.begin(), data.end()};
}

void expect_close(const std::vector<double>& got, const std::vector<double>& want, double rel, const char* what) {
  ASSERT_EQ(got.size(), want.size());
  const double scale = max_abs(want);
  for (size_t i = 0; i < got.size(); ++i) {
    ASSERT_NEAR(got[i], want[i], rel * scale) << what << " at " << i;
  }
}

TEST(Dct, DoubleMatchesDirectSumAndFftw) {
  unsigned seed = 1;
  for (const Shape& s : test_shapes()) {
    SCOPED_TRACE(testing::Message() << "rank " << s.rank << " size " << s.size());
    const auto f = random_values(s.size(), seed++);
    const auto ours = ours_forward<double>(s, f);
    expect_close(ours, direct_dct(s, f), 1e-12, "direct");
    expect_close(ours, fftw_dct<double>(s, f), 1e-12, "fftw");
  }
}

TEST(Dct, FloatMatchesFftwFloatAndDirectSum) {
  unsigned seed = 100;
  for (const Shape& s : test_shapes()) {
    SCOPED_TRACE(testing::Message() << "rank " << s.rank << " size " << s.size());
    const auto f = random_values(s.size(), seed++);
    const auto ours = ours_forward<float>(s, f);
    expect_close(ours, fftw_dct<float>(s, f), 1e-5, "fftwf");
    expect_close(ours, direct_dct(s, f), 1e-5, "direct");
  }
}

TEST(Dct, InverseUndoesForward) {
  unsigned seed = 200;
  for (const Shape& s : test_shapes()) {
    SCOPED_TRACE(testing::Message() << "rank " << s.rank << " size " << s.size());
    const auto f = random_values(s.size(), seed++);
    std::vector<double> coefs = ours_forward<double>(s, f), out(f.size()), scratch(f.size());
    dct_inverse<double>(s.rank, s.shape, s.shape, coefs, out, scratch);
    expect_close(out, f, 1e-13, "double round trip");
    std::vector<float> cf(coefs.begin(), coefs.end()), of(f.size()), sf(f.size());
    dct_inverse<float>(s.rank, s.shape, s.shape, cf, of, sf);
    expect_close({of.begin(), of.end()}, f, 1e-5, "float round trip");
  }
}

// The pruned inverse over a box of low frequencies equals the full inverse of the coefficients
// with everything outside the box set to zero.
TEST(Dct, PrunedInverseEqualsFullInverseOfZeroPaddedBox) {
  const Shape s = make_shape({5, 4, 7});
  Coord box = s.shape;
  box[0] = 2;
  box[1] = 4;
  box[2] = 3;
  const int64_t box_size = 2 * 4 * 3;
  const auto coefs = random_values(box_size, 7);
  std::vector<double> padded(static_cast<size_t>(s.size()), 0.0);
  for (int64_t i = 0; i < box_size; ++i) {
    const int64_t k0 = i / 12, k1 = (i / 3) % 4, k2 = i % 3;
    padded[static_cast<size_t>((k0 * 4 + k1) * 7 + k2)] = coefs[static_cast<size_t>(i)];
  }
  std::vector<double> want(padded.size()), got(padded.size()), scratch(padded.size());
  dct_inverse<double>(s.rank, s.shape, s.shape, padded, want, scratch);
  dct_inverse<double>(s.rank, s.shape, box, coefs, got, scratch);
  expect_close(got, want, 1e-14, "pruned");
}

// The inverse over the coefficient tree equals the dense inverse of the same coefficients
// (zero outside the tree), plus the offset: on every rank, with sparse and dense trees, on
// shapes that run every stage on whole slabs and on shapes whose last stages run on tiles
// (including a last, narrower tile).
TEST(Dct, TreeInverseEqualsDenseInverse) {
  std::vector<Shape> shapes = test_shapes();
  for (auto dims :
       std::vector<std::vector<int64_t>>{{3, 100}, {9, 10, 11}, {6, 7, 8, 9}, {3, 4, 5, 6, 7}, {5, 4, 3, 19, 19}}) {
    shapes.push_back(make_shape(dims));
  }
  std::mt19937 rng(11);
  for (const Shape& s : shapes) {
    for (int density : {5, 60}) {
      SCOPED_TRACE(testing::Message() << "rank " << s.rank << " size " << s.size() << " density " << density);
      Coord box = s.shape;
      for (int a = 0; a < s.rank; ++a) box[a] = 1 + static_cast<int64_t>(rng() % static_cast<unsigned>(s.shape[a]));
      // q over the whole shape, nonzero only inside the box; the tree reads the box.
      std::vector<int32_t> q(static_cast<size_t>(s.size()), 0);
      std::vector<double> coefs(q.size(), 0.0);
      for (int64_t i = 0; i < s.size(); ++i) {
        const Coord k = unflatten(s, i);
        bool inside = true;
        for (int a = 0; a < s.rank; ++a) inside = inside && k[a] < box[a];
        if (!inside || static_cast<int>(rng() % 100) >= density) continue;
        q[static_cast<size_t>(i)] = static_cast<int32_t>(rng() % 2001) - 1000;
      }
      q[0] = 17;  // at least one nonzero
      const float step = 0.01f;
      for (size_t i = 0; i < q.size(); ++i) coefs[i] = static_cast<double>(static_cast<float>(q[i]) * step);
      CoefficientTree tree;
      tree.assign_dense(s.rank, box, s.shape, q);
      std::vector<float> line_values(tree.values().size());
      for (size_t i = 0; i < line_values.size(); ++i) line_values[i] = static_cast<float>(tree.values()[i]) * step;
      std::vector<double> want(q.size()), scratch(q.size());
      dct_inverse<double>(s.rank, s.shape, s.shape, coefs, want, scratch);
      for (double& v : want) v += 0.5;
      std::vector<float> got(q.size(), -99.0f);
      TreeInverseScratch ts;
      dct_inverse_tree(s.shape, tree, line_values, 0.5f, got, &ts);
      expect_close({got.begin(), got.end()}, want, 1e-5, "tree inverse");
    }
  }
}

}  // namespace
}  // namespace cspz::detail
