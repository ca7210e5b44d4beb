// Grid and tiling, checked for every rank 1..8 against brute-force enumeration.
#include "cspz/grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

namespace cspz {
namespace {

// A small random grid of the given rank (2..4 samples per axis, some one-sample axes).
Grid random_grid(int rank, std::mt19937& rng) {
  std::vector<Axis> axes;
  for (int a = 0; a < rank; ++a) {
    const int64_t n = std::uniform_int_distribution<int>(1, 5)(rng);
    const double lo = std::uniform_int_distribution<int>(-90, 0)(rng);
    axes.push_back({lo, n == 1 ? lo : lo + 10.0 * static_cast<double>(n - 1), n});
  }
  return Grid::make(axes).value();
}

// Every voxel of the grid in C order, by nested counting written independently of the class.
std::vector<Coord> all_voxels(const Grid& g) {
  std::vector<Coord> out;
  Coord c{};
  std::function<void(int)> rec = [&](int a) {
    if (a == g.rank()) {
      out.push_back(c);
      return;
    }
    for (int64_t i = 0; i < g.axis(a).samples; ++i) {
      c[a] = i;
      rec(a + 1);
    }
  };
  rec(0);
  return out;
}

TEST(Grid, RejectsBadAxes) {
  EXPECT_FALSE(Grid::make({}).is_ok());
  EXPECT_FALSE(Grid::make(std::vector<Axis>(9, Axis{-90, 90, 19})).is_ok());
  EXPECT_FALSE(Grid::make({{-90, 90, 0}}).is_ok());
  EXPECT_FALSE(Grid::make({{90, -90, 19}}).is_ok());
  EXPECT_FALSE(Grid::make({{0, 10, 1}}).is_ok());
  EXPECT_FALSE(Grid::make({{NAN, 10, 3}}).is_ok());
  EXPECT_FALSE(Grid::make(std::vector<Axis>(8, Axis{0, 1, 1 << 20})).is_ok());  // 2^160 voxels
  EXPECT_TRUE(Grid::make({{5, 5, 1}}).is_ok());
}

TEST(Grid, AnglesOfTheDefaultAxis) {
  const Axis ax{-90, 90, 19};
  EXPECT_DOUBLE_EQ(ax.step_deg(), 10.0);
  for (int i = 0; i < 19; ++i) {
    EXPECT_NEAR(ax.angle_deg(i), -90.0 + 10.0 * i, 1e-12);
    EXPECT_EQ(ax.nearest_index(-90.0 + 10.0 * i), i);
    EXPECT_EQ(ax.nearest_index(-90.0 + 10.0 * i + 4.9), i);
    if (i > 0) {
      EXPECT_EQ(ax.nearest_index(-90.0 + 10.0 * i - 4.9), i);
    }
  }
  EXPECT_EQ(ax.angle_deg(18), 90.0);
  EXPECT_EQ(ax.nearest_index(-1000), 0);
  EXPECT_EQ(ax.nearest_index(1000), 18);
}

TEST(Grid, NearestVoxelChecksRangeAndNaN) {
  const Grid g = Grid::make({{-90, 90, 19}, {0, 20, 3}}).value();
  const double in[] = {12, 14};
  auto v = g.nearest_voxel(in);
  ASSERT_TRUE(v.is_ok());
  EXPECT_EQ((*v)[0], 10);
  EXPECT_EQ((*v)[1], 1);
  const double out[] = {12, 25};
  EXPECT_FALSE(g.nearest_voxel(out).is_ok());
  EXPECT_EQ((*g.nearest_voxel(out, /*clamp=*/true))[1], 2);
  const double nan[] = {NAN, 0};
  EXPECT_FALSE(g.nearest_voxel(nan, true).is_ok());
  const double one[] = {0};
  EXPECT_FALSE(g.nearest_voxel(one).is_ok());
}

class GridByRank : public ::testing::TestWithParam<int> {};

TEST_P(GridByRank, FlatIndexMatchesEnumeration) {
  std::mt19937 rng(GetParam());
  for (int trial = 0; trial < 5; ++trial) {
    const Grid g = random_grid(GetParam(), rng);
    const auto voxels = all_voxels(g);
    ASSERT_EQ(static_cast<int64_t>(voxels.size()), g.size());
    for (int64_t f = 0; f < g.size(); ++f) {
      EXPECT_EQ(g.flat_index(voxels[f]), f);
      EXPECT_EQ(g.voxel_of(f), voxels[f]);
      std::vector<double> deg(g.rank());
      g.angles_of(voxels[f], deg);
      EXPECT_EQ(*g.nearest_voxel(deg), voxels[f]);
    }
  }
}

TEST_P(GridByRank, TilingCoversEveryVoxelOnce) {
  std::mt19937 rng(100 + GetParam());
  for (int trial = 0; trial < 5; ++trial) {
    const Grid g = random_grid(GetParam(), rng);
    std::vector<int64_t> edge(g.rank());
    for (int a = 0; a < g.rank(); ++a) edge[a] = std::uniform_int_distribution<int64_t>(1, g.shape()[a])(rng);
    const BlockTiling t = BlockTiling::make(g, edge).value();
    std::vector<int> owner_count(g.size(), 0);
    int64_t total = 0;
    for (int64_t b = 0; b < t.block_count(); ++b) {
      const IndexBox box = t.block_box(b);
      total += box.voxels(g.rank());
      EXPECT_EQ(box.voxels(g.rank()), t.block_voxels(b));
      EXPECT_EQ(t.block_id(t.block_coord(b)), b);
      for (const Coord& v : all_voxels(g)) {
        bool inside = true;
        for (int a = 0; a < g.rank(); ++a) inside = inside && v[a] >= box.lo[a] && v[a] < box.hi[a];
        if (!inside) continue;
        ++owner_count[g.flat_index(v)];
        EXPECT_EQ(t.block_of_voxel(v), b);
      }
    }
    EXPECT_EQ(total, g.size());
    EXPECT_TRUE(std::all_of(owner_count.begin(), owner_count.end(), [](int c) { return c == 1; }));
  }
}

TEST_P(GridByRank, BlocksInBoxMatchBruteForce) {
  std::mt19937 rng(200 + GetParam());
  for (int trial = 0; trial < 20; ++trial) {
    const Grid g = random_grid(GetParam(), rng);
    std::vector<int64_t> edge(g.rank());
    for (int a = 0; a < g.rank(); ++a) edge[a] = std::uniform_int_distribution<int64_t>(1, g.shape()[a])(rng);
    const BlockTiling t = BlockTiling::make(g, edge).value();
    IndexBox box;
    for (int a = 0; a < g.rank(); ++a) {
      box.lo[a] = std::uniform_int_distribution<int64_t>(0, g.shape()[a] - 1)(rng);
      box.hi[a] = std::uniform_int_distribution<int64_t>(box.lo[a] + 1, g.shape()[a])(rng);
    }
    std::set<int64_t> expected;
    for (const Coord& v : all_voxels(g)) {
      bool inside = true;
      for (int a = 0; a < g.rank(); ++a) inside = inside && v[a] >= box.lo[a] && v[a] < box.hi[a];
      if (inside) expected.insert(t.block_of_voxel(v));
    }
    const auto got = t.blocks_in_box(box);
    EXPECT_EQ(std::vector<int64_t>(expected.begin(), expected.end()), got);
  }
}

TEST_P(GridByRank, CopyBoxOutAndInRoundTrip) {
  std::mt19937 rng(300 + GetParam());
  const Grid g = random_grid(GetParam(), rng);
  std::vector<int> full(g.size());
  for (int64_t i = 0; i < g.size(); ++i) full[i] = static_cast<int>(i);
  IndexBox box;
  for (int a = 0; a < g.rank(); ++a) {
    box.lo[a] = std::uniform_int_distribution<int64_t>(0, g.shape()[a] - 1)(rng);
    box.hi[a] = std::uniform_int_distribution<int64_t>(box.lo[a] + 1, g.shape()[a])(rng);
  }
  std::vector<int> part(box.voxels(g.rank()));
  copy_box_out(g, box, full.data(), part.data());
  size_t k = 0;
  for (const Coord& v : all_voxels(g)) {
    bool inside = true;
    for (int a = 0; a < g.rank(); ++a) inside = inside && v[a] >= box.lo[a] && v[a] < box.hi[a];
    if (inside) {
      EXPECT_EQ(part[k++], g.flat_index(v));
    }
  }
  EXPECT_EQ(k, part.size());
  std::vector<int> back(g.size(), -1);
  copy_box_in(g, box, part.data(), back.data());
  for (int64_t i = 0; i < g.size(); ++i) {
    if (back[i] != -1) {
      EXPECT_EQ(back[i], full[i]);
    }
  }
}

IndexBox random_box(const Grid& g, std::mt19937& rng) {
  IndexBox box;
  for (int a = 0; a < g.rank(); ++a) {
    box.lo[a] = std::uniform_int_distribution<int64_t>(0, g.shape()[a] - 1)(rng);
    box.hi[a] = std::uniform_int_distribution<int64_t>(box.lo[a] + 1, g.shape()[a])(rng);
  }
  return box;
}

bool inside(const Grid& g, const IndexBox& box, const Coord& v) {
  for (int a = 0; a < g.rank(); ++a) {
    if (v[a] < box.lo[a] || v[a] >= box.hi[a]) return false;
  }
  return true;
}

TEST_P(GridByRank, NextCoordWalksTheBoxInCOrder) {
  std::mt19937 rng(400 + GetParam());
  for (int trial = 0; trial < 10; ++trial) {
    const Grid g = random_grid(GetParam(), rng);
    const IndexBox box = random_box(g, rng);
    std::vector<Coord> expected;
    for (const Coord& v : all_voxels(g)) {
      if (inside(g, box, v)) expected.push_back(v);
    }
    Coord at = box.lo;
    size_t k = 0;
    for (;;) {
      ASSERT_LT(k, expected.size());
      EXPECT_EQ(at, expected[k]);
      const Coord before = at;
      const int changed = next_coord(g.rank(), box.lo, box.hi, at);
      ++k;
      if (changed < 0) break;
      // The axis it names is the lowest that changed.
      for (int a = 0; a < changed; ++a) EXPECT_EQ(at[a], before[a]);
      EXPECT_NE(at[changed], before[changed]);
    }
    EXPECT_EQ(k, expected.size());
    EXPECT_EQ(at, box.lo);
  }
}

TEST_P(GridByRank, CopyBoxPartMovesTheIntersectionBetweenTwoBoxes) {
  std::mt19937 rng(500 + GetParam());
  for (int trial = 0; trial < 10; ++trial) {
    const Grid g = random_grid(GetParam(), rng);
    const IndexBox src = random_box(g, rng), dst = random_box(g, rng);
    const IndexBox part = intersection(g.rank(), src, dst);
    std::vector<int64_t> from, to(static_cast<size_t>(dst.voxels(g.rank())), -1);
    for (const Coord& v : all_voxels(g)) {
      if (inside(g, src, v)) from.push_back(g.flat_index(v));
    }
    copy_box_part(g.rank(), part, src, from.data(), dst, to.data());
    size_t k = 0;
    for (const Coord& v : all_voxels(g)) {
      if (!inside(g, dst, v)) continue;
      EXPECT_EQ(to[k++], inside(g, src, v) ? g.flat_index(v) : -1);
    }
    EXPECT_EQ(part.empty(g.rank()), std::none_of(to.begin(), to.end(), [](int64_t x) { return x >= 0; }));
  }
}

TEST_P(GridByRank, BoxFromDegreesSelectsSamplesInRange) {
  std::mt19937 rng(400 + GetParam());
  const Grid g = random_grid(GetParam(), rng);
  std::vector<double> lo(g.rank()), hi(g.rank());
  for (int a = 0; a < g.rank(); ++a) {
    const Axis& ax = g.axis(a);
    lo[a] = std::uniform_real_distribution<double>(ax.min_deg - 5, ax.max_deg)(rng);
    hi[a] = std::uniform_real_distribution<double>(std::max(lo[a], ax.min_deg), ax.max_deg + 5)(rng);
  }
  const IndexBox box = *g.box_from_degrees(lo, hi);
  std::vector<double> below(g.rank(), g.axis(0).min_deg - 50), above(g.rank(), g.axis(0).min_deg - 40);
  EXPECT_FALSE(g.box_from_degrees(below, above).is_ok());        // wholly below axis 1
  EXPECT_FALSE(g.box_from_degrees(hi, lo).is_ok() && hi != lo);  // lo > hi somewhere
  for (int a = 0; a < g.rank(); ++a) {
    for (int64_t i = 0; i < g.shape()[a]; ++i) {
      const double deg = g.axis(a).angle_deg(i);
      const bool in_range = deg >= lo[a] - 1e-9 && deg <= hi[a] + 1e-9;
      EXPECT_EQ(in_range, i >= box.lo[a] && i < box.hi[a]) << "axis " << a << " sample " << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Ranks, GridByRank, ::testing::Range(1, kMaxRank + 1));

TEST(BlockTiling, RejectsBadEdges) {
  const Grid g = Grid::make({{-90, 90, 19}, {-90, 90, 19}}).value();
  const int64_t zero[] = {0};
  const int64_t big[] = {20};
  const int64_t three[] = {5, 5, 5};
  EXPECT_FALSE(BlockTiling::make(g, zero).is_ok());
  EXPECT_FALSE(BlockTiling::make(g, big).is_ok());
  EXPECT_FALSE(BlockTiling::make(g, three).is_ok());
  const int64_t five[] = {5};
  const BlockTiling t = *BlockTiling::make(g, five);
  EXPECT_EQ(t.block_count(), 16);
  EXPECT_EQ(t.block_shape(15)[0], 4);  // the partial block at the upper edge: 19 = 5+5+5+4
}

// 19^7 = 893,871,739 voxels. At most 2^26 (67,108,864): axes 0..4 cut in two (edge 10) gives
// 10^5 * 19^2 = 36,100,000, while four cuts leave 10^4 * 19^3 = 68,590,000. At most 12 * 2^20
// (12,582,912): all seven cut, 10^7. A grid already small enough stays whole; an axis of one
// sample is never cut.
TEST(BlockTiling, HalvingEdgesCutTheFirstAxesFirst) {
  const Grid g7 = Grid::make(std::vector<Axis>(7, Axis{-90, 90, 19})).value();
  EXPECT_EQ(BlockTiling::halving_edges(g7, int64_t{1} << 26), (std::vector<int64_t>{10, 10, 10, 10, 10, 19, 19}));
  EXPECT_EQ(BlockTiling::halving_edges(g7, int64_t{12} << 20), std::vector<int64_t>(7, 10));
  const Grid g2 = Grid::make({{0, 0, 1}, {-90, 90, 19}}).value();
  EXPECT_EQ(BlockTiling::halving_edges(g2, 19), (std::vector<int64_t>{1, 19}));
  EXPECT_EQ(BlockTiling::halving_edges(g2, 5), (std::vector<int64_t>{1, 5}));  // 19 -> 10 -> 5
  EXPECT_EQ(BlockTiling::halving_edges(g2, 1), (std::vector<int64_t>{1, 1}));
}

}  // namespace
}  // namespace cspz
