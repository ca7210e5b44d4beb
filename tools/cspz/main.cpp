// cspz: compress hyper-redundant robots' configuration spaces and read them back by region.
#include <unistd.h>
#include <algorithm>
#include <cstdio>
#include <iostream>

#include "command.h"
#include "cspz/robot.h"

namespace cspz::tool {

namespace {
std::vector<RegisteredCommand>& registry() {
  static std::vector<RegisteredCommand> commands;
  return commands;
}
}  // namespace

CommandRegistration::CommandRegistration(std::string name, int order, CommandSetup setup) {
  registry().push_back({std::move(name), order, std::move(setup)});
}

std::vector<RegisteredCommand> registered_commands() {
  auto commands = registry();
  std::sort(commands.begin(), commands.end(),
            [](const auto& a, const auto& b) { return a.order != b.order ? a.order < b.order : a.name < b.name; });
  return commands;
}

void print_note(const std::string& command, const std::string& message) {
  std::cerr << "cspz " << command << ": " << message << "\n";
}

void print_error(const std::string& command, const std::string& message) {
  print_note(command, flags_for_options(message));
}

int finish(const std::string& command, const Status& status) {
  if (!status.is_ok()) print_error(command, status.to_string());
  return exit_code_for(status);
}

bool stderr_is_terminal() { return isatty(STDERR_FILENO) == 1; }

}  // namespace cspz::tool

int main(int argc, char** argv) {
  CLI::App app{
      "cspz: compress the configuration spaces of hyper-redundant robots and read them back a region at a time"};
  app.set_version_flag("--version", std::string("cspz ") + CSPZ_VERSION);
  app.require_subcommand(1);
  int exit_code = 0;
  // Files whose mask is analytic rerun the robot model's collision check.
  cspz::install_robot_models();
  for (const auto& c : cspz::tool::registered_commands()) c.setup(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const std::exception& e) {
    // A bug (the library returns a Status, it does not throw) or memory running out: an error
    // with a message and exit 1, never an abort.
    const auto& run = app.get_subcommands();
    cspz::tool::print_error(run.empty() ? "" : run.front()->get_name(), std::string("internal error: ") + e.what());
    return 1;
  }
  return exit_code;
}
