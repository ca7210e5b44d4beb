#include "fill/block_stencil.h"

namespace cspz::detail {

void BlockStencil::reset(int rank, const Coord& shape) {
  bool same = rank == rank_;
  for (int a = 0; same && a < rank; ++a) same = shape[a] == shape_[a];
  if (same) return;
  rank_ = rank;
  shape_ = Coord{};
  int64_t s = 1;
  for (int a = rank - 1; a >= 0; --a) {
    shape_[a] = shape[a];
    strides_[a] = s;
    s *= shape[a];
  }
  voxels_ = s;
  masks_.resize(static_cast<size_t>(voxels_));
  degrees_.resize(static_cast<size_t>(voxels_));
  // Walk the block in C order with a coordinate counter, so no voxel needs a division.
  Coord c{};
  for (int64_t i = 0; i < voxels_; ++i) {
    NeighbourMask m = 0;
    uint8_t d = 0;
    for (int a = 0; a < rank; ++a) {
      if (c[a] > 0) m |= static_cast<NeighbourMask>(1u << (2 * a)), ++d;
      if (c[a] + 1 < shape[a]) m |= static_cast<NeighbourMask>(2u << (2 * a)), ++d;
    }
    masks_[static_cast<size_t>(i)] = m;
    degrees_[static_cast<size_t>(i)] = d;
    next_coord(rank, Coord{}, shape, c);
  }
}

}  // namespace cspz::detail
