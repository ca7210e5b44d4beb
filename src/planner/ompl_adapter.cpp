#include "planner/ompl_adapter.h"

#include <cmath>
#include <numbers>

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include "planner/segment_cells.h"

namespace cspz::detail {

namespace {

std::span<const double> angles_of(const ompl::base::State* state, int rank) {
  return {state->as<ompl::base::RealVectorStateSpace::StateType>()->values, static_cast<size_t>(rank)};
}

}  // namespace

Coord nearest_voxel_of_state(const Grid& grid, const ompl::base::State* state) {
  const std::span<const double> deg = angles_of(state, grid.rank());
  Coord voxel{};
  for (int k = 0; k < grid.rank(); ++k) voxel[k] = grid.axis(k).nearest_index(deg[k]);
  return voxel;
}

bool FreeVoxelValidityChecker::isValid(const ompl::base::State* state) const {
  bool free = false;
  const Status s = space_.is_free_at(nearest_voxel_of_state(space_.grid(), state), &free);
  errors_->record(s);
  return s.is_ok() && free;
}

void FreeCellsMotionValidator::first_forbidden(const ompl::base::State* s1, const ompl::base::State* s2, double* t_bad,
                                               double* t_before) const {
  const Grid& grid = space_.grid();
  *t_bad = -1.0;
  *t_before = 0.0;
  double t_last_free = 0.0;
  for_each_segment_cell(grid, angles_of(s1, grid.rank()), angles_of(s2, grid.rank()), [&](const Coord& cell, double t) {
    bool free = false;
    const Status s = space_.is_free_at(cell, &free);
    errors_->record(s);
    if (s.is_ok() && free) {
      t_last_free = t;
      return true;
    }
    *t_bad = t;
    *t_before = t_last_free;
    return false;
  });
}

bool FreeCellsMotionValidator::checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const {
  double t_bad = 0.0;
  double t_before = 0.0;
  first_forbidden(s1, s2, &t_bad, &t_before);
  const bool valid = t_bad < 0;
  (valid ? valid_ : invalid_)++;
  return valid;
}

bool FreeCellsMotionValidator::checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                                           std::pair<ompl::base::State*, double>& lastValid) const {
  double t_bad = 0.0;
  double t_before = 0.0;
  first_forbidden(s1, s2, &t_bad, &t_before);
  if (t_bad < 0) {
    ++valid_;
    return true;
  }
  ++invalid_;
  // The first cell is free when s1 is valid (the caller's promise), so t_bad > 0 then.
  lastValid.second = t_bad > 0 ? 0.5 * (t_before + t_bad) : 0.0;
  if (lastValid.first != nullptr) si_->getStateSpace()->interpolate(s1, s2, lastValid.second, lastValid.first);
  return false;
}

ompl::base::Cost AbsFieldCostObjective::stateCost(const ompl::base::State* s) const {
  float value = 0.0f;
  const Status st = space_.value_at(nearest_voxel_of_state(space_.grid(), s), &value);
  errors_->record(st);
  return ompl::base::Cost(std::fabs(static_cast<double>(value)) * std::numbers::pi / 180.0);
}

}  // namespace cspz::detail
