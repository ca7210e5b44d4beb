#include "cspz/grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace cspz {

double Axis::step_deg() const { return samples > 1 ? (max_deg - min_deg) / static_cast<double>(samples - 1) : 0.0; }

double Axis::angle_deg(int64_t i) const {
  if (i >= samples - 1) return max_deg;
  return min_deg + static_cast<double>(i) * step_deg();
}

int64_t Axis::nearest_index(double deg) const {
  if (samples <= 1 || !(deg > min_deg)) return 0;
  if (deg >= max_deg) return samples - 1;
  const double t = (deg - min_deg) / step_deg();
  const auto i = static_cast<int64_t>(std::llround(t));
  return i < 0 ? 0 : (i >= samples ? samples - 1 : i);
}

bool Axis::contains(double deg, double tol) const { return deg >= min_deg - tol && deg <= max_deg + tol; }

IndexBox intersection(int rank, const IndexBox& a, const IndexBox& b) {
  IndexBox r;
  for (int i = 0; i < rank; ++i) {
    r.lo[i] = std::max(a.lo[i], b.lo[i]);
    r.hi[i] = std::max(r.lo[i], std::min(a.hi[i], b.hi[i]));
  }
  return r;
}

int64_t IndexBox::voxels(int rank) const {
  int64_t n = 1;
  for (int a = 0; a < rank; ++a) {
    if (hi[a] <= lo[a]) return 0;
    n *= hi[a] - lo[a];
  }
  return n;
}

Result<Grid> Grid::make(std::vector<Axis> axes) {
  if (axes.empty() || axes.size() > static_cast<size_t>(kMaxRank)) {
    return Status::invalid_argument("grid rank " + std::to_string(axes.size()) + " is outside 1.." +
                                    std::to_string(kMaxRank));
  }
  Grid g;
  int64_t size = 1;
  for (size_t a = 0; a < axes.size(); ++a) {
    const Axis& ax = axes[a];
    const std::string where = "axis " + std::to_string(a);
    if (!std::isfinite(ax.min_deg) || !std::isfinite(ax.max_deg)) {
      return Status::invalid_argument(where + ": angles must be finite");
    }
    if (ax.samples < 1) return Status::invalid_argument(where + ": needs at least one sample");
    if (ax.samples == 1 && ax.min_deg != ax.max_deg) {
      return Status::invalid_argument(where + ": a one-sample axis needs min_deg == max_deg");
    }
    if (ax.samples > 1 && !(ax.min_deg < ax.max_deg)) {
      return Status::invalid_argument(where + ": min_deg must be below max_deg");
    }
    if (size > std::numeric_limits<int64_t>::max() / ax.samples) {
      return Status::invalid_argument("grid has more voxels than fit in 64 bits");
    }
    size *= ax.samples;
  }
  g.axes_ = std::move(axes);
  g.shape_.fill(1);
  g.strides_.fill(0);
  const int r = g.rank();
  int64_t s = 1;
  for (int a = r - 1; a >= 0; --a) {
    g.shape_[a] = g.axes_[a].samples;
    g.strides_[a] = s;
    s *= g.shape_[a];
  }
  g.size_ = size;
  return g;
}

int64_t Grid::flat_index(const Coord& voxel) const {
  int64_t f = 0;
  for (int a = 0; a < rank(); ++a) f += voxel[a] * strides_[a];
  return f;
}

Coord Grid::voxel_of(int64_t flat) const {
  Coord v{};
  for (int a = rank() - 1; a >= 0; --a) {
    v[a] = flat % shape_[a];
    flat /= shape_[a];
  }
  return v;
}

bool Grid::contains(const Coord& voxel) const {
  for (int a = 0; a < rank(); ++a) {
    if (voxel[a] < 0 || voxel[a] >= shape_[a]) return false;
  }
  return true;
}

void Grid::angles_of(const Coord& voxel, std::span<double> deg) const {
  for (int a = 0; a < rank(); ++a) deg[a] = axes_[a].angle_deg(voxel[a]);
}

