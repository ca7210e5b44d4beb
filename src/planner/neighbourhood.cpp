#include "planner/neighbourhood.h"

#include <cmath>
#include <numbers>

namespace cspz::detail {

Neighbourhood::Neighbourhood(const Grid& grid) : rank_(grid.rank()) {
  constexpr double kRadPerDeg = std::numbers::pi / 180.0;
  step_rad_squared_.resize(static_cast<size_t>(rank_));
  for (int a = 0; a < rank_; ++a) {
    const double h = grid.axis(a).step_deg() * kRadPerDeg;
    step_rad_squared_[static_cast<size_t>(a)] = h * h;
  }
  // Count through 0 .. 3^n - 1 in base 3, digit d meaning step d - 1, most significant = axis 0.
  int64_t total = 1;
  for (int a = 0; a < rank_; ++a) total *= 3;
  offsets_.reserve(static_cast<size_t>(total - 1));
  for (int64_t code = 0; code < total; ++code) {
    NeighbourOffset o;
    int64_t rest = code;
    bool zero = true;
    for (int a = rank_ - 1; a >= 0; --a) {
      o.step[a] = rest % 3 - 1;
      rest /= 3;
      zero = zero && o.step[a] == 0;
      o.flat += o.step[a] * grid.strides()[a];
    }
    if (zero) continue;
    o.length_rad = move_length(Coord{}, o.step);
    offsets_.push_back(o);
  }
}

double Neighbourhood::distance_squared(const Coord& a, const Coord& b) const {
  double d = 0.0;
  for (int k = 0; k < rank_; ++k) {
    const int64_t e = a[k] - b[k];
    d += step_rad_squared_[static_cast<size_t>(k)] * static_cast<double>(e * e);
  }
  return d;
}

double Neighbourhood::move_length(const Coord& a, const Coord& b) const {
  double len2 = 0.0;
  for (int k = 0; k < rank_; ++k) {
    const int64_t e = a[k] - b[k];
    if (e < -1 || e > 1) return -1.0;
    if (e != 0) len2 += step_rad_squared_[static_cast<size_t>(k)];
  }
  return std::sqrt(len2);
}

}  // namespace cspz::detail
