// Drawing the roadmap's anchors: uniform over the free voxels by rejection, so the free space
// is never listed (a 6-joint grid has 47 million voxels).
#include <algorithm>
#include <limits>
#include <random>
#include <string>

#include "cspz/planner.h"

namespace cspz {

Result<std::vector<Coord>> draw_anchors(std::span<const SpaceView* const> views, int count, uint64_t seed) {
  if (views.empty()) return Status::invalid_argument("draw_anchors needs at least one space");
  if (count < 0) return Status::invalid_argument("the anchor count must not be negative");
  const Grid& grid = views[0]->grid();
  for (const SpaceView* v : views) {
    if (!(v->grid() == grid)) return Status::invalid_argument("the spaces to draw anchors from differ in grid");
  }
  const auto n = static_cast<uint64_t>(grid.size());
  // Words at or above `limit` are rejected so that w % n is uniform.
  const uint64_t limit = std::numeric_limits<uint64_t>::max() / n * n;
  const int64_t max_words = 1000 * static_cast<int64_t>(count) + 1000000;
  std::mt19937_64 words(seed);
  std::vector<int64_t> drawn;  // flat indices, in draw order
  drawn.reserve(static_cast<size_t>(count));
  std::vector<int64_t> sorted;  // the same, sorted, for the duplicate test
  sorted.reserve(static_cast<size_t>(count));
  for (int64_t used = 0; static_cast<int>(drawn.size()) < count; ++used) {
    if (used == max_words) {
      return Status::invalid_argument("could draw only " + std::to_string(drawn.size()) + " of " +
                                      std::to_string(count) + " anchors: too few free voxels");
    }
    const uint64_t w = words();
    if (w >= limit) continue;
    const auto flat = static_cast<int64_t>(w % n);
    const auto at = std::lower_bound(sorted.begin(), sorted.end(), flat);
    if (at != sorted.end() && *at == flat) continue;
    const Coord voxel = grid.voxel_of(flat);
    bool free_everywhere = true;
    for (const SpaceView* v : views) {
      bool free = false;
      CSPZ_RETURN_IF_ERROR(v->is_free_at(voxel, &free));
      if (!free) {
        free_everywhere = false;
        break;
      }
    }
    if (!free_everywhere) continue;
    sorted.insert(at, flat);
    drawn.push_back(flat);
  }
  std::vector<Coord> anchors;
  anchors.reserve(drawn.size());
  for (int64_t f : drawn) anchors.push_back(grid.voxel_of(f));
  return anchors;
}

}  // namespace cspz
