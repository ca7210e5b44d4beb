// TT-cross (src/codec/tt_cross.h): a train built from a few of a function's values, checked on
// every voxel against the function itself: a sum of separable terms, whose TT ranks are known,
// and the 4-joint inchworm's torque, against the sampler's grid.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "../robot/default_inchworm.h"
#include "codec/tt_cross.h"
#include "cspz/sampler.h"

namespace cspz {
namespace {

using detail::TtCrossOptions;
using detail::TtCrossResult;
using detail::TtSampler;

// Over all voxels of `shape`: the largest |train - f|.
template <typename F>
double max_error(const TtCrossResult& r, int rank, const Coord& shape, F f) {
  const detail::TtView view = r.cores.view();
  IndexBox box;
  for (int a = 0; a < rank; ++a) box.hi[a] = shape[a];
  Coord v{};
  double worst = 0.0;
  do {
    worst = std::max(worst, std::abs(detail::tt_product(view, v) - f(v)));
  } while (next_coord(rank, box.lo, box.hi, v) >= 0);
  return worst;
}

// A sampler that evaluates f at each voxel asked.
template <typename F>
TtSampler sampler_of(F f) {
  return [f](std::span<const Coord> voxels, std::span<double> values) {
    for (size_t i = 0; i < voxels.size(); ++i) values[i] = f(voxels[i]);
    return Status::ok();
  };
}

int64_t voxels_of(int rank, const Coord& shape) {
  int64_t n = 1;
  for (int a = 0; a < rank; ++a) n *= shape[a];
  return n;
}

TEST(TtCross, ASumOfThreeSeparableTermsIsRecoveredWithRanksThreeOnEveryVoxel) {
  const int rank = 6;
  const Coord shape{12, 11, 10, 13, 9, 8};
  // f = sum_t c_t prod_a cos(w_ta i_a + p_ta): TT rank 3 at every inner bond.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.2, 1.0);
  double w[3][6], p[3][6], c[3];
  for (int t = 0; t < 3; ++t) {
    c[t] = 1.0 + t;
    for (int a = 0; a < rank; ++a) {
      w[t][a] = u(rng);
      p[t][a] = 3.0 * u(rng);
    }
  }
  const auto f = [&](const Coord& v) {
    double s = 0.0;
    for (int t = 0; t < 3; ++t) {
      double term = c[t];
      for (int a = 0; a < rank; ++a) term *= std::cos(w[t][a] * static_cast<double>(v[a]) + p[t][a]);
      s += term;
    }
    return s;
  };
  const TtSampler sampler = sampler_of(f);
  TtCrossOptions options;
  options.tolerance = 1e-10;
  const Result<TtCrossResult> r = detail::tt_cross(rank, shape, sampler, options);
  ASSERT_TRUE(r.is_ok()) << r.status().to_string();
  for (int k = 1; k < rank; ++k) EXPECT_EQ(r->cores.bond[k], 3) << "bond " << k;
  EXPECT_LT(max_error(*r, rank, shape, f), 1e-9);
  // A few thousand values of a grid of 1.5 million.
  EXPECT_LT(r->evaluations, voxels_of(rank, shape) / 20);
  EXPECT_LE(r->sweeps, 3);
}

TEST(TtCross, BondsCappedBelowTheFunctionsRankStayCapped) {
  const Coord shape{9, 9, 9, 9};
  const auto f = [](const Coord& v) {
    double s = 0.0;
    for (int t = 1; t <= 4; ++t) {
      double term = 1.0;
      for (int a = 0; a < 4; ++a) term *= std::sin(0.3 * t * static_cast<double>(v[a] + a) + t);
      s += term;
    }
    return s;
  };
  const TtSampler sampler = sampler_of(f);
  TtCrossOptions options;
  options.max_bond = 2;
  const TtCrossResult r = detail::tt_cross(4, shape, sampler, options).value();
  for (int k = 1; k < 4; ++k) EXPECT_LE(r.cores.bond[k], 2) << "bond " << k;
  options.max_bond = 8;
  const TtCrossResult full = detail::tt_cross(4, shape, sampler, options).value();
  EXPECT_LT(max_error(full, 4, shape, f), 1e-9);
}

TEST(TtCross, TheFourJointInchwormTorqueEqualsItsSampledGrid) {
  const auto model = testing::default_inchworm(4);
  const Grid grid = Grid::make(model->default_axes(19)).value();
  const SampledSpace sampled = sample_in_memory(*model, grid, {}).value();
  const int rank = grid.rank();
  auto evaluator = model->make_evaluator(FieldKind::kTau1);
  const TtSampler sampler = [&](std::span<const Coord> voxels, std::span<double> values) {
    std::vector<double> deg(static_cast<size_t>(rank));
    for (size_t i = 0; i < voxels.size(); ++i) {
      grid.angles_of(voxels[i], deg);
      bool forbidden = false;
      CSPZ_RETURN_IF_ERROR(evaluator->evaluate(deg, &values[i], &forbidden));
    }
    return Status::ok();
  };
  TtCrossOptions options;
  options.tolerance = 1e-9;
  const TtCrossResult r = detail::tt_cross(rank, grid.shape(), sampler, options).value();
  double largest = 0.0;
  for (float v : sampled.field) largest = std::max(largest, static_cast<double>(std::abs(v)));
  // The sampled grid is float32: equal to its rounding.
  const double err = max_error(r, rank, grid.shape(), [&](const Coord& v) {
    return static_cast<double>(sampled.field[static_cast<size_t>(grid.flat_index(v))]);
  });
  EXPECT_LT(err, 1e-6 * largest);
  EXPECT_LT(r.evaluations, grid.size() / 2);
}

TEST(TtCross, BadArgumentsAndFailingSamplersAreErrors) {
  const TtSampler ok = [](std::span<const Coord>, std::span<double> values) {
    for (double& v : values) v = 1.0;
    return Status::ok();
  };
  EXPECT_EQ(detail::tt_cross(0, Coord{}, ok, {}).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(detail::tt_cross(2, Coord{3, 0}, ok, {}).status().code(), StatusCode::kInvalidArgument);
  TtCrossOptions bad;
  bad.max_bond = 0;
  EXPECT_EQ(detail::tt_cross(2, Coord{3, 3}, ok, bad).status().code(), StatusCode::kInvalidArgument);
  const TtSampler failing = [](std::span<const Coord>, std::span<double>) { return Status::internal("model failed"); };
  EXPECT_EQ(detail::tt_cross(3, Coord{3, 3, 3}, failing, {}).status().code(), StatusCode::kInternal);
  const TtSampler nan = [](std::span<const Coord>, std::span<double> values) {
    for (double& v : values) v = std::nan("");
    return Status::ok();
  };
  EXPECT_EQ(detail::tt_cross(3, Coord{3, 3, 3}, nan, {}).status().code(), StatusCode::kInvalidArgument);
  // Rank 1: the fibre itself.
  const TtCrossResult one = detail::tt_cross(1, Coord{5}, ok, {}).value();
  EXPECT_EQ(one.evaluations, 5);
  EXPECT_EQ(detail::tt_product(one.cores.view(), Coord{3}), 1.0);
}

}  // namespace
}  // namespace cspz
