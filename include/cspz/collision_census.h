// Which of a robot's parts touch, pair by pair, over a set of configurations: the evidence behind
// an SRDF's disabled pairs (`cspz robot --check`: pairs that touch always, never, or at the zero
// pose) and behind a warning that a space is almost all forbidden (which pairs and scene objects
// cause it).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "cspz/grid.h"
#include "cspz/robot.h"
#include "cspz/status.h"

namespace cspz {

struct CollisionCensus {
  std::vector<PartPair> pairs;  // the model's part_pairs()
  int64_t configurations = 0;
  std::vector<uint8_t> touching;  // configurations x pairs.size(), row-major: 1 = the pair touches

  // Configurations in which pair `pair` touches.
  int64_t touching_count(size_t pair) const;
  // Configurations in which a checked pair touches, not counting the pairs with ignore[pair] = 1
  // (ignore empty, or one entry a pair): with ignore empty, the model's forbidden configurations.
  int64_t forbidden(std::span<const uint8_t> ignore = {}) const;
};

// The census of `model` at `configurations_deg` (row-major, model.dof() angles a configuration),
// on `threads` threads (0: one per core); the result does not depend on the thread count.
// A model without part pairs (no shapes, or not offering them) has a census of no pairs. Errors:
// invalid argument when the angles are not whole configurations; those of the model's contacts.
Result<CollisionCensus> collision_census(const RobotModel& model, std::span<const double> configurations_deg,
                                         int threads = 0);

// `count` configurations (row-major) drawn uniformly over the axes' ranges, or over their samples
// when `on_samples`, by a generator seeded with `seed`: the same on every run and platform.
std::vector<double> random_configurations(std::span<const Axis> axes, int64_t count, uint64_t seed,
                                          bool on_samples = false);

}  // namespace cspz
