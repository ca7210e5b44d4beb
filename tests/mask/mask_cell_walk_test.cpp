// The cell walk of codec version 5 (src/mask/cell_tile_walk.h) against a brute-force evaluation
// of its documented rule from grid coordinates, on random masks, tiles, cells and templates.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "mask/cell_tile_walk.h"
#include "mask/context_search.h"
#include "test_masks.h"

namespace cspz::detail {
namespace {

MaskBlockClass class_of_box(const Grid& grid, const std::vector<uint8_t>& mask, const IndexBox& box) {
  std::vector<uint8_t> v(static_cast<size_t>(box.voxels(grid.rank())));
  copy_box_out(grid, box, mask.data(), v.data());
  const auto ones = std::count(v.begin(), v.end(), uint8_t{1});
  if (ones == 0) return MaskBlockClass::kAllFree;
  return ones == static_cast<long>(v.size()) ? MaskBlockClass::kAllForbidden : MaskBlockClass::kMixed;
}

TEST(MaskCellWalk, ContextsFollowTheRuleFromGridCoordinates) {
  std::mt19937 rng(11);
  int64_t walked = 0, with_missing = 0, from_cells = 0;
  for (int rank = 1; rank <= 5; ++rank) {
    const std::vector<MaskOffset> pool = mask_offset_candidates(rank);
    for (int trial = 0; trial < 6; ++trial) {
      SCOPED_TRACE("rank " + std::to_string(rank) + " trial " + std::to_string(trial));
      std::vector<Axis> axes;
      Coord tile{}, cell{};
      for (int a = 0; a < rank; ++a) {
        const int64_t samples = 2 + static_cast<int64_t>(rng() % (rank <= 2 ? 15 : 7));
        axes.push_back({0.0, 10.0 * static_cast<double>(samples - 1), samples});
        // Tiles of 2..samples, cells dividing them (or any when the tile is the whole axis).
        tile[a] = 2 + static_cast<int64_t>(rng() % static_cast<uint64_t>(samples - 1));
        std::vector<int64_t> divisors;
        for (int64_t d = 1; d <= tile[a]; ++d)
          if (tile[a] % d == 0 || tile[a] == samples) divisors.push_back(d);
        cell[a] = divisors[rng() % divisors.size()];
      }
      const Grid grid = Grid::make(axes).value();
      // Blobs, so that cells of every class occur.
      std::vector<uint8_t> mask(static_cast<size_t>(grid.size()));
      const int64_t pattern = 1 + static_cast<int64_t>(rng() % 3);
      for (int64_t i = 0; i < grid.size(); ++i) {
        const Coord c = grid.voxel_of(i);
        int64_t s = 0;
        for (int a = 0; a < rank; ++a) s += c[a] / (pattern + a % 2);
        mask[static_cast<size_t>(i)] = (s % 3 == 0) || rng() % 9 == 0 ? 1 : 0;
      }
      MaskContextTemplate tmpl;
      tmpl.rank = rank;
      std::vector<MaskOffset> shuffled = pool;
      std::shuffle(shuffled.begin(), shuffled.end(), rng);
      shuffled.resize(std::min<size_t>(shuffled.size(), 1 + rng() % kMaskTemplateMax));
      tmpl.offsets = shuffled;
      ASSERT_TRUE(tmpl.validate().is_ok());

      const CellGrid cells(grid, cell);
      auto made = CellTiles::make(cells, tile);
      if (!made) continue;  // a comb past its limit (large tiles of small cells)
      const CellTiles tiles = std::move(made).value();
      const CellClasses classes = classify_cells(grid, mask, cells, 2).value();
      const CellTileWalk walk(tiles, tmpl);
      // Chunks of two tiles per axis (or the axis).
      std::vector<int64_t> chunk_edge;
      for (int a = 0; a < rank; ++a) chunk_edge.push_back(std::min(2 * tile[a], grid.axis(a).samples));
      const BlockTiling chunks = BlockTiling::make(grid, chunk_edge).value();
      const BlockTiling tile_tiling =
          BlockTiling::make(grid, std::vector<int64_t>(tile.begin(), tile.begin() + rank)).value();
      std::vector<uint8_t> comb(tiles.comb_bytes()), coded(tiles.tile_voxels());
      for (int64_t t = 0; t < tile_tiling.block_count(); ++t) {
        const IndexBox box = tile_tiling.block_box(t);
        const IndexBox chunk = chunks.block_box(chunks.block_of_voxel(box.lo));
        tiles.fill_tile(classes, box, comb.data(), coded.data());
        walk.fill_around(classes, box, cells.cells_of(chunk), comb.data());
        // The value of grid voxel g as a neighbour of tile voxel p: -1 missing.
        const auto rule = [&](const Coord& g) -> int {
          bool in_tile = true, in_grid = true, past_whole_axis = false;
          for (int a = 0; a < rank; ++a) {
            const int64_t lo = box.lo[a], hi = box.lo[a] + tile[a];
            in_tile = in_tile && g[a] >= lo && g[a] < hi;
            in_grid = in_grid && g[a] >= 0 && g[a] < grid.axis(a).samples;
            past_whole_axis = past_whole_axis || (tile[a] >= grid.axis(a).samples && (g[a] < lo || g[a] >= hi));
          }
          if (in_tile) return in_grid ? mask[static_cast<size_t>(grid.flat_index(g))] : -1;
          ++from_cells;
          if (past_whole_axis) return -1;
          // The cell of g, which may lie past the grid's upper face in a cut cell.
          IndexBox c;
          for (int a = 0; a < rank; ++a) {
            const int64_t k = g[a] >= 0 ? g[a] / cell[a] : -1;
            if (k < 0 || k * cell[a] >= grid.axis(a).samples) return -1;
            if (k * cell[a] < chunk.lo[a] || k * cell[a] >= chunk.hi[a]) return -1;
            c.lo[a] = k * cell[a];
            c.hi[a] = std::min(c.lo[a] + cell[a], grid.axis(a).samples);
          }
          const MaskBlockClass cls = class_of_box(grid, mask, c);
          return cls == MaskBlockClass::kMixed ? -1 : cls == MaskBlockClass::kAllForbidden;
        };
        // Fill in the truth as the walk goes (what a decoder would have decoded).
        walk.walk(comb.data(), coded.data(), [&](uint32_t ctx, int64_t i) {
          Coord p{}, g{};
          int64_t rest = i;
          for (int a = rank - 1; a >= 0; --a) {
            p[a] = rest % tile[a];
            rest /= tile[a];
            g[a] = box.lo[a] + p[a];
          }
          const size_t count = tmpl.offsets.size();
          std::vector<int> value(count);
          for (size_t k = 0; k < count; ++k) {
            Coord q{};
            for (int a = 0; a < rank; ++a) q[a] = g[a] + tmpl.offsets[k][a];
            value[k] = rule(q);
          }
          const uint32_t want = testing::documented_mask_context(value);
          EXPECT_EQ(ctx, want) << "tile " << t << " voxel " << i;
          ++walked;
          with_missing += (want >> count) & 1;
          return mask[static_cast<size_t>(grid.flat_index(g))];
        });
      }
    }
  }
  // Not vacuous: many voxels walked, neighbours read from cells, some missing.
  EXPECT_GT(walked, 10000);
  EXPECT_GT(from_cells, 10000);
  EXPECT_GT(with_missing, 1000);
}

}  // namespace
}  // namespace cspz::detail
