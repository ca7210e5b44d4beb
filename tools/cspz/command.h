// How a subcommand joins the `cspz` tool: each tools/cspz/<name>.cpp defines one
// CommandRegistration at namespace scope, naming a function that adds its CLI11 subcommand.
//
//   static cspz::tool::CommandRegistration reg{"info", 40, [](CLI::App& root, int& exit_code) {
//     auto* cmd = root.add_subcommand("info", "Describe a .cspz file");
//     ...
//     cmd->callback([&exit_code, ...] { exit_code = run_info(...); });
//   }};
//
// A callback sets exit_code: 0 on success, 2 on bad usage or input, 1 on other failures
// (cspz::exit_code_for maps a Status). Messages for the user go to stderr, one line each,
// prefixed "cspz <subcommand>: ".
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "cspz/status.h"

namespace cspz::tool {

using CommandSetup = std::function<void(CLI::App& root, int& exit_code)>;

struct CommandRegistration {
  // `order` places the subcommand in `cspz --help` (lower first).
  CommandRegistration(std::string name, int order, CommandSetup setup);
};

struct RegisteredCommand {
  std::string name;
  int order;
  CommandSetup setup;
};

// Every registered subcommand, sorted by order then name.
std::vector<RegisteredCommand> registered_commands();

// The library's messages name options (CompressOptions::block_edge); the user gave flags.
// Replaces each option name the tool sets from a flag with that flag (--block).
std::string flags_for_options(std::string message);

// Prints "cspz <command>: <message>" on stderr, options named as flags.
void print_error(const std::string& command, const std::string& message);
// Prints "cspz <command>: <message>" on stderr: what a run found that the user should know (what
// an SRDF gave, a warning), whatever the output format.
void print_note(const std::string& command, const std::string& message);

// How a subcommand ends on a Status: prints it as print_error does, with its kind ("invalid
// argument: ..."), unless it is ok, and returns its exit code (cspz::exit_code_for).
int finish(const std::string& command, const Status& status);

// True when stderr is a terminal (progress is shown only then).
bool stderr_is_terminal();

}  // namespace cspz::tool
