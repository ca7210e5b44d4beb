#include "experiments/csv_table.h"
#include "experiments/quantised_entropy.h"
#include "experiments/sections.h"

namespace cspz::experiments {

Status run_entropy_section(const PaperOptions& options, const std::string& dir) {
  CsvTable table(
      {"step_deg", "samples", "voxels", "free_voxels", "value_entropy_bits", "difference_entropy_bits", "differences"});
  for (const double step : options.entropy_steps_deg) {
    CSPZ_ASSIGN_OR_RETURN(const int64_t samples, samples_for_step(step));
    CSPZ_ASSIGN_OR_RETURN(const InchwormSetup setup, make_inchworm_setup(options.entropy_joints, samples));
    CSPZ_ASSIGN_OR_RETURN(const SampledSpace space, sample_setup(setup, options.threads));
    const QuantisedEntropy e = quantised_entropy(space);
    table.add_row({cell(step), cell(samples), cell(space.grid.size()), cell(e.values), cell(e.value_bits),
                   cell(e.difference_bits), cell(e.differences)});
  }
  return table.write(dir + "/entropy.csv");
}

}  // namespace cspz::experiments
