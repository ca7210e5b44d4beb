#include <vector>

#include "experiments/csv_table.h"
#include "experiments/restoration_error.h"
#include "experiments/sections.h"

namespace cspz::experiments {

Status write_slices(const PaperOptions& options, const SampledSpace& raw, std::span<const DataLevel> levels,
                    const std::string& dir) {
  const Grid& grid = raw.grid;
  if (grid.rank() != 3) return Status::invalid_argument("the slice figure needs a 3-joint map");
  CsvTable summary({"level", "rate", "bytes", "normalised_mse", "normalised_max_error"});
  CsvTable slices({"level", "joint1_deg", "joint2_deg", "joint3_deg", "value", "free"});
  for (const DataLevel& level : levels) {
    const RestorationError err = restoration_error(raw, level.space->field);
    summary.add_row(
        {level.label, level.rate, cell(level.bytes), cell(err.normalised_mse), cell(err.normalised_max_error)});
    for (const double q1 : options.slice_joint1_deg) {
      const int64_t i = grid.axis(0).nearest_index(q1);
      for (int64_t j = 0; j < grid.shape()[1]; ++j) {
        for (int64_t k = 0; k < grid.shape()[2]; ++k) {
          const auto flat = static_cast<size_t>(grid.flat_index(Coord{i, j, k}));
          slices.add_row({level.label, cell(grid.axis(0).angle_deg(i)), cell(grid.axis(1).angle_deg(j)),
                          cell(grid.axis(2).angle_deg(k)), cell(static_cast<double>(level.space->field[flat])),
                          cell(raw.forbidden[flat] == 0)});
        }
      }
    }
  }
  CSPZ_RETURN_IF_ERROR(summary.write(dir + "/slice_levels.csv"));
  return slices.write(dir + "/slices.csv");
}

}  // namespace cspz::experiments
