// cspz query: the value, free-ness and voxel of configurations, read from a .cspz file by the
// region-of-interest reader (only the blocks the configurations fall in are decoded).
#include <fmt/format.h>

#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "command.h"
#include "cspz/reader.h"

namespace cspz::tool {
namespace {

constexpr const char* kQueryFooter = R"(Angles are degrees, one per joint, comma-separated (--at 10,-20,0,0,30,90).
--points FILE holds one configuration a line (commas or spaces between the angles; '#' starts a
comment; '-' reads standard input). Configurations are answered in the order given: --at ones
first, then those of --points.

--interp nearest gives the value of the nearest voxel; linear interpolates over the free corners
of the grid cell holding the configuration (the nearest voxel's value when none is free).
"free" and "voxel" are those of the nearest voxel. Angles outside the grid are an error unless
--clamp is given.

Exit status: 0 on success; 2 on bad usage or input (a bad file, a configuration with the wrong
number of angles, NaN or out of range); 1 on other failures.)";

struct QueryArgs {
  std::string input;
  std::vector<std::string> at;
  std::string points;
  std::string interp = "nearest";
  bool json = false;
  bool clamp = false;
  size_t cache_bytes = ReaderOptions{}.cache_bytes;
};

// Parses "a,b,c" or "a b c": doubles; NaN is kept for the reader to reject with its message.
Result<std::vector<double>> parse_configuration(std::string text, const std::string& where) {
  for (char& c : text) {
    if (c == ',' || c == '\t') c = ' ';
  }
  std::vector<double> deg;
  std::istringstream in(text);
  std::string item;
  while (in >> item) {
    size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size())
      return Status::invalid_argument(where + ": '" + item + "' is not an angle in degrees");
    deg.push_back(v);
  }
  if (deg.empty()) return Status::invalid_argument(where + ": no angles");
  return deg;
}

Status read_points(const std::string& path, std::vector<std::vector<double>>* out) {
  std::ifstream file;
  if (path != "-") {
    file.open(path);
    if (!file) return Status::not_found(path + ": cannot open the points file");
  }
  std::istream& in = path == "-" ? std::cin : file;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    if (line.find_first_not_of(" \t\r,") == std::string::npos) continue;
    CSPZ_ASSIGN_OR_RETURN(auto q, parse_configuration(line, path + ":" + std::to_string(n)));
    out->push_back(std::move(q));
  }
  return Status::ok();
}

struct Answer {
  std::vector<double> at;
  float value;
  bool free;
  Coord voxel;
};

// A float as the shortest decimal that reads back to the same float.
double shortest(float v) { return std::stod(fmt::format("{}", v)); }

int run_query(const QueryArgs& args) {
  auto fail = [](const Status& st) { return finish("query", st); };
  std::vector<std::vector<double>> configurations;
  for (size_t i = 0; i < args.at.size(); ++i) {
    auto q = parse_configuration(args.at[i], "--at " + args.at[i]);
    if (!q.is_ok()) return fail(q.status());
    configurations.push_back(std::move(q).value());
  }
  if (!args.points.empty()) {
    const Status st = read_points(args.points, &configurations);
    if (!st.is_ok()) return fail(st);
  }
  if (configurations.empty()) return fail(Status::invalid_argument("give configurations with --at or --points"));
  const Interpolation interp = args.interp == "linear" ? Interpolation::kLinear : Interpolation::kNearest;

  auto opened = Reader::open(args.input, {.cache_bytes = args.cache_bytes, .clamp = args.clamp});
  if (!opened.is_ok()) return fail(opened.status());
  const Reader& reader = **opened;
  // Every configuration is answered before anything is printed: an error leaves no partial output.
  std::vector<Answer> answers;
  for (size_t i = 0; i < configurations.size(); ++i) {
    Answer a{configurations[i], 0.0f, false, {}};
    Status st = reader.voxel(a.at, &a.voxel);
    if (st.is_ok()) st = reader.value(a.at, interp, &a.value);
    if (st.is_ok()) st = reader.is_free(a.at, &a.free);
    if (!st.is_ok()) return fail(st.with_context("configuration " + std::to_string(i + 1)));
    answers.push_back(std::move(a));
  }
  const int rank = reader.grid().rank();
  if (args.json) {
    // One object a line, keys in the documented order.
    std::cout << "[";
    for (size_t i = 0; i < answers.size(); ++i) {
      const Answer& a = answers[i];
      const nlohmann::ordered_json o = {{"at", a.at},
                                        {"value", shortest(a.value)},
                                        {"free", a.free},
                                        {"voxel", std::vector<int64_t>(a.voxel.begin(), a.voxel.begin() + rank)}};
      std::cout << (i == 0 ? "\n  " : ",\n  ") << o.dump();
    }
    std::cout << "\n]\n";
    return 0;
  }
  const FieldInfo& info = reader.metadata().info;
  for (const Answer& a : answers) {
    std::cout << fmt::format("{}  {} = {} {}  {}  voxel {}\n", fmt::join(a.at, ","), info.name, a.value, info.unit,
                             a.free ? "free" : "forbidden", voxel_to_string(a.voxel, rank));
  }
  return 0;
}

CommandRegistration registration{
    "query", 60, [](CLI::App& root, int& exit_code) {
      auto args = std::make_shared<QueryArgs>();
      auto* cmd = root.add_subcommand("query", "Value, free-ness and voxel of configurations, read from a .cspz file");
      cmd->footer(kQueryFooter);
      cmd->add_option("MAP", args->input, "the .cspz file")->required();
      cmd->add_option("--at", args->at, "a configuration: one angle per joint in degrees, comma-separated (repeatable)")
          ->allow_extra_args(false);
      cmd->add_option("--points", args->points, "a file of configurations, one a line ('-' for standard input)");
      cmd->add_option("--interp", args->interp, "nearest or linear")
          ->check(CLI::IsMember({"nearest", "linear"}))
          ->capture_default_str();
      cmd->add_flag("--json", args->json, "print a JSON list of {at, value, free, voxel}");
      cmd->add_flag("--clamp", args->clamp, "move angles outside the grid to its nearest end instead of failing");
      cmd->add_option("--cache-bytes", args->cache_bytes, "bytes of decoded blocks to keep")->capture_default_str();
      cmd->callback([args, &exit_code] { exit_code = run_query(*args); });
    }};

}  // namespace
}  // namespace cspz::tool
