#include "experiments/plot_scripts.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>

extern char** environ;

namespace cspz::experiments {
namespace {

// Debian's interpreter, which python3-matplotlib installs for (a python3 earlier on PATH, such as
// a pyenv shim, may lack it).
constexpr const char* kDebianPython = "/usr/bin/python3";

}  // namespace

std::string plot_script_dir() {
  const char* env = std::getenv("CSPZ_EXPERIMENTS_DIR");
  return env != nullptr && *env != '\0' ? std::string(env) : std::string(CSPZ_EXPERIMENTS_SCRIPT_DIR);
}

std::string plot_python() {
  const char* env = std::getenv("CSPZ_PYTHON");
  if (env != nullptr && *env != '\0') return env;
  return access(kDebianPython, X_OK) == 0 ? kDebianPython : "python3";
}

Status run_plot_script(const std::string& script, const std::vector<std::string>& args) {
  const std::string python = plot_python();
  std::vector<std::string> argv_text{python, plot_script_dir() + "/" + script};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawnp(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ) != 0) {
    return Status::io_error("cannot start " + python + " for " + script);
  }
  int wstatus = 0;
  if (waitpid(pid, &wstatus, 0) < 0) return Status::io_error("lost the python3 process running " + script);
  if (!WIFEXITED(wstatus) || WEXITSTATUS(wstatus) != 0) {
    return Status::internal(script + " failed (python3 with matplotlib is installed by scripts/install-deps.sh)");
  }
  return Status::ok();
}

}  // namespace cspz::experiments
