#include <chrono>

#include "experiments/compressed_map.h"
#include "experiments/csv_table.h"
#include "experiments/restoration_error.h"
#include "experiments/sections.h"

namespace cspz::detail {

std::vector<std::string> compression_columns() {
  return {"joints",      "voxels",       "free_voxels",      "rate_mode",      "rate_value",          "file_bytes",
          "field_bytes", "mask_bytes",   "ratio_vs_float32", "ratio_vs_8bit",  "normalised_mse",      "normalised_max_error",
          "seconds"};
}

Status add_compression_rows(const PaperOptions& options, const SampledSpace& raw, CsvTable* table) {
  std::vector<RateControl> rates;
  for (const double t : options.thresholds) rates.push_back({RateMode::kThreshold, t});
  for (const double e : options.max_errors) rates.push_back({RateMode::kMaxError, e});
  const auto voxels = static_cast<double>(raw.grid.size());
  for (const RateControl& rate : rates) {
    const auto t0 = std::chrono::steady_clock::now();
    CSPZ_ASSIGN_OR_RETURN(const CompressedMap map, compress_to_memory(raw, rate, options.threads));
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    CSPZ_ASSIGN_OR_RETURN(const SampledSpace restored, decode_whole(map));
    if (restored.forbidden != raw.forbidden) return Status::internal("the lossless mask did not restore exactly");
    const RestorationError err = restoration_error(raw, restored.field);
    const auto file_bytes = static_cast<double>(map.file.size());
    table->add_row({cell(raw.grid.rank()), cell(raw.grid.size()), cell(err.free_voxels),
                    rate.mode == RateMode::kThreshold ? "threshold" : "max-error", cell(rate.value),
                    cell(static_cast<int64_t>(map.file.size())), cell(map.field_bytes), cell(map.mask_bytes),
                    cell(4 * voxels / file_bytes), cell(voxels / file_bytes), cell(err.normalised_mse),
                    cell(err.normalised_max_error), cell(seconds)});
  }
  return Status::ok();
}

}  // namespace cspz::detail
