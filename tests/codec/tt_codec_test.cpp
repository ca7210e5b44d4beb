// The tt field codec against independent computations: TTs of known ranks, a closed-form
// trigonometric field, NaN at forbidden voxels, noisy and kinked fields in every rate mode,
// point values equal to the whole-grid decode bit for bit, and the registry's decoder.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>
#include <numbers>
#include <random>
#include <vector>

#include "../robot/test_scale.h"
#include "codec/tt_compress.h"
#include "codec/tt_decompose.h"
#include "codec/tt_encoder.h"
#include "codec/tt_field_decoder.h"
#include "codec/tt_payload.h"
#include "codec/tt_round.h"
#include "cspz/codec.h"
#include "cspz/container.h"

// Counts heap allocations while armed (point evaluation must make none).
namespace {
std::atomic<bool> g_count_allocations{false};
std::atomic<int64_t> g_allocations{0};
}  // namespace

// The replacements pair malloc with free; GCC cannot see that through operator new.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(size_t n) {
  if (g_count_allocations.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, size_t) noexcept { std::free(p); }

namespace cspz {
namespace {

using detail::TtBound;
using detail::TtBoundKind;

class KeepBlock final : public BlockSink {
 public:
  Status put_block(int64_t block, std::span<const uint8_t> bytes) override {
    if (block != 0) return Status::internal("tt writes one block");
    payload.assign(bytes.begin(), bytes.end());
    return Status::ok();
  }
  std::vector<uint8_t> payload;
};

// A tensor train of `rank` cores of the given shape and bond ranks (bonds[0] and bonds[rank]
// are 1), its entries standard normal.
detail::TtCores random_tt(std::mt19937& rng, int rank, const Coord& shape, const std::vector<int>& bonds) {
  std::normal_distribution<double> normal;
  detail::TtCores tt;
  tt.rank = rank;
  tt.shape = shape;
  for (int k = 0; k <= rank; ++k) tt.bond[k] = bonds[static_cast<size_t>(k)];
  for (int k = 0; k < rank; ++k) {
    tt.cores.emplace_back(static_cast<size_t>(tt.shape[k] * tt.bond[k] * tt.bond[k + 1]));
    for (double& x : tt.cores.back()) x = normal(rng);
  }
  return tt;
}

SampledSpace empty_space(int rank, int64_t samples) {
  SampledSpace s;
  std::vector<Axis> axes(static_cast<size_t>(rank), Axis{-90.0, 90.0, samples});
  s.grid = *Grid::make(axes);
  s.field.assign(static_cast<size_t>(s.grid.size()), 0.0f);
  s.forbidden.assign(s.field.size(), 0);
  return s;
}

// The inchworm-like torque: sum over links of c_k cos(theta_k), theta_k the cumulative angle.
double torque(const Grid& g, const Coord& v) {
  double theta = 0.0, tau = 0.0;
  for (int a = 0; a < g.rank(); ++a) {
    theta += g.axis(a).angle_deg(v[a]) * std::numbers::pi / 180.0;
    tau += (1.0 + 0.3 * a) * std::cos(theta + 0.4) + 0.2 * std::sin(2.0 * theta);
  }
  return tau;
}

SampledSpace trig_space(int rank, int64_t samples, bool forbid_nan) {
  SampledSpace s = empty_space(rank, samples);
  for (int64_t i = 0; i < s.grid.size(); ++i) {
    const Coord v = s.grid.voxel_of(i);
    s.field[static_cast<size_t>(i)] = static_cast<float>(torque(s.grid, v));
    double r2 = 0.0;
    for (int a = 0; a < rank; ++a)
      r2 += std::pow(static_cast<double>(v[a]) / static_cast<double>(samples - 1) - 0.8, 2);
    if (r2 < 0.3) {
      s.forbidden[static_cast<size_t>(i)] = 1;
      if (forbid_nan) s.field[static_cast<size_t>(i)] = std::numeric_limits<float>::quiet_NaN();
    }
  }
  return s;
}

std::vector<float> decode(const SampledSpace& s, const TtCompressResult& r, const std::vector<uint8_t>& payload) {
  detail::TtFieldDecoder dec(r.params, r.tiling);
  std::vector<float> out(s.field.size());
  EXPECT_TRUE(dec.decode_block(0, payload, out).is_ok());
  return out;
}

TEST(TtEval, WholeGridWalkEqualsPointProductBitForBit) {
  std::mt19937 rng(7);
  const detail::TtCores tt = random_tt(rng, 4, {5, 3, 4, 6, 1, 1, 1, 1}, {1, 2, 3, 2, 1});
  const detail::TtView v = tt.view();
  Grid g = *Grid::make({{0, 1, 5}, {0, 1, 3}, {0, 1, 4}, {0, 1, 6}});
  int64_t seen = 0;
  detail::for_each_tt_product(v, [&](int64_t flat, double product) {
    EXPECT_EQ(flat, seen++);
    const Coord c = g.voxel_of(flat);
    EXPECT_EQ(product, detail::tt_product(v, c));
    // Independently: the full sum over bond indices.
    double sum = 0.0;
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 3; ++b)
        for (int e = 0; e < 2; ++e)
          sum += tt.cores[0][static_cast<size_t>(c[0] * 2 + a)] *
                 tt.cores[1][static_cast<size_t>((c[1] * 2 + a) * 3 + b)] *
                 tt.cores[2][static_cast<size_t>((c[2] * 3 + b) * 2 + e)] *
                 tt.cores[3][static_cast<size_t>(c[3] * 2 + e)];
    EXPECT_NEAR(product, sum, 1e-12 * (1.0 + std::abs(sum)));
  });
  EXPECT_EQ(seen, g.size());
  // Interpolation: exact at grid points, the mean of the cell's corners at its centre.
  const double at[4] = {2.0, 1.0, 3.0, 5.0};
  EXPECT_EQ(detail::tt_interpolate(v, at), detail::tt_product(v, {2, 1, 3, 5}));
  const double mid[4] = {1.5, 0.5, 2.5, 4.5};
  double mean = 0.0;
  for (int corner = 0; corner < 16; ++corner) {
    Coord c{1, 0, 2, 4};
    for (int a = 0; a < 4; ++a) c[a] += (corner >> a) & 1;
    mean += detail::tt_product(v, c) / 16.0;
  }
  EXPECT_NEAR(detail::tt_interpolate(v, mid), mean, 1e-12);
}

TEST(TtCodec, RandomTtIsRecoveredWithinBoundAndKnownRanks) {
  std::mt19937 rng(11);
  const detail::TtCores truth = random_tt(rng, 5, {8, 7, 9, 6, 8, 1, 1, 1}, {1, 2, 3, 3, 2, 1});
  SampledSpace s;
  s.grid = *Grid::make({{0, 1, 8}, {0, 1, 7}, {0, 1, 9}, {0, 1, 6}, {0, 1, 8}});
  s.field.resize(static_cast<size_t>(s.grid.size()));
  s.forbidden.assign(s.field.size(), 0);
  detail::for_each_tt_product(
      truth.view(), [&](int64_t flat, double p) { s.field[static_cast<size_t>(flat)] = static_cast<float>(p); });
  for (double e : {1e-3, 1e-5}) {
    CompressOptions o;
    o.rate = {RateMode::kMaxError, e};
    KeepBlock sink;
    auto r = compress_field_tt(s, o, sink);
    ASSERT_TRUE(r.is_ok()) << r.status().to_string();
    for (int k = 1; k < 5; ++k) EXPECT_LE(r->bond[k], truth.bond[k]) << "bond " << k << " at " << e;
    const std::vector<float> out = decode(s, *r, sink.payload);
    const double bound = e * s.max_abs_free();
    for (size_t i = 0; i < out.size(); ++i) ASSERT_LE(std::abs(static_cast<double>(out[i]) - s.field[i]), bound) << i;
    EXPECT_LE(r->stats.max_abs_error, bound);
  }
}

TEST(TtCodec, TrigFieldMeetsBoundAgainstClosedFormWithNanForbidden) {
  const SampledSpace s = trig_space(6, 8, /*forbid_nan=*/true);
  ASSERT_GT(s.forbidden_fraction(), 0.01);
  for (double e : {1e-3, 1e-4}) {
    CompressOptions o;
    o.rate = {RateMode::kMaxError, e};
    KeepBlock sink;
    auto r = compress_field_tt(s, o, sink);
    ASSERT_TRUE(r.is_ok()) << r.status().to_string();
    const std::vector<float> out = decode(s, *r, sink.payload);
    const double norm = s.max_abs_free();
    for (int64_t i = 0; i < s.grid.size(); ++i) {
      if (s.forbidden[static_cast<size_t>(i)]) continue;
      const double exact = torque(s.grid, s.grid.voxel_of(i));
      ASSERT_LE(std::abs(out[static_cast<size_t>(i)] - exact), e * norm + 1e-6 * norm) << i;
    }
    std::printf("trig field at %g: %zu bytes, %lld corrections\n", e, sink.payload.size(),
                static_cast<long long>(r->corrections));
  }
}

// A rank-4 field with a kink (|q0 - q1|) and uniform noise of 2% of its range.
SampledSpace rough_space(int64_t samples = 11) {
  SampledSpace s = trig_space(4, samples, false);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> noise(-0.02, 0.02);
  for (int64_t i = 0; i < s.grid.size(); ++i) {
    const Coord v = s.grid.voxel_of(i);
    s.field[static_cast<size_t>(i)] +=
        static_cast<float>(0.3 * std::abs(static_cast<double>(v[0] - v[1])) + noise(rng));
  }
  return s;
}

TEST(TtCodec, RoughFieldMeetsEveryRateMode) {
  // 7^4 voxels under the sanitizers (their encodes run about 50 times slower), 11^4 otherwise.
  const SampledSpace s = rough_space(test::scaled(11, 7));
  const double norm = s.max_abs_free();
  const struct {
    RateMode mode;
    double value;
  } cases[] = {{RateMode::kMaxError, 1e-3}, {RateMode::kMaxError, 3e-2}, {RateMode::kMaxAbsError, 0.01},
               {RateMode::kRmse, 1e-3},     {RateMode::kRmse, 1e-2},     {RateMode::kTargetBytes, 3000}};
  for (const auto& c : cases) {
    CompressOptions o;
    o.rate = {c.mode, c.value};
    KeepBlock sink;
    auto r = compress_field_tt(s, o, sink);
    ASSERT_TRUE(r.is_ok()) << r.status().to_string();
    const std::vector<float> out = decode(s, *r, sink.payload);
    double max_abs = 0.0, sum_sq = 0.0;
    int64_t n = 0;
    for (size_t i = 0; i < out.size(); ++i) {
      if (s.forbidden[i]) continue;
      const double e = static_cast<double>(out[i]) - s.field[i];
      max_abs = std::max(max_abs, std::abs(e));
      sum_sq += e * e;
      ++n;
    }
    const double rmse = std::sqrt(sum_sq / static_cast<double>(n));
    EXPECT_EQ(max_abs, r->stats.max_abs_error);
    if (c.mode == RateMode::kMaxError) {
      EXPECT_LE(max_abs, c.value * norm);
    }
    if (c.mode == RateMode::kMaxAbsError) {
      EXPECT_LE(max_abs, c.value);
    }
    if (c.mode == RateMode::kRmse) {
      EXPECT_LE(rmse, c.value * norm);
    }
    if (c.mode == RateMode::kTargetBytes) {
      EXPECT_LE(sink.payload.size(), 3000u);
    }
  }
  CompressOptions o;
  o.rate = {RateMode::kThreshold, 1.0};
  KeepBlock sink;
  const auto r = compress_field_tt(s, o, sink);
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(r.status().message().find("the dct codec's"), std::string::npos);
  o.rate = {RateMode::kMaxError, 1e-3};
  o.block_edge = {4};
  EXPECT_EQ(compress_field_tt(s, o, sink).status().code(), StatusCode::kInvalidArgument);
}

// The walk sums the last core across a run of voxels from its transposed copy, or one voxel at a
// time when the copy does not fit (a last axis of more than LastCoreRows::kMaxColumns samples, or
// more than kMaxEntries entries in the last core); every way gives tt_product's bits, in runs
// that cover the grid in order.
TEST(TtEval, WalkEqualsPointProductOnEveryLastCoreShape) {
  std::mt19937 rng(11);
  struct Case {
    Coord shape;
    std::vector<int> bonds;
  };
  const int64_t long_axis = detail::LastCoreRows::kMaxColumns + 188;
  for (const Case& c : {Case{{4, 3, 19}, {1, 3, 4, 1}}, Case{{3, 2, long_axis}, {1, 2, 3, 1}},
                        Case{{2, 3, 50}, {1, 2, 40, 1}}, Case{{long_axis}, {1, 1}}}) {
    const int rank = static_cast<int>(c.bonds.size()) - 1;
    const detail::TtCores tt = random_tt(rng, rank, c.shape, c.bonds);
    const detail::TtView v = tt.view();
    std::vector<Axis> axes;
    for (int a = 0; a < rank; ++a) axes.push_back({0, 1, c.shape[a]});
    const Grid g = *Grid::make(axes);
    int64_t next = 0, wrong = 0;
    detail::for_each_tt_run(v, [&](int64_t flat, const double* products, int64_t n) {
      EXPECT_EQ(flat, next);
      for (int64_t k = 0; k < n; ++k) wrong += products[k] != detail::tt_product(v, g.voxel_of(flat + k));
      next = flat + n;
    });
    EXPECT_EQ(next, g.size());
    EXPECT_EQ(wrong, 0);
  }
}

// The encoder's walks (the corrections, the refills of the forbidden voxels) run on threads over
// slabs of axis 0 and join them in order: 1, 2 and 3 threads write the same bytes, corrections,
// imputation and the rmse mode's sum of squares included.
TEST(TtCodec, ThreadsDoNotChangeTheBytes) {
  const SampledSpace s = rough_space(test::scaled(11, 7));
  ASSERT_GT(std::count(s.forbidden.begin(), s.forbidden.end(), 1), 0);
  for (const RateControl rate : {RateControl{RateMode::kMaxError, 1e-3}, RateControl{RateMode::kRmse, 1e-2}}) {
    std::vector<uint8_t> first;
    for (int threads : {1, 2, 3}) {
      CompressOptions o;
      o.rate = rate;
      o.threads = threads;
      KeepBlock sink;
      auto r = compress_field_tt(s, o, sink);
      ASSERT_TRUE(r.is_ok()) << r.status().to_string();
      if (rate.mode == RateMode::kMaxError) {
        EXPECT_GT(r->corrections, 0);
      }
      if (threads == 1) {
        first = sink.payload;
      } else {
        EXPECT_TRUE(sink.payload == first) << threads << " threads";
      }
    }
  }
}

TEST(TtCodec, PointValuesEqualWholeGridDecodeBitForBit) {
  const SampledSpace s = rough_space();
  CompressOptions o;
  o.rate = {RateMode::kMaxError, 1e-3};
  KeepBlock sink;
  auto r = compress_field_tt(s, o, sink);
  ASSERT_TRUE(r.is_ok());
  ASSERT_GT(r->corrections, 0);  // the noise needs corrections
  detail::TtFieldDecoder dec(r->params, r->tiling);
  std::vector<float> whole(s.field.size());
  ASSERT_TRUE(dec.decode_block(0, sink.payload, whole).is_ok());
  detail::TtDecoded decoded;
  ASSERT_TRUE(detail::decode_tt_payload(sink.payload, 4, s.grid.shape(), &decoded).is_ok());
  std::vector<double> walked(s.field.size());
  detail::for_each_tt_value(decoded.view(), [&](int64_t flat, double v) { walked[static_cast<size_t>(flat)] = v; });

  std::vector<uint8_t> scratch(dec.scratch_bytes());
  alignas(64) static uint8_t slot[1 << 20];
  BlockForm form = BlockForm::kDecoded;
  ASSERT_TRUE(dec.load_block(0, sink.payload, 1000, slot, scratch, &form).is_ok());
  ASSERT_EQ(form, BlockForm::kSparse);
  EXPECT_EQ(dec.sparse_terms(slot), static_cast<uint64_t>(decoded.header.multiplies_per_voxel()));
  g_allocations = 0;
  g_count_allocations = true;
  for (int64_t i = 0; i < s.grid.size(); ++i) {
    const Coord c = s.grid.voxel_of(i);
    const double point = dec.sparse_value(slot, c);
    if (point != walked[static_cast<size_t>(i)] || static_cast<float>(point) != whole[static_cast<size_t>(i)]) {
      g_count_allocations = false;
      FAIL() << "voxel " << i;
    }
  }
  g_count_allocations = false;
  EXPECT_EQ(g_allocations.load(), 0);
  // sparse_bytes tells the slot the sparse form needs, to the byte.
  const Result<size_t> need = dec.sparse_bytes(0, sink.payload);
  ASSERT_TRUE(need.is_ok());
  std::vector<double> exact(*need / sizeof(double) + 1);
  const std::span<uint8_t> exact_slot(reinterpret_cast<uint8_t*>(exact.data()), *need);
  ASSERT_TRUE(dec.load_block(0, sink.payload, 1000, exact_slot, scratch, &form).is_ok());
  EXPECT_EQ(form, BlockForm::kSparse);
  EXPECT_EQ(dec.sparse_value(exact_slot.data(), s.grid.voxel_of(7)), walked[7]);
  // A byte less, and it is not held sparse (decoded when the floats fit, else refused).
  const Status smaller = dec.load_block(0, sink.payload, 1000, exact_slot.first(*need - 1), scratch, &form);
  if (smaller.is_ok()) {
    EXPECT_EQ(form, BlockForm::kDecoded);
  } else {
    EXPECT_EQ(smaller.code(), StatusCode::kInvalidArgument);
  }
  // A slot too small for the sparse form, but large enough for the floats: decoded.
  std::vector<uint8_t> big(whole.size() * sizeof(float) + 64);
  ASSERT_TRUE(dec.load_block(0, sink.payload, 0, big, scratch, &form).is_ok());
  EXPECT_EQ(form, BlockForm::kDecoded);
  EXPECT_EQ(std::memcmp(big.data(), whole.data(), whole.size() * sizeof(float)), 0);
}

TEST(TtCodec, RegistryMakesTheDecoder) {
  auto id = codec_id_of(Section::kField, "tt");
  ASSERT_TRUE(id.is_ok());
  EXPECT_EQ(*id, detail::kTtFieldCodecId);
  const SampledSpace s = trig_space(3, 9, false);
  ContainerMetadata m;
  m.grid = s.grid;
  detail::TtCodecParams p;
  p.normalisation = 2.0;
  p.ranks = {1, 1};
  m.section(Section::kField) = {"tt", *id, {9, 9, 9}, p.to_json()};
  auto tiling = BlockTiling::make(s.grid, std::vector<int64_t>{9, 9, 9});
  ASSERT_TRUE(tiling.is_ok());
  auto dec = make_field_decoder(DecoderContext{m, Section::kField, *tiling, true});
  ASSERT_TRUE(dec.is_ok()) << dec.status().to_string();
  EXPECT_NE((*dec)->sparse_form(), nullptr);
  auto tiles = BlockTiling::make(s.grid, std::vector<int64_t>{3});
  EXPECT_EQ(make_field_decoder(DecoderContext{m, Section::kField, *tiles, true}).status().code(),
            StatusCode::kCorruption);
  m.section(Section::kField).params =
      R"({"codec_version":)" + std::to_string(detail::kTtCodecVersion + 1) + R"(,"normalisation":1,"ranks":[1,1]})";
  EXPECT_EQ(make_field_decoder(DecoderContext{m, Section::kField, *tiling, true}).status().code(),
            StatusCode::kUnsupported);
}

TEST(TtRound, KeepsTheTensorAndLowersRedundantRanks) {
  // Rounding with a tiny threshold keeps the tensor and never raises a bond.
  const SampledSpace s = trig_space(3, 9, false);
  std::vector<double> values(s.field.begin(), s.field.end());
  detail::TtSvdOptions svd;
  const detail::TtCores full = detail::tt_svd_dense(3, s.grid.shape(), values, svd);
  const detail::TtCores rounded = detail::tt_round(full, 1e-9 * 81);
  std::vector<double> a(values.size()), b(values.size());
  detail::for_each_tt_product(full.view(), [&](int64_t f, double v) { a[static_cast<size_t>(f)] = v; });
  detail::for_each_tt_product(rounded.view(), [&](int64_t f, double v) { b[static_cast<size_t>(f)] = v; });
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_NEAR(a[i], values[i], 1e-6);
    ASSERT_NEAR(b[i], values[i], 1e-6);
  }
  for (int k = 1; k < 3; ++k) EXPECT_LE(rounded.bond[k], full.bond[k]);
}

}  // namespace
}  // namespace cspz
