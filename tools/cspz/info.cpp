// cspz info FILE [--json]: the grid, the codecs, the sizes, the ratio, the forbidden fraction, and
// the robot and scene the space was sampled from.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "command.h"
#include "container_input.h"
#include "cspz/container.h"
#include "cspz/describe.h"
#include "cspz/robot.h"

namespace cspz::tool {
namespace {

std::string edge_text(const std::vector<int64_t>& edge) {
  std::string s;
  for (size_t i = 0; i < edge.size(); ++i) s += (i ? "x" : "") + std::to_string(edge[i]);
  return s;
}

void print_text(const std::string& path, const ContainerReader& r) {
  const ContainerMetadata& m = r.metadata();
  std::cout << fmt::format("{}: cspz container, format {}, written by cspz {}\n", path, kFormatVersion, m.tool_version);
  std::cout << fmt::format("grid       {} joints, {} voxels\n", m.grid.rank(), m.grid.size());
  for (int a = 0; a < m.grid.rank(); ++a) {
    const Axis& ax = m.grid.axis(a);
    std::cout << fmt::format("  joint {}  {} .. {} deg, {} samples\n", a + 1, ax.min_deg, ax.max_deg, ax.samples);
  }
  std::cout << fmt::format("field      {} [{}]\n", m.info.name, m.info.unit);
  for (Section s : kSections) {
    const SectionLayout& l = m.section(s);
    std::cout << fmt::format("{:<10} codec {} (id {}), blocks {}, {} blocks stored, {} bytes\n",
                             std::string(section_name(s)) + " data", l.codec, l.codec_id, edge_text(l.block_edge),
                             r.stores_blocks(s) ? r.tiling(s).block_count() : 0, r.section_bytes(s));
  }
  if (const std::vector<int> ranks = field_tt_ranks(m); !ranks.empty()) {
    std::cout << fmt::format("field tt   bond ranks {}\n", fmt::join(ranks, ","));
  }
  std::cout << fmt::format("forbidden  {:.4f} of the voxels\n", m.forbidden_fraction);
  if (auto robot = robot_from_json(m.robot_json); robot.is_ok()) {
    std::cout << fmt::format("robot      {}, {} joints\n",
                             nlohmann::json::parse(m.robot_json)["model"].get<std::string>(), (*robot)->dof());
    std::cout << fmt::format("scene      {}\n", (*robot)->scene().describe());
  }
  std::cout << fmt::format("total      {} bytes, ratio {:.4g} against the field as float32\n", r.file().size(),
                           4.0 * static_cast<double>(m.grid.size()) / static_cast<double>(r.file().size()));
}

struct InfoOptions {
  std::string path;
  bool json = false;
};

int run_info(const InfoOptions& o) {
  auto r = ContainerReader::open(o.path);
  if (!r.is_ok()) {
    return finish("info", explain_not_a_container(o.path, r.status()));
  }
  if (o.json) {
    std::cout << describe_json(*r.value()) << "\n";
  } else {
    print_text(o.path, *r.value());
  }
  return 0;
}

CommandRegistration reg{
    "info", 40, [](CLI::App& root, int& exit_code) {
      auto opts = std::make_shared<InfoOptions>();
      auto* cmd = root.add_subcommand("info", "Describe a .cspz file: grid, codecs, sizes, ratio, forbidden fraction");
      cmd->add_option("file", opts->path, "The .cspz file")->required();
      cmd->add_flag("--json", opts->json,
                    "Print one JSON object (rank, axes, field_codec, field_codec_version, field_ranks for tt, "
                    "mask_codec, mask_codec_version, mask_tile_edge and mask_cell_edge for a tiled mask, "
                    "field_bytes, mask_bytes, total_bytes, ratio_f32, forbidden_fraction, robot_model, scene, ...)");
      cmd->callback([opts, &exit_code] { exit_code = run_info(*opts); });
    }};

}  // namespace
}  // namespace cspz::tool
