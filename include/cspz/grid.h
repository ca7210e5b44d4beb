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

 private:
  int rank_ = 0;
  Coord grid_shape_{};
  Coord edge_{};
  Coord blocks_per_axis_{};
  int64_t block_count_ = 0;
};

// Calls fn(src_offset, dst_offset, run) for every contiguous run along the last axis of `box`,
// where src offsets are in an array of shape `src_shape` whose origin is `src_origin`, and dst
// offsets are in the dense C-order array of the box itself.
// REQUIRES: box lies inside [src_origin, src_origin + src_shape) and is non-empty.
template <typename Fn>
void for_each_box_run(int rank, const IndexBox& box, const Coord& src_origin, const Coord& src_shape, Fn&& fn) {
  Coord src_strides{};
  int64_t s = 1;
  for (int a = rank - 1; a >= 0; --a) {
    src_strides[a] = s;
    s *= src_shape[a];
  }
  const int last = rank - 1;
  const int64_t run = box.hi[last] - box.lo[last];
  Coord i = box.lo;
  int64_t dst = 0;
  for (;;) {
    int64_t src = 0;
    for (int a = 0; a < rank; ++a) src += (i[a] - src_origin[a]) * src_strides[a];
    fn(src, dst, run);
    dst += run;
    int a = last - 1;
    for (; a >= 0; --a) {
      if (++i[a] < box.hi[a]) break;
      i[a] = box.lo[a];
    }
    if (a < 0) return;
  }
}

// Copies the voxels of `box` out of the full C-order array over `grid` into `out` (dense,
// C-order over the box).
template <typename T>
void copy_box_out(const Grid& grid, const IndexBox& box, const T* full, T* out) {
  if (box.empty(grid.rank())) return;
  for_each_box_run(grid.rank(), box, Coord{}, grid.shape(), [&](int64_t src, int64_t dst, int64_t run) {
    std::memcpy(out + dst, full + src, static_cast<size_t>(run) * sizeof(T));
  });
}

// The inverse of copy_box_out: writes the dense box array `in` into the full array.
template <typename T>
void copy_box_in(const Grid& grid, const IndexBox& box, const T* in, T* full) {
  if (box.empty(grid.rank())) return;
  for_each_box_run(grid.rank(), box, Coord{}, grid.shape(), [&](int64_t src, int64_t dst, int64_t run) {
    std::memcpy(full + src, in + dst, static_cast<size_t>(run) * sizeof(T));
  });
}

}  // namespace cspz
