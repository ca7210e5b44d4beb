// Runs the built `cspz` tool (CSPZ_TOOL) as a user would and captures what it says.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

namespace cspz::testing {

struct ToolRun {
  int exit_code = -1;  // -1 when the tool did not exit normally (a crash)
  std::string out;
  std::string err;
};

inline std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

inline std::string slurp_and_remove(const std::string& path) {
  std::ifstream in(path);
  std::string s{std::istreambuf_iterator<char>(in), {}};
  ::unlink(path.c_str());
  return s;
}

// The words of a command line whose arguments hold no spaces, for run_tool.
inline std::vector<std::string> split_words(const std::string& line) {
  std::istringstream in(line);
  return {std::istream_iterator<std::string>(in), {}};
}

// Runs `cspz args...` with stdin closed.
inline ToolRun run_tool(const std::vector<std::string>& args) {
  char out_name[] = "/tmp/cspz_tool_out_XXXXXX";
  char err_name[] = "/tmp/cspz_tool_err_XXXXXX";
  ::close(::mkstemp(out_name));
  ::close(::mkstemp(err_name));
  std::string cmd = shell_quote(CSPZ_TOOL);
  for (const auto& a : args) cmd += " " + shell_quote(a);
  cmd += " </dev/null >" + std::string(out_name) + " 2>" + std::string(err_name);
  const int status = std::system(cmd.c_str());
  ToolRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = slurp_and_remove(out_name);
  run.err = slurp_and_remove(err_name);
  return run;
}

}  // namespace cspz::testing
