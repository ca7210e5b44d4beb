// ConvexHull's facets in a build without qhull: hull masks of 2 or more dimensions can be neither
// built nor read, and say so.
#include <string>

#include "mask/convex_hull.h"

namespace cspz::detail {

Status facets_of(int dim, std::span<const double>, std::vector<double>*, std::vector<int>*) {
  return Status::unsupported("this cspz was built without qhull, which " + std::to_string(dim) +
                             "-D hull masks need (install libqhull-dev and rebuild)");
}

}  // namespace cspz::detail
