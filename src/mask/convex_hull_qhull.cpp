// ConvexHull's facets through qhull (libqhull_r), for 2 or more dimensions.
#include <cstdio>
#include <string>

#include "mask/convex_hull.h"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace cspz::detail {

Status facets_of(int dim, std::span<const double> points, std::vector<double>* planes, std::vector<int>* vertices) {
  const auto count = static_cast<int>(points.size() / static_cast<size_t>(dim));
  std::vector<double> coords(points.begin(), points.end());  // qhull wants a mutable array
  qhT qh_storage;
  qhT* qh = &qh_storage;
  FILE* null_err = std::fopen("/dev/null", "w");
  qh_zero(qh, null_err);
  char options[] = "qhull Qt";
  const int exit_code = qh_new_qhull(qh, dim, count, coords.data(), False, options, nullptr, null_err);
  if (exit_code == 0) {
    facetT* facet;
    FORALLfacets {
      for (int a = 0; a < dim; ++a) planes->push_back(facet->normal[a]);
      planes->push_back(facet->offset);
    }
    vertexT* vertex;
    FORALLvertices vertices->push_back(qh_pointid(qh, vertex->point));
  }
  qh_freeqhull(qh, !qh_ALL);
  int cur_long = 0, tot_long = 0;
  qh_memfreeshort(qh, &cur_long, &tot_long);
  if (null_err != nullptr) std::fclose(null_err);
  if (exit_code != 0 || planes->empty())
    return Status::invalid_argument("qhull found no " + std::to_string(dim) + "-D hull (flat points)");
  return Status::ok();
}

}  // namespace cspz::detail
