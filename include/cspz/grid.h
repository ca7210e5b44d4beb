// The sampling grid of a configuration space, and its tiling into blocks.
//
// Each axis is a joint: minimum and maximum angle in degrees (both sampled) and a sample count.
// Arrays over a grid are C-order with axis 0 = joint 1 (the last axis varies fastest). The rank
// is a run-time value from 1 to kMaxRank. A tiling cuts the grid into blocks of edge B per axis;
// the blocks at the upper edges are as large as what is left (partial blocks, never padded).
#pragma once

#include <array>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "cspz/status.h"

namespace cspz {

inline constexpr int kMaxRank = 8;

// A point or extent in index space. Entries past the rank are 0 in coordinates and 1 in shapes.
using Coord = std::array<int64_t, kMaxRank>;

struct Axis {
  double min_deg = 0.0;
  double max_deg = 0.0;
  int64_t samples = 1;

  // Spacing between samples; 0 for a one-sample axis.
  double step_deg() const;
  // The angle of sample i; angle_deg(samples - 1) is exactly max_deg.
  double angle_deg(int64_t i) const;
  // The sample nearest to `deg`, clamped to [0, samples - 1].
  int64_t nearest_index(double deg) const;
  // True when `deg` lies in [min_deg - tol, max_deg + tol].
  bool contains(double deg, double tol = 1e-9) const;

  bool operator==(const Axis&) const = default;
};

// A half-open box of voxels, [lo, hi) on each axis.
struct IndexBox {
  Coord lo{};
  Coord hi{};
  // Voxels in the box over the first `rank` axes (0 when empty).
  int64_t voxels(int rank) const;
  bool empty(int rank) const { return voxels(rank) == 0; }
};

// The voxels in both boxes over the first `rank` axes (empty, with hi == lo on some axis, when
// they do not overlap).
IndexBox intersection(int rank, const IndexBox& a, const IndexBox& b);

// Steps `at` to the next coordinate of the box [lo, hi) in C order over its first `axes` axes
// (the others are left as they are): returns the lowest axis whose entry changed, or -1 after the
// box's last coordinate, when `at` is back at `lo` on those axes. The one odometer of cspz: a
// walk over a box is `at = lo; do { ... } while (next_coord(axes, lo, hi, at) >= 0);`.
// REQUIRES: lo[a] <= at[a] < hi[a] on those axes.
inline int next_coord(int axes, const Coord& lo, const Coord& hi, Coord& at) {
  for (int a = axes - 1; a >= 0; --a) {
    if (++at[a] < hi[a]) return a;
    at[a] = lo[a];
  }
  return -1;
}

class Grid {
 public:
  // Validates: rank 1..kMaxRank; finite angles; samples >= 1; min < max when samples > 1 and
  // min == max when samples == 1; the total voxel count fits in int64.
  static Result<Grid> make(std::vector<Axis> axes);

  Grid() = default;  // an empty grid of rank 0; only useful as a placeholder

  int rank() const { return static_cast<int>(axes_.size()); }
  const std::vector<Axis>& axes() const { return axes_; }
  const Axis& axis(int a) const { return axes_[a]; }
  const Coord& shape() const { return shape_; }
  // C-order element strides; strides()[rank - 1] == 1.
  const Coord& strides() const { return strides_; }
  int64_t size() const { return size_; }

  int64_t flat_index(const Coord& voxel) const;
  Coord voxel_of(int64_t flat) const;
  bool contains(const Coord& voxel) const;

  // Writes rank() angles for `voxel` into `deg`.
  void angles_of(const Coord& voxel, std::span<double> deg) const;
  // The voxel nearest to `deg` (rank() angles). Out-of-range angles are an error unless
  // `clamp`; NaN is always an error. Does not allocate on success.
  Result<Coord> nearest_voxel(std::span<const double> deg, bool clamp = false) const;
  // Every voxel whose angles lie in [lo_deg, hi_deg] on each axis; an error when lo > hi or the
  // range lies outside the grid, an empty box when it falls between two samples.
  Result<IndexBox> box_from_degrees(std::span<const double> lo_deg, std::span<const double> hi_deg) const;
  IndexBox whole() const;

  bool operator==(const Grid& o) const { return axes_ == o.axes_; }

