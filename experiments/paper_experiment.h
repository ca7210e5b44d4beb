// `cspz experiment paper`: runs the paper's experiments (paper_options.h) into a folder as CSV
// files, records in sections.json what each section produced (or why it could not run in this
// build) and how long it took, then runs experiments/paper_report.py for the PNGs and report.md.
#pragma once

#include <string>

#include "cspz/status.h"
#include "experiments/paper_options.h"

namespace cspz::experiments {

// Creates options.out_dir when missing. REQUIRES: options.validate() is ok (checked).
Status run_paper_experiment(const PaperOptions& options, const ExperimentLog& log);

}  // namespace cspz::experiments
