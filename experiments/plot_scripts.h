// Running the experiments' plotting scripts (experiments/*.py, python3 + matplotlib), which read
// the CSV files a run wrote and write PNGs and report.md beside them.
#pragma once

#include <string>
#include <vector>

#include "cspz/status.h"

namespace cspz::experiments {

// The folder holding the scripts: $CSPZ_EXPERIMENTS_DIR when set, else the source tree's
// experiments/ folder this library was built from.
std::string plot_script_dir();

// The interpreter: $CSPZ_PYTHON when set, else /usr/bin/python3 (Debian's, with matplotlib) when
// it exists, else python3 from PATH.
std::string plot_python();

// Runs `<plot_python()> <plot_script_dir()>/<script> args...` and waits for it; an error naming the
// script when it cannot start or exits non-zero.
Status run_plot_script(const std::string& script, const std::vector<std::string>& args);

}  // namespace cspz::experiments