Result<Coord> Grid::nearest_voxel(std::span<const double> deg, bool clamp) const {
  if (deg.size() != static_cast<size_t>(rank())) {
    return Status::invalid_argument("expected " + std::to_string(rank()) + " angles, got " +
                                    std::to_string(deg.size()));
  }
  Coord v{};
  for (int a = 0; a < rank(); ++a) {
    const Axis& ax = axes_[a];
    if (std::isnan(deg[a])) return Status::invalid_argument("angle " + std::to_string(a + 1) + " is NaN");
    if (!clamp && !ax.contains(deg[a], 1e-9 + 1e-12 * std::abs(ax.max_deg))) {
      return Status::invalid_argument("angle " + std::to_string(a + 1) + " = " + std::to_string(deg[a]) +
                                      " deg is outside [" + std::to_string(ax.min_deg) + ", " +
                                      std::to_string(ax.max_deg) + "]");
    }
    v[a] = ax.nearest_index(deg[a]);
  }
  return v;
}

Result<IndexBox> Grid::box_from_degrees(std::span<const double> lo_deg, std::span<const double> hi_deg) const {
  if (lo_deg.size() != static_cast<size_t>(rank()) || hi_deg.size() != static_cast<size_t>(rank())) {
    return Status::invalid_argument("a box needs " + std::to_string(rank()) + " angles at each corner");
  }
  IndexBox box;
  for (int a = 0; a < rank(); ++a) {
    const Axis& ax = axes_[a];
    const double lo = lo_deg[a], hi = hi_deg[a];
    if (std::isnan(lo) || std::isnan(hi) || lo > hi) {
      return Status::invalid_argument("box axis " + std::to_string(a + 1) + ": needs lo <= hi");
    }
    if (hi < ax.min_deg - 1e-9 || lo > ax.max_deg + 1e-9) {
      return Status::invalid_argument("box axis " + std::to_string(a + 1) + " lies outside the grid");
    }
    const double tol = 1e-9;
    int64_t first = 0, last = ax.samples - 1;
    if (ax.samples > 1) {
      const double step = ax.step_deg();
      first = static_cast<int64_t>(std::ceil((lo - ax.min_deg) / step - tol));
      last = static_cast<int64_t>(std::floor((hi - ax.min_deg) / step + tol));
      first = std::max<int64_t>(first, 0);
      last = std::min<int64_t>(last, ax.samples - 1);
    }
    box.lo[a] = first;
    box.hi[a] = std::max(first, last + 1);
  }
  return box;
}

IndexBox Grid::whole() const {
  IndexBox b;
  for (int a = 0; a < rank(); ++a) b.hi[a] = shape_[a];
  return b;
}

std::vector<int64_t> BlockTiling::halving_edges(const Grid& grid, int64_t max_voxels) {
  const int rank = grid.rank();
  std::vector<int64_t> edge(static_cast<size_t>(rank)), blocks(static_cast<size_t>(rank), 1);
  for (int a = 0; a < rank; ++a) edge[static_cast<size_t>(a)] = grid.axis(a).samples;
  auto block_voxels = [&] {
    int64_t n = 1;
    for (int64_t e : edge) n *= e;
    return n;
  };
  // Each step cuts one axis into twice as many near-equal blocks; a block of one voxel holds at
  // most max_voxels >= 1, so the loop ends.
  for (int a = 0; block_voxels() > max_voxels; a = (a + 1) % rank) {
    const auto i = static_cast<size_t>(a);
    if (edge[i] == 1) continue;
    blocks[i] *= 2;
    edge[i] = (grid.axis(a).samples + blocks[i] - 1) / blocks[i];
  }
  return edge;
}

