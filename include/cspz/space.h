// What a planner reads from a configuration space: a value and a free bit per voxel. A raw
// array in memory and a compressed file's reader both offer it, so a planner runs on either and
// the two runs can be compared.
#pragma once

#include "cspz/field.h"
#include "cspz/grid.h"
#include "cspz/status.h"

namespace cspz {

class SpaceView {
 public:
  virtual ~SpaceView() = default;
  virtual const Grid& grid() const = 0;
  // The field at a voxel. REQUIRES: grid().contains(voxel).
  virtual Status value_at(const Coord& voxel, float* value) const = 0;
  // Whether a voxel is free (physical). REQUIRES: grid().contains(voxel).
  virtual Status is_free_at(const Coord& voxel, bool* free) const = 0;
};

// A SpaceView over a SampledSpace in memory. The space must outlive the view.
class InMemorySpace final : public SpaceView {
 public:
  explicit InMemorySpace(const SampledSpace& space) : space_(space) {}
  const Grid& grid() const override { return space_.grid; }
  Status value_at(const Coord& voxel, float* value) const override {
    *value = space_.field[static_cast<size_t>(space_.grid.flat_index(voxel))];
    return Status::ok();
  }
  Status is_free_at(const Coord& voxel, bool* free) const override {
    *free = space_.forbidden[static_cast<size_t>(space_.grid.flat_index(voxel))] == 0;
    return Status::ok();
  }

 private:
  const SampledSpace& space_;
};

}  // namespace cspz
