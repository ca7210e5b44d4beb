// The paper's check that compression is usable: one roadmap, planned on raw and restored data.
#include <cmath>
#include <string>
#include <utility>

#include "cspz/planner.h"
#include "planner/endpoints.h"

namespace cspz {

Result<RoadmapComparison> compare_roadmaps(const SpaceView& raw, const SpaceView& restored, const Coord& start,
                                           const Coord& goal, const RoadmapOptions& options) {
  if (!(raw.grid() == restored.grid())) {
    return Status::invalid_argument("the raw and the restored space have different grids");
  }
  for (const auto& [view, name] : {std::pair{&raw, "raw"}, std::pair{&restored, "restored"}}) {
    CSPZ_RETURN_IF_ERROR(
        detail::check_endpoint(*view, start, "start").with_context(std::string("on ") + name + " data"));
    CSPZ_RETURN_IF_ERROR(detail::check_endpoint(*view, goal, "goal").with_context(std::string("on ") + name + " data"));
  }
  RoadmapComparison c;
  const SpaceView* views[] = {&raw, &restored};
  CSPZ_ASSIGN_OR_RETURN(c.anchors, draw_anchors(views, options.anchors, options.seed));
  CSPZ_ASSIGN_OR_RETURN(c.raw, plan_roadmap(raw, start, goal, c.anchors));
  CSPZ_ASSIGN_OR_RETURN(c.restored, plan_roadmap(restored, start, goal, c.anchors));
  c.same_vertices = c.raw.found == c.restored.found && c.raw.vertices == c.restored.vertices;
  c.identical = c.same_vertices && c.raw.path.voxels == c.restored.path.voxels;
  if (!c.raw.found || !c.restored.found) return c;

  const double a = c.raw.path.cost;
  const double b = c.restored.path.cost;
  c.cost_relative_difference = a == 0.0 ? (b == 0.0 ? 0.0 : INFINITY) : (b - a) / a;
  CSPZ_ASSIGN_OR_RETURN(const PathMeasure raw_on_raw, measure_path(raw, c.raw.path.voxels));
  CSPZ_ASSIGN_OR_RETURN(const PathMeasure restored_on_restored, measure_path(restored, c.restored.path.voxels));
  CSPZ_ASSIGN_OR_RETURN(const PathMeasure restored_on_raw, measure_path(raw, c.restored.path.voxels));
  c.summed_abs_field_raw = raw_on_raw.summed_abs_field;
  c.summed_abs_field_restored = restored_on_restored.summed_abs_field;
  c.summed_abs_field_difference = c.summed_abs_field_restored - c.summed_abs_field_raw;
  c.cost_restored_path_on_raw = restored_on_raw.cost;
  return c;
}

}  // namespace cspz
