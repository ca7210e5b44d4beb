// Per-axis tables of a function of each grid sample's angle, built once per box so that the
// walk over it does no trigonometry.
#pragma once

#include <cstdint>
#include <numbers>
#include <vector>

#include "cspz/grid.h"

namespace cspz::detail {

inline double radians(double deg) { return deg * (std::numbers::pi / 180.0); }

template <typename T>
class SampleTable {
 public:
  // at(a, i) = fn(radians(grid.axis(a).angle_deg(i))) for every axis a and sample i.
  template <typename Fn>
  void build(const Grid& grid, Fn&& fn) {
    values_.clear();
    for (int a = 0; a < grid.rank(); ++a) {
      offset_[a] = static_cast<int64_t>(values_.size());
      for (int64_t i = 0; i < grid.axis(a).samples; ++i) values_.push_back(fn(radians(grid.axis(a).angle_deg(i))));
    }
  }
  const T& at(int axis, int64_t sample) const { return values_[static_cast<size_t>(offset_[axis] + sample)]; }

 private:
  std::vector<T> values_;
  int64_t offset_[kMaxRank] = {};
};

}  // namespace cspz::detail
