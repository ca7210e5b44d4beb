// The reader against a full decompress of the same file: every voxel, random points with
// interpolation, random boxes, eight threads, damaged blocks and bad input.
#include "cspz/reader.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <thread>

#include "cspz/box_decoder.h"
#include "test_space.h"

namespace cspz {
namespace {

struct Case {
  std::vector<Axis> axes;
  std::vector<int64_t> field_edge, mask_edge;
};

std::vector<Case> cases() {
  return {
      {{{-90, 90, 19}}, {4}, {7}},
      {{{-20, 20, 5}, {0, 30, 7}, {-10, 10, 3}}, {2, 3, 2}, {5, 2, 3}},
      {{{-90, 90, 7}, {-45, 45, 6}, {0, 40, 5}, {-30, 60, 9}}, {3, 4, 2, 4}, {2, 6, 5, 3}},
      {{{-90, 90, 4}, {-90, 90, 3}, {-90, 90, 5}, {-90, 90, 3}, {-90, 90, 4}, {-90, 90, 3}},
       {2, 2, 2, 2, 2, 2},
       {3, 3, 3, 3, 3, 3}},
  };
}

// What the reader is compared with: the whole file decoded at once by the container's decoder.
SampledSpace full_decompress(const std::vector<uint8_t>& bytes) {
  auto c = ContainerReader::open(MemoryFile::borrowing(bytes)).value();
  return decode_space(*c).value();
}

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

std::vector<double> random_angles(const Grid& g, std::mt19937_64& rng) {
  std::vector<double> q(static_cast<size_t>(g.rank()));
  for (int a = 0; a < g.rank(); ++a) {
    const Axis& ax = g.axis(a);
    // A quarter of the angles sit exactly on a sample, some at the ends.
    if (rng() % 4 == 0) {
      q[a] = ax.angle_deg(static_cast<int64_t>(rng() % static_cast<uint64_t>(ax.samples)));
    } else {
      q[a] = std::uniform_real_distribution<double>(ax.min_deg, ax.max_deg)(rng);
    }
  }
  return q;
}

// Multilinear interpolation by brute force over all 2^n corners of the cell, with the rule of
// Interpolation::kLinear (free corners of nonzero weight, renormalised; else the nearest).
double linear_reference(const SampledSpace& s, std::span<const double> q) {
  const Grid& g = s.grid;
  const int n = g.rank();
  Coord lo{};
  double f[kMaxRank] = {};
  for (int a = 0; a < n; ++a) {
    const Axis& ax = g.axis(a);
    if (ax.samples == 1) continue;
    const double t = (q[a] - ax.min_deg) / ax.step_deg();
    lo[a] = std::min<int64_t>(static_cast<int64_t>(std::floor(t)), ax.samples - 2);
    f[a] = t - static_cast<double>(lo[a]);
  }
  double sum = 0, wsum = 0;
  for (unsigned c = 0; c < (1u << n); ++c) {
    Coord v = lo;
    double w = 1;
    for (int a = 0; a < n; ++a) {
      const bool up = (c >> a) & 1;
      if (up && g.axis(a).samples == 1) w = 0;
      v[a] += up;
      w *= up ? f[a] : 1 - f[a];
    }
    if (w == 0) continue;
    const auto i = static_cast<size_t>(g.flat_index(v));
    if (s.forbidden[i]) continue;
    sum += w * s.field[i];
    wsum += w;
  }
  if (wsum == 0) return s.field[static_cast<size_t>(g.flat_index(g.nearest_voxel(q).value()))];
  return sum / wsum;
}

TEST(Reader, EveryVoxelEqualsTheFullDecompressBitForBit) {
  for (const Case& c : cases()) {
    const auto bytes = test::pack(test::irregular_space(c.axes), c.field_edge, c.mask_edge);
    const SampledSpace full = full_decompress(bytes);
    for (size_t budget : {size_t{0}, size_t{1} << 20}) {
      auto r = Reader::open_memory(bytes, {.cache_bytes = budget}).value();
      std::vector<double> q(static_cast<size_t>(full.grid.rank()));
      for (int64_t i = 0; i < full.grid.size(); ++i) {
        const Coord v = full.grid.voxel_of(i);
        full.grid.angles_of(v, q);
        float value = 0;
        bool free = false;
        Coord got;
        ASSERT_TRUE(r->voxel(q, &got).is_ok());
        ASSERT_EQ(full.grid.flat_index(got), i);
        ASSERT_TRUE(r->value(q, Interpolation::kNearest, &value).is_ok());
        ASSERT_TRUE(same_bits(value, full.field[static_cast<size_t>(i)])) << "voxel " << i;
        ASSERT_TRUE(r->is_free(q, &free).is_ok());
        ASSERT_EQ(free, full.forbidden[static_cast<size_t>(i)] == 0) << "voxel " << i;
        // At a sample, interpolation gives the sample's value (or, if forbidden, the nearest).
        ASSERT_TRUE(r->value(q, Interpolation::kLinear, &value).is_ok());
        ASSERT_TRUE(same_bits(value, full.field[static_cast<size_t>(i)])) << "voxel " << i;
      }
    }
  }
}

TEST(Reader, LinearInterpolationMatchesABruteForceReference) {
  std::mt19937_64 rng(11);
  for (const Case& c : cases()) {
    const auto bytes = test::pack(test::irregular_space(c.axes), c.field_edge, c.mask_edge);
    const SampledSpace full = full_decompress(bytes);
    auto r = Reader::open_memory(bytes, {.cache_bytes = 4096}).value();
    for (int k = 0; k < 3000; ++k) {
      const auto q = random_angles(full.grid, rng);
      float value;
      ASSERT_TRUE(r->value(q, Interpolation::kLinear, &value).is_ok());
      const double want = linear_reference(full, q);
      ASSERT_NEAR(value, want, 1e-6 * std::max(1.0, std::abs(want)));
    }
  }
}

TEST(Reader, RegionsEqualSlicesOfTheFullGrid) {
  std::mt19937_64 rng(12);
  for (const Case& c : cases()) {
    const auto bytes = test::pack(test::irregular_space(c.axes), c.field_edge, c.mask_edge);
    const SampledSpace full = full_decompress(bytes);
    const Grid& g = full.grid;
    auto r = Reader::open_memory(bytes, {.cache_bytes = 2048}).value();
    Region region;
    for (int k = 0; k < 300; ++k) {
      IndexBox box;
      for (int a = 0; a < g.rank(); ++a) {
        const auto n = static_cast<uint64_t>(g.shape()[a]);
        const int64_t x = static_cast<int64_t>(rng() % n), y = static_cast<int64_t>(rng() % n);
        box.lo[a] = std::min(x, y);
        // One box in five is a single voxel.
        box.hi[a] = k % 5 == 0 ? box.lo[a] + 1 : std::max(x, y) + 1;
      }
      ASSERT_TRUE(r->region(box, &region).is_ok());
      const auto n = static_cast<size_t>(box.voxels(g.rank()));
      std::vector<float> want_field(n);
      std::vector<uint8_t> want_mask(n);
      copy_box_out(g, box, full.field.data(), want_field.data());
      copy_box_out(g, box, full.forbidden.data(), want_mask.data());
      ASSERT_EQ(0, std::memcmp(region.field.data(), want_field.data(), n * sizeof(float)));
      ASSERT_EQ(region.forbidden, want_mask);
      for (int a = 0; a < g.rank(); ++a) ASSERT_EQ(region.shape[a], box.hi[a] - box.lo[a]);
    }
  }
}

TEST(Reader, NeighbourhoodIsTheBoxAroundTheNearestVoxelCutAtTheEdges) {
  const Case c = cases()[2];
  const auto bytes = test::pack(test::irregular_space(c.axes), c.field_edge, c.mask_edge);
  const SampledSpace full = full_decompress(bytes);
  auto r = Reader::open_memory(bytes).value();
  Region region;
  const std::vector<double> corner = {-90, 45, 20, -30};  // voxel (0, 5, 2, 0)
  ASSERT_TRUE(r->neighbourhood(corner, 2, &region).is_ok());
  const IndexBox want{{0, 3, 0, 0}, {3, 6, 5, 3}};
  for (int a = 0; a < 4; ++a) {
    EXPECT_EQ(region.box.lo[a], want.lo[a]);
    EXPECT_EQ(region.box.hi[a], want.hi[a]);
  }
  std::vector<float> want_field(static_cast<size_t>(want.voxels(4)));
  copy_box_out(full.grid, want, full.field.data(), want_field.data());
  EXPECT_EQ(region.field, want_field);
  EXPECT_EQ(r->neighbourhood(corner, -1, &region).code(), StatusCode::kInvalidArgument);
}

TEST(Reader, RegionInDegreesHoldsTheSamplesInside) {
  const Case c = cases()[1];
  const auto bytes = test::pack(test::irregular_space(c.axes), c.field_edge, c.mask_edge);
  auto r = Reader::open_memory(bytes).value();
  Region region;
  // Axis 0 samples every 10 deg, axis 1 every 5, axis 2 every 10.
  const std::vector<double> lo = {-15, 4, -10}, hi = {5, 16, 0};
  ASSERT_TRUE(r->region(lo, hi, &region).is_ok());
  EXPECT_EQ(region.box.lo[0], 1);
  EXPECT_EQ(region.box.hi[0], 3);
  EXPECT_EQ(region.box.lo[1], 1);
  EXPECT_EQ(region.box.hi[1], 4);
  EXPECT_EQ(region.box.lo[2], 0);
  EXPECT_EQ(region.box.hi[2], 2);
}

TEST(Reader, ReadsOnlyTheBlocksAQueryTouches) {
  const Case c = cases()[2];
  const auto bytes = test::pack(test::irregular_space(c.axes), c.field_edge, c.mask_edge);
  auto r = Reader::open_memory(bytes).value();
  const std::vector<double> q = {30, 9, 10, 0};  // voxel (4, 3, 1, 3)
  float v;
  bool free;
  ASSERT_TRUE(r->value(q, Interpolation::kNearest, &v).is_ok());
  ASSERT_TRUE(r->is_free(q, &free).is_ok());
  ASSERT_TRUE(r->value(q, Interpolation::kNearest, &v).is_ok());
  const auto& ct = r->container();
  const int64_t fb = ct.tiling(Section::kField).block_of_voxel({4, 3, 1, 3});
  const int64_t mb = ct.tiling(Section::kMask).block_of_voxel({4, 3, 1, 3});
  const ReaderStats st = r->stats();
  EXPECT_EQ(st.blocks_decoded, 2u);
  EXPECT_EQ(st.cache_hits, 1u);
  EXPECT_EQ(st.bytes_read, ct.entry(Section::kField, fb).size + ct.entry(Section::kMask, mb).size);
}

// One random query's answers, for comparing runs.
struct Answer {
  float nearest, linear;
  bool free;
  bool operator==(const Answer& o) const {
    return same_bits(nearest, o.nearest) && same_bits(linear, o.linear) && free == o.free;
  }
};

std::vector<Answer> answer_all(const Reader& r, const std::vector<std::vector<double>>& qs, size_t from, size_t step) {
  std::vector<Answer> out;
  for (size_t i = from; i < qs.size(); i += step) {
    Answer a{};
    const bool ok = r.value(qs[i], Interpolation::kNearest, &a.nearest).is_ok() &&
                    r.value(qs[i], Interpolation::kLinear, &a.linear).is_ok() && r.is_free(qs[i], &a.free).is_ok();
    if (!ok) a.nearest = std::nanf("");  // never equal to the single-thread answer
    out.push_back(a);
  }
  return out;
}

TEST(Reader, EightThreadsGiveTheAnswersOfOne) {
  std::mt19937_64 rng(13);
  const Case c = cases()[3];
  const auto bytes = test::pack(test::irregular_space(c.axes), c.field_edge, c.mask_edge);
  std::vector<std::vector<double>> qs;
  auto grid = Grid::make(c.axes).value();
  for (int i = 0; i < 8 * 800; ++i) qs.push_back(random_angles(grid, rng));
  // A budget of a few blocks: the threads keep evicting each other's blocks.
  auto one = Reader::open_memory(bytes, {.cache_bytes = 1024}).value();
  const auto want = answer_all(*one, qs, 0, 1);
  auto shared = Reader::open_memory(bytes, {.cache_bytes = 1024}).value();
  std::vector<std::vector<Answer>> got(8);
  std::vector<std::thread> threads;
  for (size_t t = 0; t < 8; ++t) threads.emplace_back([&, t] { got[t] = answer_all(*shared, qs, t, 8); });
  for (auto& th : threads) th.join();
  for (size_t t = 0; t < 8; ++t) {
    for (size_t k = 0; k < got[t].size(); ++k)
      ASSERT_TRUE(got[t][k] == want[t + 8 * k]) << "thread " << t << " query " << k;
  }
  EXPECT_GT(shared->stats().evictions, 0u);
}

// Flips one byte inside a block's stored bytes (the index and its checksum stay intact).
void damage_block(std::vector<uint8_t>& bytes, Section s, int64_t block) {
  auto c = ContainerReader::open(MemoryFile::borrowing(bytes)).value();
  bytes[c->entry(s, block).offset + c->entry(s, block).size / 2] ^= 0x40;
}

TEST(Reader, ADamagedBlockFailsTheQueriesThatTouchItOnly) {
  const Case c = cases()[2];
  const auto good = test::pack(test::irregular_space(c.axes), c.field_edge, c.mask_edge);
  const SampledSpace full = full_decompress(good);
  for (Section s : kSections) {
    auto bytes = good;
    const int64_t bad = 5;
    damage_block(bytes, s, bad);
    auto r = Reader::open_memory(bytes, {.cache_bytes = 0}, "damaged.cspz").value();
    const BlockTiling& tiling = r->container().tiling(s);
    int failures = 0;
    std::vector<double> q(4);
    for (int64_t i = 0; i < full.grid.size(); ++i) {
      const Coord v = full.grid.voxel_of(i);
      full.grid.angles_of(v, q);
      float value;
      bool free;
      const Status sv = r->value(q, Interpolation::kNearest, &value);
      const Status sf = r->is_free(q, &free);
      const Status& touched = s == Section::kField ? sv : sf;
      const Status& other = s == Section::kField ? sf : sv;
      ASSERT_TRUE(other.is_ok()) << other.to_string();
      if (tiling.block_of_voxel(v) == bad) {
        ASSERT_EQ(touched.code(), StatusCode::kCorruption);
        ASSERT_NE(touched.message().find(std::string(section_name(s)) + " block 5"), std::string::npos)
            << touched.message();
        ASSERT_NE(touched.message().find("damaged.cspz"), std::string::npos) << touched.message();
        ++failures;
      } else {
        ASSERT_TRUE(touched.is_ok()) << touched.to_string();
        ASSERT_TRUE(same_bits(value, full.field[static_cast<size_t>(i)]));
        ASSERT_EQ(free, full.forbidden[static_cast<size_t>(i)] == 0);
      }
    }
    EXPECT_EQ(failures, tiling.block_voxels(bad));
    // A region across the bad block fails too, and one beside it does not.
    Region region;
    EXPECT_EQ(r->region(full.grid.whole(), &region).code(), StatusCode::kCorruption);
    EXPECT_TRUE(r->region(tiling.block_box(bad + 1), &region).is_ok());
  }
}

TEST(Reader, BadFilesAreClearErrors) {
  const Case c = cases()[1];
  const auto bytes = test::pack(test::irregular_space(c.axes), c.field_edge, c.mask_edge);
  for (size_t cut : {size_t{0}, size_t{10}, bytes.size() / 2, bytes.size() - 1}) {
    const std::vector<uint8_t> truncated(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(cut));
    const Status st = Reader::open_memory(truncated, {}, "cut.cspz").status();
    EXPECT_EQ(st.code(), StatusCode::kCorruption) << cut;
    EXPECT_NE(st.message().find("cut.cspz"), std::string::npos) << st.message();
  }
  EXPECT_EQ(Reader::open(CSPZ_SOURCE_DIR).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(Reader::open(std::string(CSPZ_SOURCE_DIR) + "/no/such.cspz").status().code(), StatusCode::kNotFound);
}

TEST(Reader, BadAnglesAreClearErrorsOrClampedWhenAsked) {
  const Case c = cases()[1];  // axes [-20, 20], [0, 30], [-10, 10]
  const auto bytes = test::pack(test::irregular_space(c.axes), c.field_edge, c.mask_edge);
  const SampledSpace full = full_decompress(bytes);
  auto r = Reader::open_memory(bytes).value();
  float v;
  bool free;
  auto expect_error = [&](std::vector<double> q, const std::string& words) {
    for (Interpolation i : {Interpolation::kNearest, Interpolation::kLinear}) {
      const Status st = r->value(q, i, &v);
      EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
      EXPECT_NE(st.message().find(words), std::string::npos) << st.message();
    }
    EXPECT_EQ(r->is_free(q, &free).code(), StatusCode::kInvalidArgument);
  };
  expect_error({0, 0}, "expected 3 angles, got 2");
  expect_error({0, 0, 0, 0}, "expected 3 angles, got 4");
  expect_error({0, std::nan(""), 0}, "angle 2 is NaN");
  expect_error({0, 31, 0}, "outside");
  expect_error({-20.5, 0, 0}, "outside");

  auto clamped = Reader::open_memory(bytes, {.clamp = true}).value();
  const std::vector<double> far = {-1e9, 45, 10.5};  // clamps to voxel (0, 6, 2)
  const float want = full.field[static_cast<size_t>(full.grid.flat_index({0, 6, 2}))];
  ASSERT_TRUE(clamped->value(far, Interpolation::kNearest, &v).is_ok());
  EXPECT_TRUE(same_bits(v, want));
  ASSERT_TRUE(clamped->value(far, Interpolation::kLinear, &v).is_ok());
  EXPECT_TRUE(same_bits(v, want));
  const std::vector<double> nan_angle = {std::nan(""), 0, 0};
  EXPECT_EQ(clamped->value(nan_angle, Interpolation::kNearest, &v).code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace cspz
