// Running an OMPL planner on a SpaceView.
#include <exception>
#include <memory>
#include <string>

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "core/name_table.h"
#include "cspz/planner.h"
#include "planner/endpoints.h"
#include "planner/ompl_adapter.h"

namespace cspz {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

constexpr detail::NameTable<OmplPlannerKind, 3> kPlannerNames{{{{OmplPlannerKind::kPrmStar, "prm-star"},
                                                                {OmplPlannerKind::kLazyPrmStar, "lazy-prm-star"},
                                                                {OmplPlannerKind::kRrtConnect, "rrt-connect"}}}};

ob::PlannerPtr make_planner(OmplPlannerKind kind, const ob::SpaceInformationPtr& si) {
  switch (kind) {
    case OmplPlannerKind::kPrmStar:
      return std::make_shared<og::PRMstar>(si);
    case OmplPlannerKind::kLazyPrmStar:
      return std::make_shared<og::LazyPRMstar>(si);
    case OmplPlannerKind::kRrtConnect:
      break;
  }
  return std::make_shared<og::RRTConnect>(si);
}

// Restores OMPL's log level when a run ends.
class OmplLogLevel {
 public:
  explicit OmplLogLevel(ompl::msg::LogLevel level) : saved_(ompl::msg::getLogLevel()) { ompl::msg::setLogLevel(level); }
  ~OmplLogLevel() { ompl::msg::setLogLevel(saved_); }

 private:
  ompl::msg::LogLevel saved_;
};

// Checks an endpoint given in degrees and returns its voxel.
Result<Coord> endpoint_voxel(const SpaceView& space, std::span<const double> deg, const std::string& role) {
  const Grid& grid = space.grid();
  if (static_cast<int>(deg.size()) != grid.rank()) {
    return Status::invalid_argument(role + " has " + std::to_string(deg.size()) + " angles, the grid has " +
                                    std::to_string(grid.rank()) + " joints");
  }
  Result<Coord> voxel = grid.nearest_voxel(deg);
  if (!voxel.is_ok()) return voxel.status().with_context(role);
  CSPZ_RETURN_IF_ERROR(detail::check_endpoint(space, *voxel, role));
  return voxel;
}

Result<OmplPlan> run_planner(const SpaceView& space, std::span<const double> start_deg,
                             std::span<const double> goal_deg, const OmplOptions& options) {
  const Grid& grid = space.grid();
  const int rank = grid.rank();
  auto state_space = std::make_shared<ob::RealVectorStateSpace>(static_cast<unsigned>(rank));
  ob::RealVectorBounds bounds(static_cast<unsigned>(rank));
  for (int k = 0; k < rank; ++k) {
    bounds.setLow(static_cast<unsigned>(k), grid.axis(k).min_deg);
    bounds.setHigh(static_cast<unsigned>(k), grid.axis(k).max_deg);
  }
  state_space->setBounds(bounds);

  og::SimpleSetup setup(state_space);
  const ob::SpaceInformationPtr& si = setup.getSpaceInformation();
  auto errors = std::make_shared<detail::SpaceReadError>();
  setup.setStateValidityChecker(std::make_shared<detail::FreeVoxelValidityChecker>(si, space, errors));
  si->setMotionValidator(std::make_shared<detail::FreeCellsMotionValidator>(si, space, errors));
  auto objective = std::make_shared<detail::AbsFieldCostObjective>(si, space, errors);
  objective->setCostThreshold(ob::Cost(0.0));  // optimising planners use the whole time budget
  setup.setOptimizationObjective(objective);

  ob::ScopedState<> start(state_space);
  ob::ScopedState<> goal(state_space);
  for (int k = 0; k < rank; ++k) {
    start[static_cast<unsigned>(k)] = start_deg[static_cast<size_t>(k)];
    goal[static_cast<unsigned>(k)] = goal_deg[static_cast<size_t>(k)];
  }
  setup.setStartAndGoalStates(start, goal);
  setup.setPlanner(make_planner(options.planner, si));
  setup.setup();

  const ob::PlannerStatus status = setup.solve(options.time_seconds);
  CSPZ_RETURN_IF_ERROR(errors->first);
  OmplPlan plan;
  plan.found = status == ob::PlannerStatus::EXACT_SOLUTION;
  if (!plan.found) return plan;
  og::PathGeometric path = setup.getSolutionPath();
  for (const ob::State* s : path.getStates()) {
    const double* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
    plan.waypoints_deg.emplace_back(v, v + rank);
  }
  plan.cost = path.cost(objective).value();
  CSPZ_RETURN_IF_ERROR(errors->first);
  return plan;
}

}  // namespace

Result<OmplPlannerKind> ompl_planner_from_name(const std::string& name) {
  return kPlannerNames.parse(name, "OMPL planner");
}

const char* ompl_planner_name(OmplPlannerKind kind) { return kPlannerNames.name(kind); }

Result<OmplPlan> plan_with_ompl(const SpaceView& space, std::span<const double> start_deg,
                                std::span<const double> goal_deg, const OmplOptions& options) {
  const Grid& grid = space.grid();
  for (int k = 0; k < grid.rank(); ++k) {
    if (grid.axis(k).samples < 2) {
      return Status::invalid_argument("OMPL needs every joint to span an interval; joint " + std::to_string(k + 1) +
                                      " has one sample");
    }
  }
  if (!(options.time_seconds > 0)) return Status::invalid_argument("the OMPL time budget must be positive");
  CSPZ_RETURN_IF_ERROR(endpoint_voxel(space, start_deg, "start").status());
  CSPZ_RETURN_IF_ERROR(endpoint_voxel(space, goal_deg, "goal").status());
  const OmplLogLevel quiet(ompl::msg::LOG_NONE);
  // OMPL seeds every RNG it creates from one global generator; reseeding it before each run
  // makes the run's samples depend on the seed only.
  ompl::RNG::setSeed(options.seed == 0 ? 1u : options.seed);
  try {
    return run_planner(space, start_deg, goal_deg, options);
  } catch (const std::exception& e) {
    return Status::internal(std::string("OMPL failed: ") + e.what());
  }
}

}  // namespace cspz
