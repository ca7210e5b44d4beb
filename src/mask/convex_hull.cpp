#include "mask/convex_hull.h"

#include <algorithm>
#include <cstdio>
#include <string>

namespace cspz::detail {

namespace {
constexpr double kTolerance = 1e-9;
}

Result<ConvexHull> ConvexHull::of(int dim, std::span<const double> points) {
  const auto count = static_cast<int>(points.size() / static_cast<size_t>(dim));
  if (count < dim + 1)
    return Status::invalid_argument("a convex hull in " + std::to_string(dim) + "-D needs " + std::to_string(dim + 1) +
                                    " points");
  ConvexHull h;
  h.dim_ = dim;
  if (dim == 1) {
    const auto [lo, hi] = std::minmax_element(points.begin(), points.end());
    if (*lo == *hi) return Status::invalid_argument("a 1-D hull needs two distinct points");
    h.planes_ = {1.0, -*hi, -1.0, *lo};
    h.vertices_ = {static_cast<int>(lo - points.begin()), static_cast<int>(hi - points.begin())};
    std::sort(h.vertices_.begin(), h.vertices_.end());
    return h;
  }
  CSPZ_RETURN_IF_ERROR(facets_of(dim, points, &h.planes_, &h.vertices_));
  std::sort(h.vertices_.begin(), h.vertices_.end());
  return h;
}

bool ConvexHull::contains(const double* x) const {
  const size_t stride = static_cast<size_t>(dim_) + 1;
  for (size_t f = 0; f < planes_.size(); f += stride) {
    double d = planes_[f + static_cast<size_t>(dim_)];
    for (int a = 0; a < dim_; ++a) d += planes_[f + static_cast<size_t>(a)] * x[a];
    if (d > kTolerance) return false;
  }
  return true;
}

bool ConvexHull::box_inside(const double* lo, const double* hi) const {
  const size_t stride = static_cast<size_t>(dim_) + 1;
  for (size_t f = 0; f < planes_.size(); f += stride) {
    double worst = planes_[f + static_cast<size_t>(dim_)];
    for (int a = 0; a < dim_; ++a)
      worst += std::max(planes_[f + static_cast<size_t>(a)] * lo[a], planes_[f + static_cast<size_t>(a)] * hi[a]);
    if (worst > kTolerance) return false;
  }
  return true;
}

bool ConvexHull::box_outside(const double* lo, const double* hi) const {
  const size_t stride = static_cast<size_t>(dim_) + 1;
  for (size_t f = 0; f < planes_.size(); f += stride) {
    double best = planes_[f + static_cast<size_t>(dim_)];
    for (int a = 0; a < dim_; ++a)
      best += std::min(planes_[f + static_cast<size_t>(a)] * lo[a], planes_[f + static_cast<size_t>(a)] * hi[a]);
    if (best > kTolerance) return true;
  }
  return false;
}

}  // namespace cspz::detail
