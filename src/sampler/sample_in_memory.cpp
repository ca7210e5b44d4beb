#include <cstring>
#include <new>

#include "cspz/sampler.h"

namespace cspz {
namespace {

class InMemoryConsumer final : public BlockConsumer {
 public:
  explicit InMemoryConsumer(SampledSpace& space) : space_(space) {}
  Status consume(int64_t, const IndexBox& box, std::span<const float> field,
                 std::span<const uint8_t> forbidden) override {
    copy_box_in(space_.grid, box, field.data(), space_.field.data());
    copy_box_in(space_.grid, box, forbidden.data(), space_.forbidden.data());
    return Status::ok();
  }

 private:
  SampledSpace& space_;
};

}  // namespace

Result<SampledSpace> sample_in_memory(const RobotModel& model, const Grid& grid, const SampleOptions& options) {
  SampledSpace space;
  space.grid = grid;
  space.info = field_info_for(options.field);
  space.robot_json = model.to_json();
  try {
    space.field.resize(static_cast<size_t>(grid.size()));
    space.forbidden.resize(static_cast<size_t>(grid.size()));
  } catch (const std::bad_alloc&) {
    return Status::invalid_argument("a grid of " + std::to_string(grid.size()) +
                                    " voxels does not fit in memory; stream it with sample_space");
  }
  InMemoryConsumer consumer(space);
  CSPZ_RETURN_IF_ERROR(sample_space(model, grid, sampling_tiling(grid), options, consumer));
  return space;
}

}  // namespace cspz
