#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "cspz/reader.h"
#include "cspz/sampler.h"

#include "experiments/compressed_map.h"
#include "experiments/csv_table.h"
#include "experiments/restoration_error.h"
#include "experiments/sections.h"

namespace cspz::experiments {

std::vector<std::string> compression_columns() {
  return {"joints",      "voxels",     "free_voxels",      "rate_mode",     "rate_value",     "file_bytes",
          "field_bytes", "mask_bytes", "ratio_vs_float32", "ratio_vs_8bit", "normalised_mse", "normalised_max_error",
          "field_codec", "mask_codec", "seconds"};
}

namespace {

std::vector<RateControl> table_rates(const PaperOptions& options) {
  std::vector<RateControl> rates;
  for (const double t : options.thresholds) rates.push_back({RateMode::kThreshold, t});
  for (const double e : options.max_errors) rates.push_back({RateMode::kMaxError, e});
  return rates;
}

void add_row(const Grid& grid, const RateControl& rate, const CompressedMap& map, const RestorationError& err,
             double seconds, CsvTable* table) {
  const auto voxels = static_cast<double>(grid.size());
  const auto file_bytes = static_cast<double>(map.file.size());
  table->add_row({cell(grid.rank()), cell(grid.size()), cell(err.free_voxels),
                  rate.mode == RateMode::kThreshold ? "threshold" : "max-error", cell(rate.value),
                  cell(static_cast<int64_t>(map.file.size())), cell(map.field_bytes), cell(map.mask_bytes),
                  cell(4 * voxels / file_bytes), cell(voxels / file_bytes), cell(err.normalised_mse),
                  cell(err.normalised_max_error), map.field_codec, map.mask_codec, cell(seconds)});
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Samples the space again, block by block, and compares each block with the reader's answers.
class CompareWithReader final : public BlockConsumer {
 public:
  explicit CompareWithReader(const Reader& reader) : reader_(reader) {}
  Status consume(int64_t, const IndexBox& box, std::span<const float> field,
                 std::span<const uint8_t> forbidden) override {
    restored_.resize(field.size());
    restored_mask_.resize(field.size());
    CSPZ_RETURN_IF_ERROR(reader_.read_box(box, restored_, restored_mask_));
    if (!std::equal(forbidden.begin(), forbidden.end(), restored_mask_.begin())) {
      return Status::internal("the analytic mask disagrees with the sampled one");
    }
    sum.add(field, forbidden, restored_);
    return Status::ok();
  }
  RestorationErrorSum sum;

 private:
  const Reader& reader_;
  std::vector<float> restored_;
  std::vector<uint8_t> restored_mask_;
};

}  // namespace

std::string rate_text(const RateControl& rate) {
  return std::string(rate.mode == RateMode::kThreshold ? "--threshold " : "--max-error ") + cell(rate.value);
}

Status add_compression_rows(const PaperOptions& options, const SampledSpace& raw, CsvTable* table) {
  const auto t_mask = std::chrono::steady_clock::now();
  CSPZ_ASSIGN_OR_RETURN(const EncodedMask mask, encode_experiment_mask(raw));
  const double mask_seconds = seconds_since(t_mask);
  for (const RateControl& rate : table_rates(options)) {
    const auto t0 = std::chrono::steady_clock::now();
    CSPZ_ASSIGN_OR_RETURN(const CompressedMap map,
                          compress_to_memory(raw, mask, rate, FieldLayout::kWholeAxes, options.threads));
    const double seconds = seconds_since(t0);
    CSPZ_ASSIGN_OR_RETURN(const SampledSpace restored, decode_whole(map));
    if (restored.forbidden != raw.forbidden) return Status::internal("the lossless mask did not restore exactly");
    add_row(raw.grid, rate, map, restoration_error(raw, restored.field), mask_seconds + seconds, table);
  }
  return Status::ok();
}

Status add_streamed_compression_rows(const PaperOptions& options, const InchwormSetup& setup, const ExperimentLog& log,
                                     CsvTable* table) {
  for (const RateControl& rate : table_rates(options)) {
    log("tables: " + std::to_string(setup.grid.rank()) + " joints streamed, " + rate_text(rate));
    const auto t0 = std::chrono::steady_clock::now();
    CSPZ_ASSIGN_OR_RETURN(const CompressedMap map, stream_to_memory(*setup.model, setup.grid, rate, options.threads));
    const double seconds = seconds_since(t0);
    // A cache for every mask block: the analytic mask's blocks straddle the field's.
    CSPZ_ASSIGN_OR_RETURN(const auto reader, Reader::open_memory(map.file, {.cache_bytes = size_t{1} << 30}));
    CompareWithReader compare(*reader);
    SampleOptions sampling;
    sampling.threads = options.threads;
    CSPZ_ASSIGN_OR_RETURN(const BlockTiling tiling,
                          BlockTiling::make(setup.grid, reader->metadata().section(Section::kField).block_edge));
    CSPZ_RETURN_IF_ERROR(sample_space(*setup.model, setup.grid, tiling, sampling, compare));
    add_row(setup.grid, rate, map, compare.sum.result(), seconds, table);
  }
  return Status::ok();
}

}  // namespace cspz::experiments