Result<BlockTiling> BlockTiling::make(const Grid& grid, std::span<const int64_t> edge) {
  const int r = grid.rank();
  if (r == 0) return Status::invalid_argument("cannot tile an empty grid");
  if (edge.size() != 1 && edge.size() != static_cast<size_t>(r)) {
    return Status::invalid_argument("block edge needs 1 or " + std::to_string(r) + " values, got " +
                                    std::to_string(edge.size()));
  }
  BlockTiling t;
  t.rank_ = r;
  t.grid_shape_ = grid.shape();
  t.edge_.fill(1);
  t.blocks_per_axis_.fill(1);
  t.block_count_ = 1;
  for (int a = 0; a < r; ++a) {
    const int64_t e = edge.size() == 1 ? edge[0] : edge[a];
    if (e < 1 || e > grid.shape()[a]) {
      return Status::invalid_argument("block edge " + std::to_string(e) + " on axis " + std::to_string(a + 1) +
                                      " must lie in 1.." + std::to_string(grid.shape()[a]));
    }
    t.edge_[a] = e;
    t.blocks_per_axis_[a] = (grid.shape()[a] + e - 1) / e;
    t.block_count_ *= t.blocks_per_axis_[a];
  }
  return t;
}

int64_t BlockTiling::max_block_voxels() const {
  int64_t n = 1;
  for (int a = 0; a < rank_; ++a) n *= edge_[a];
  return n;
}

Coord BlockTiling::block_coord(int64_t block) const {
  Coord c{};
  for (int a = rank_ - 1; a >= 0; --a) {
    c[a] = block % blocks_per_axis_[a];
    block /= blocks_per_axis_[a];
  }
  return c;
}

int64_t BlockTiling::block_id(const Coord& block_coord) const {
  int64_t id = 0;
  for (int a = 0; a < rank_; ++a) id = id * blocks_per_axis_[a] + block_coord[a];
  return id;
}

Coord BlockTiling::block_origin(int64_t block) const {
  Coord c = block_coord(block);
  for (int a = 0; a < rank_; ++a) c[a] *= edge_[a];
  return c;
}

Coord BlockTiling::block_shape(int64_t block) const {
  const Coord o = block_origin(block);
  Coord s;
  s.fill(1);
  for (int a = 0; a < rank_; ++a) s[a] = std::min(edge_[a], grid_shape_[a] - o[a]);
  return s;
}

int64_t BlockTiling::block_voxels(int64_t block) const {
  const Coord s = block_shape(block);
  int64_t n = 1;
  for (int a = 0; a < rank_; ++a) n *= s[a];
  return n;
}

IndexBox BlockTiling::block_box(int64_t block) const {
  IndexBox b;
  b.lo = block_origin(block);
  const Coord s = block_shape(block);
  for (int a = 0; a < rank_; ++a) b.hi[a] = b.lo[a] + s[a];
  return b;
}

int64_t BlockTiling::block_of_voxel(const Coord& voxel) const {
  int64_t id = 0;
  for (int a = 0; a < rank_; ++a) id = id * blocks_per_axis_[a] + voxel[a] / edge_[a];
  return id;
}

void BlockTiling::blocks_in_box(const IndexBox& box, std::vector<int64_t>* out) const {
  const IndexBox bb = block_range(box);
  if (bb.empty(rank_)) return;
  Coord c = bb.lo;
  do {
    out->push_back(block_id(c));
  } while (next_coord(rank_, bb.lo, bb.hi, c) >= 0);
}

IndexBox BlockTiling::block_range(const IndexBox& box) const {
  IndexBox bb;
  for (int a = 0; a < rank_; ++a) {
    const int64_t lo = std::max<int64_t>(box.lo[a], 0);
    const int64_t hi = std::min<int64_t>(box.hi[a], grid_shape_[a]);
    if (hi <= lo) return IndexBox{};
    bb.lo[a] = lo / edge_[a];
    bb.hi[a] = (hi - 1) / edge_[a] + 1;
  }
  return bb;
}

std::vector<int64_t> BlockTiling::blocks_in_box(const IndexBox& box) const {
  std::vector<int64_t> out;
  blocks_in_box(box, &out);
  return out;
}

}  // namespace cspz
