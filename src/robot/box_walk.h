// The walk over a box of the grid that models use to reuse work along it: joint a's placement
// is computed once for every sample of joint a and shared by all samples of the joints after it.
#pragma once

#include <cstdint>

#include "cspz/grid.h"

namespace cspz::detail {

// Walker requirements:
//   bool place(int joint, int64_t sample, bool prefix_forbidden);
//     places joint `joint` (0-based) at grid sample `sample`, joints before it being placed
//     already; returns whether the configuration is forbidden through this joint (a walker may
//     skip its collision checks when prefix_forbidden, since the answer is then true).
//   float leaf_value();  // the field once every joint is placed
// Writes box.voxels(rank) values and mask entries in C order over the box.
template <typename Walker>
class BoxWalk {
 public:
  BoxWalk(int rank, const IndexBox& box, Walker& walker, float* field, uint8_t* forbidden)
      : rank_(rank), box_(box), walker_(walker), field_(field), forbidden_(forbidden) {}

  void run() { level(0, false); }

 private:
  void level(int joint, bool prefix_forbidden) {
    const int64_t lo = box_.lo[joint], hi = box_.hi[joint];
    if (joint == rank_ - 1) {
      for (int64_t i = lo; i < hi; ++i) {
        const bool f = walker_.place(joint, i, prefix_forbidden);
        field_[out_] = walker_.leaf_value();
        forbidden_[out_] = f ? 1 : 0;
        ++out_;
      }
      return;
    }
    for (int64_t i = lo; i < hi; ++i) level(joint + 1, walker_.place(joint, i, prefix_forbidden));
  }

  const int rank_;
  const IndexBox& box_;
  Walker& walker_;
  float* field_;
  uint8_t* forbidden_;
  int64_t out_ = 0;
};

template <typename Walker>
void walk_box(int rank, const IndexBox& box, Walker& walker, float* field, uint8_t* forbidden) {
  BoxWalk<Walker>(rank, box, walker, field, forbidden).run();
}

// The walk's answer at one voxel, for collision checks alone: places the joints in order at the
// voxel's samples and stops at the first through which the configuration is forbidden (no leaf
// value). Equals walk_box's mask entry there: the same placements in the same order.
template <typename Walker>
bool walk_voxel_forbidden(int rank, const Coord& voxel, Walker& walker) {
  for (int joint = 0; joint < rank; ++joint) {
    if (walker.place(joint, voxel[joint], false)) return true;
  }
  return false;
}

}  // namespace cspz::detail