 private:
  std::vector<Axis> axes_;
  Coord shape_{};
  Coord strides_{};
  int64_t size_ = 0;
};

class BlockTiling {
 public:
  // `edge` holds one edge for every axis, or a single edge for all axes; an edge must lie in
  // [1, samples] of its axis (an edge equal to samples makes the whole axis one block).
  static Result<BlockTiling> make(const Grid& grid, std::span<const int64_t> edge);
  // One edge per axis: the whole axes, then axes 0, 1, ..., rank - 1, 0, ... in turn (skipping
  // axes cut to edge 1) each cut into twice as many near-equal blocks (edge ceil(samples / m)
  // for m blocks) until a block holds at most max_voxels voxels; the last axes stay whole
  // longest. REQUIRES: max_voxels >= 1.
  static std::vector<int64_t> halving_edges(const Grid& grid, int64_t max_voxels);

  BlockTiling() = default;

  int rank() const { return rank_; }
  const Coord& grid_shape() const { return grid_shape_; }
  const Coord& edge() const { return edge_; }
  const Coord& blocks_per_axis() const { return blocks_per_axis_; }
  int64_t block_count() const { return block_count_; }
  // The voxels of a full block (the largest a block can be).
  int64_t max_block_voxels() const;

  // Blocks are numbered in C order of their block coordinates.
  Coord block_coord(int64_t block) const;
  int64_t block_id(const Coord& block_coord) const;
  Coord block_origin(int64_t block) const;
  // The block's true extent: edge(), or what is left at an upper edge.
  Coord block_shape(int64_t block) const;
  int64_t block_voxels(int64_t block) const;
  IndexBox block_box(int64_t block) const;
  int64_t block_of_voxel(const Coord& voxel) const;

  // Appends, in ascending order, the blocks that `box` (clipped to the grid) touches.
  void blocks_in_box(const IndexBox& box, std::vector<int64_t>* out) const;
  std::vector<int64_t> blocks_in_box(const IndexBox& box) const;
  // The blocks that `box` (clipped to the grid) touches, as a box of block coordinates (empty
  // when the box misses the grid).
  IndexBox block_range(const IndexBox& box) const;

 private:
  int rank_ = 0;
  Coord grid_shape_{};
  Coord edge_{};
  Coord blocks_per_axis_{};
  int64_t block_count_ = 0;
};

// Calls fn(src, dst, run, at) for every run of `part` along the last axis, in C order, where
// src is the run's offset in a dense C-order array over `src_box`, dst its offset in a dense
// C-order array over `dst_box`, and `at` the coordinates of its first voxel.
// REQUIRES: part is non-empty and lies inside both boxes.
template <typename Fn>
void for_each_box_run(int rank, const IndexBox& part, const IndexBox& src_box, const IndexBox& dst_box, Fn&& fn) {
  Coord src_strides{}, dst_strides{};
  int64_t ss = 1, ds = 1;
  for (int a = rank - 1; a >= 0; --a) {
    src_strides[a] = ss;
    dst_strides[a] = ds;
    ss *= src_box.hi[a] - src_box.lo[a];
    ds *= dst_box.hi[a] - dst_box.lo[a];
  }
  const int last = rank - 1;
  const int64_t run = part.hi[last] - part.lo[last];
  Coord at = part.lo;
  do {
    int64_t src = 0, dst = 0;
    for (int a = 0; a < rank; ++a) {
      src += (at[a] - src_box.lo[a]) * src_strides[a];
      dst += (at[a] - dst_box.lo[a]) * dst_strides[a];
    }
    fn(src, dst, run, static_cast<const Coord&>(at));
  } while (next_coord(last, part.lo, part.hi, at) >= 0);
}

// Copies the voxels of `part` from a dense C-order array over `src_box` into one over `dst_box`.
// Does nothing when part is empty. REQUIRES: part lies inside both boxes.
template <typename T>
void copy_box_part(int rank, const IndexBox& part, const IndexBox& src_box, const T* src, const IndexBox& dst_box,
                   T* dst) {
  if (part.empty(rank)) return;
  for_each_box_run(rank, part, src_box, dst_box, [&](int64_t s, int64_t d, int64_t run, const Coord&) {
    std::memcpy(dst + d, src + s, static_cast<size_t>(run) * sizeof(T));
  });
}

// Copies the voxels of `box` out of the full C-order array over `grid` into `out` (dense,
// C-order over the box).
template <typename T>
void copy_box_out(const Grid& grid, const IndexBox& box, const T* full, T* out) {
  copy_box_part(grid.rank(), box, grid.whole(), full, box, out);
}

// The inverse of copy_box_out: writes the dense box array `in` into the full array.
template <typename T>
void copy_box_in(const Grid& grid, const IndexBox& box, const T* in, T* full) {
  copy_box_part(grid.rank(), box, box, in, grid.whole(), full);
}

}  // namespace cspz
