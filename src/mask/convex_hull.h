// A convex hull in n-D (through qhull, libqhull_r) as the half-spaces of its facets, for the hull
// mask scheme.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "cspz/grid.h"
#include "cspz/status.h"

namespace cspz::detail {

class ConvexHull {
 public:
  // The hull of `points` (count x dim coordinates, row-major). Invalid argument when there are
  // fewer than dim + 1 points or they span less than dim dimensions (qhull finds no hull).
  // dim 1 is an interval (qhull needs dim >= 2).
  static Result<ConvexHull> of(int dim, std::span<const double> points);

  int dim() const { return dim_; }
  int facets() const { return static_cast<int>(planes_.size() / static_cast<size_t>(dim_ + 1)); }
  // Indices (into the points given to of()) of the hull's vertices, ascending.
  const std::vector<int>& vertices() const { return vertices_; }

  // True when x (dim coordinates) lies in the hull (within 1e-9 of its boundary).
  bool contains(const double* x) const;
  // Over the axis-aligned box [lo, hi] (dim coordinates each): true when the whole box lies in
  // the hull, or when it lies wholly outside one facet's half-space (so outside the hull).
  bool box_inside(const double* lo, const double* hi) const;
  bool box_outside(const double* lo, const double* hi) const;

 private:
  int dim_ = 0;
  std::vector<double> planes_;  // per facet: outward normal (dim), offset; inside: n.x + off <= 0
  std::vector<int> vertices_;
};

// The facets of the hull of `points` (dim >= 2) as planes (per facet: outward normal, offset)
// and the indices of its vertices in any order: qhull's work (convex_hull_qhull.cpp), or
// kUnsupported in a build without qhull (convex_hull_unavailable.cpp).
Status facets_of(int dim, std::span<const double> points, std::vector<double>* planes, std::vector<int>* vertices);

}  // namespace cspz::detail
