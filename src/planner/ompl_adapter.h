// OMPL's interfaces backed by a SpaceView, on a RealVectorStateSpace in degrees whose bounds are
// the grid's axes: a state validity checker, a motion validator and a cost objective.
#pragma once

#include <memory>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/objectives/StateCostIntegralObjective.h>

#include "cspz/space.h"
#include "cspz/status.h"

namespace cspz::detail {

// OMPL's callbacks return bool or Cost and cannot carry a Status: the first read error is kept
// here, and the planner run reports it afterwards.
struct SpaceReadError {
  Status first;
  void record(const Status& s) {
    if (first.is_ok() && !s.is_ok()) first = s;
  }
};

// The nearest voxel of an OMPL state, clamped into the grid.
Coord nearest_voxel_of_state(const Grid& grid, const ompl::base::State* state);

// Valid when the state's nearest voxel is free.
class FreeVoxelValidityChecker final : public ompl::base::StateValidityChecker {
 public:
  FreeVoxelValidityChecker(const ompl::base::SpaceInformationPtr& si, const SpaceView& space,
                           std::shared_ptr<SpaceReadError> errors)
      : StateValidityChecker(si), space_(space), errors_(std::move(errors)) {}
  bool isValid(const ompl::base::State* state) const override;

 private:
  const SpaceView& space_;
  std::shared_ptr<SpaceReadError> errors_;
};

// A motion is valid when every voxel cell the straight segment meets is free
// (for_each_segment_cell), so no sampling resolution can skip a forbidden voxel.
class FreeCellsMotionValidator final : public ompl::base::MotionValidator {
 public:
  FreeCellsMotionValidator(const ompl::base::SpaceInformationPtr& si, const SpaceView& space,
                           std::shared_ptr<SpaceReadError> errors)
      : MotionValidator(si), space_(space), errors_(std::move(errors)) {}
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  // On failure lastValid holds the middle of the last free cell's stretch of the segment.
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                   std::pair<ompl::base::State*, double>& lastValid) const override;

 private:
  // The t at which the segment enters its first forbidden cell (and the t where the cell
  // before it was entered), or a negative t when the whole segment is free.
  void first_forbidden(const ompl::base::State* s1, const ompl::base::State* s2, double* t_bad, double* t_before) const;

  const SpaceView& space_;
  std::shared_ptr<SpaceReadError> errors_;
};

// The integral of |field| along a path: a state costs |field at its nearest voxel| * pi / 180,
// so that integrating over the state space's distance (degrees) gives field units times radians,
// the unit of the roadmap's and the grid planner's costs.
class AbsFieldCostObjective final : public ompl::base::StateCostIntegralObjective {
 public:
  AbsFieldCostObjective(const ompl::base::SpaceInformationPtr& si, const SpaceView& space,
                        std::shared_ptr<SpaceReadError> errors)
      : StateCostIntegralObjective(si, true), space_(space), errors_(std::move(errors)) {}
  ompl::base::Cost stateCost(const ompl::base::State* s) const override;

 private:
  const SpaceView& space_;
  std::shared_ptr<SpaceReadError> errors_;
};

}  // namespace cspz::detail
