// One guarantee on every path (doc/codec.md): whatever path a reader serves a free voxel by (the
// whole decode, a decoded cache slot, the DCT's sparse form, a region read, multilinear
// interpolation at the voxel's centre, the C API), its value meets the bound the file was
// compressed to, checked on every free voxel of a sampled 5-joint map against the raw values.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "../fuzz/aligned_bytes.h"
#include "../robot/test_scale.h"
#include "cspz/cspz.h"
#include "cspz/reader.h"
#include "cspz/sampler.h"
#include "dct_test_file.h"
#include "robot/default_inchworm.h"

namespace cspz {
namespace {

struct Layout {
  const char* name;
  FieldCodec codec;
  std::vector<int64_t> edge;  // empty: whole axes, one block
};

struct Served {
  std::string path;
  std::vector<float> values;  // per voxel, C order; forbidden voxels unread
};

// A budget below one decoded whole-axis block (59,049 floats, 7,776 at the small scale): such a
// block is held sparse.
constexpr size_t kSmallCache = 16384;

// Every free voxel through each read path.
std::vector<Served> serve(const std::vector<uint8_t>& file, const SampledSpace& raw, bool* sparse_used) {
  const Grid& g = raw.grid;
  const auto n = static_cast<size_t>(g.size());
  std::vector<Served> out;
  out.push_back({"whole decode", test::full_decode(file).field});
  std::vector<double> deg(static_cast<size_t>(g.rank()));
  for (size_t cache : {kSmallCache, size_t{64} << 20}) {
    const std::string at = cache == kSmallCache ? " (small cache)" : " (large cache)";
    auto r = Reader::open_memory(file, {.cache_bytes = cache}).value();
    Served point{"value_at" + at, std::vector<float>(n)}, linear{"linear at centres" + at, std::vector<float>(n)};
    for (size_t i = 0; i < n; ++i) {
      if (raw.forbidden[i] != 0) continue;
      const Coord v = g.voxel_of(static_cast<int64_t>(i));
      EXPECT_TRUE(r->value_at(v, &point.values[i]).is_ok());
      g.angles_of(v, deg);
      EXPECT_TRUE(r->value(deg, Interpolation::kLinear, &linear.values[i]).is_ok());
    }
    Served box{"read_box" + at, std::vector<float>(n)};
    std::vector<uint8_t> mask(n);
    EXPECT_TRUE(r->read_box(g.whole(), box.values, mask).is_ok());
    EXPECT_EQ(mask, raw.forbidden) << "lossless mask";
    if (cache == kSmallCache) *sparse_used = r->stats().blocks_sparse > 0;
    out.push_back(std::move(point));
    out.push_back(std::move(linear));
    out.push_back(std::move(box));
  }
  cspz_error err;
  size_t need = 0;
  EXPECT_EQ(cspz_work_size(file.data(), file.size(), kSmallCache, &need, &err), CSPZ_OK) << err.message;
  const fuzz::AlignedBytes work(need);
  cspz_reader* c = nullptr;
  EXPECT_EQ(cspz_open(file.data(), file.size(), kSmallCache, work.span().data(), need, &c, &err), CSPZ_OK)
      << err.message;
  Served nearest{"C API nearest", std::vector<float>(n)}, linear{"C API linear", std::vector<float>(n)};
  for (size_t i = 0; c != nullptr && i < n; ++i) {
    if (raw.forbidden[i] != 0) continue;
    g.angles_of(g.voxel_of(static_cast<int64_t>(i)), deg);
    EXPECT_EQ(cspz_value(c, deg.data(), deg.size(), CSPZ_NEAREST, &nearest.values[i], &err), CSPZ_OK);
    EXPECT_EQ(cspz_value(c, deg.data(), deg.size(), CSPZ_LINEAR, &linear.values[i], &err), CSPZ_OK);
  }
  cspz_close(c);
  out.push_back(std::move(nearest));
  out.push_back(std::move(linear));
  return out;
}

TEST(EveryReadPath, MeetsTheBoundOnEveryFreeVoxel) {
  const auto model = testing::default_inchworm(5);
  // 9^5 voxels; 6^5 under the sanitizers (CSPZ_TEST_SCALE=small), still above kSmallCache.
  const Grid grid = Grid::make(model->default_axes(test::scaled(9, 6))).value();
  const SampledSpace raw = sample_in_memory(*model, grid, {}).value();
  double max_free = 0.0;
  int64_t free = 0;
  for (size_t i = 0; i < raw.field.size(); ++i) {
    if (raw.forbidden[i] != 0) continue;
    max_free = std::max(max_free, std::abs(static_cast<double>(raw.field[i])));
    ++free;
  }
  ASSERT_GT(free, 0);
  ASSERT_LT(free, grid.size()) << "the map must have forbidden voxels";
  const std::vector<Layout> layouts = {{"dct, one whole-axis block", FieldCodec::kDct, {}},
                                       {"dct, 4^5 blocks", FieldCodec::kDct, {4}},
                                       {"tt", FieldCodec::kTt, {}}};
  const std::vector<RateControl> rates = {
      {RateMode::kMaxError, 1e-3}, {RateMode::kMaxAbsError, 2e-3 * max_free}, {RateMode::kRmse, 1e-3}};
  for (const Layout& l : layouts) {
    for (const RateControl& rate : rates) {
      const std::vector<uint8_t> file = test::pack_coded(raw, l.codec, l.edge, {4}, {}, rate);
      ASSERT_FALSE(file.empty()) << l.name;
      bool sparse_used = false;
      for (const Served& s : serve(file, raw, &sparse_used)) {
        double max_err = 0.0, sse = 0.0;
        for (size_t i = 0; i < raw.field.size(); ++i) {
          if (raw.forbidden[i] != 0) continue;
          const double e = std::abs(static_cast<double>(s.values[i]) - static_cast<double>(raw.field[i]));
          max_err = std::max(max_err, e);
          sse += e * e;
        }
        const std::string what =
            std::string(l.name) + ", rate mode " + std::to_string(static_cast<int>(rate.mode)) + ", " + s.path;
        switch (rate.mode) {
          case RateMode::kMaxError:
            EXPECT_LE(max_err, rate.value * max_free) << what;
            break;
          case RateMode::kMaxAbsError:
            EXPECT_LE(max_err, rate.value) << what;
            break;
          default:
            EXPECT_LE(std::sqrt(sse / static_cast<double>(free)), rate.value * max_free) << what;
            break;
        }
        EXPECT_GT(max_err, 0.0) << what << ": a lossy file";
      }
      if (l.codec == FieldCodec::kDct && l.edge.empty()) {
        EXPECT_TRUE(sparse_used) << "the sparse form was served";
      }
    }
  }
}

}  // namespace
}  // namespace cspz
