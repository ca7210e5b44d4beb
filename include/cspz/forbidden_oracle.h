// Where the analytic mask scheme (cspz/mask.h) gets its answers: a file stores no mask bits, only
// the description of the robot model that produced it (ContainerMetadata::robot_json), and a
// reader asks an oracle rebuilt from that description which voxels are forbidden.
//
// The core library knows no robot model: cspz_robotics installs the oracle of its models (the
// inchworm, URDF arms) with install_robot_models() in cspz/robot.h. A program without it reads
// every other mask scheme and gets kUnsupported for an analytic one.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string_view>

#include "cspz/grid.h"
#include "cspz/status.h"

namespace cspz {

class ForbiddenOracle {
 public:
  virtual ~ForbiddenOracle() = default;
  // Writes 1 (forbidden) or 0 (free) for every voxel of `box`, in C order over the box.
  // REQUIRES: `box` lies in the oracle's grid; out.size() >= box.voxels(rank). Safe to call
  // from many threads at once.
  virtual Status forbidden_box(const IndexBox& box, std::span<uint8_t> out) const = 0;
  // Whether one voxel is forbidden, as forbidden_box answers it. Allocates nothing once as many
  // threads as call it at once have each called it before. REQUIRES: `voxel` lies in the grid.
  // Safe to call from many threads at once.
  virtual bool forbidden_voxel(const Coord& voxel) const = 0;
};

// Builds the oracle of the model described by `robot_json` on `grid`. kInvalidArgument when the
// description is empty or does not match the grid; kCorruption when it is malformed.
using ForbiddenOracleFactory = Result<std::unique_ptr<ForbiddenOracle>> (*)(const Grid& grid,
                                                                            std::string_view robot_json);

// Installs the factory that analytic mask decoders use (one for the whole process; installing
// again replaces it). Thread-safe.
void set_forbidden_oracle_factory(ForbiddenOracleFactory factory);
// The installed factory, or nullptr.
ForbiddenOracleFactory forbidden_oracle_factory();

}  // namespace cspz
