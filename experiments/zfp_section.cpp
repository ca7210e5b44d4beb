#include <string>

#include "experiments/csv_table.h"
#include "experiments/inchworm_setup.h"
#include "experiments/sections.h"
#include "peers/zfp_peer.h"

namespace cspz::experiments {

Status run_zfp_section(const PaperOptions& options, const ExperimentLog& log, const std::string& dir) {
  CsvTable table({"joints", "voxels", "max_error", "zfp_bytes", "zfp_tolerance", "zfp_max_error", "zfp_tries",
                  "zfp_compress_seconds", "zfp_decompress_seconds"});
  for (const int joints : options.zfp_joints) {
    log("zfp: " + std::to_string(joints) + " joints");
    CSPZ_ASSIGN_OR_RETURN(const InchwormSetup setup, make_inchworm_setup(joints, options.samples_per_joint));
    CSPZ_ASSIGN_OR_RETURN(const SampledSpace raw, sample_setup(setup, options.threads));
    for (const double e : options.max_errors) {
      CSPZ_ASSIGN_OR_RETURN(const peers::ZfpResult z, peers::zfp_to_max_error(raw, e));
      table.add_row({cell(joints), cell(raw.grid.size()), cell(e), cell(z.bytes), cell(z.tolerance), cell(z.max_error),
                     cell(z.tries), cell(z.compress_seconds), cell(z.decompress_seconds)});
    }
  }
  return table.write(dir + "/zfp.csv");
}

}  // namespace cspz::experiments
