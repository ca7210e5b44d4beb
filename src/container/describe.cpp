#include "cspz/describe.h"

#include <algorithm>
#include <climits>
#include <nlohmann/json.hpp>

#include "container/json_fields.h"

namespace cspz {

std::vector<int> field_tt_ranks(const ContainerMetadata& m) {
  const SectionLayout& f = m.section(Section::kField);
  if (f.codec != "tt") return {};
  const auto params = nlohmann::json::parse(f.params, nullptr, /*allow_exceptions=*/false);
  std::vector<int> ranks;
  if (!params.is_object()) return ranks;
  // Shown as stored; the tt decoder checks them (TtCodecParams) when the field is read.
  const Result<std::vector<int64_t>> stored = detail::JsonFields::metadata(params, "").int64_array("ranks", kMaxRank);
  if (stored.is_ok()) {
    for (const int64_t r : *stored) ranks.push_back(static_cast<int>(std::clamp<int64_t>(r, INT_MIN, INT_MAX)));
  }
  return ranks;
}

std::string describe_json(const ContainerReader& r) {
  const ContainerMetadata& m = r.metadata();
  const uint64_t total = r.file().size();
  nlohmann::json j = {{"format_version", kFormatVersion},
                      {"tool_version", m.tool_version},
                      {"rank", m.grid.rank()},
                      {"axes", nlohmann::json::parse(axes_json(m.grid))},
                      {"voxels", m.grid.size()},
                      {"field_name", m.info.name},
                      {"field_unit", m.info.unit},
                      {"total_bytes", total},
                      {"ratio_f32", 4.0 * static_cast<double>(m.grid.size()) / static_cast<double>(total)},
                      {"forbidden_fraction", m.forbidden_fraction}};
  for (Section s : kSections) {
    const std::string p = section_name(s);
    j[p + "_codec"] = m.section(s).codec;
    j[p + "_codec_id"] = m.section(s).codec_id;
    j[p + "_block_edge"] = m.section(s).block_edge;
    j[p + "_blocks"] = r.stores_blocks(s) ? r.tiling(s).block_count() : 0;
    j[p + "_bytes"] = r.section_bytes(s);
  }
  if (const std::vector<int> ranks = field_tt_ranks(m); !ranks.empty()) j["field_ranks"] = ranks;
  // Each section's codec version, and a tiled mask's tile and cell edges, as stored (the decoders
  // check them when the sections are read).
  for (Section s : kSections) {
    const std::string p = section_name(s);
    const auto params = nlohmann::json::parse(m.section(s).params, nullptr, /*allow_exceptions=*/false);
    const bool object = params.is_object();
    const auto integer = [&](const char* key) {
      return object && params.contains(key) && params[key].is_number_integer() ? params[key] : nlohmann::json(nullptr);
    };
    j[p + "_codec_version"] = integer("codec_version");
    if (s != Section::kMask || !object) continue;
    for (const auto& [key, name] : {std::pair{"tile", "mask_tile_edge"}, std::pair{"cell", "mask_cell_edge"}}) {
      if (params.contains(key) && params[key].is_array()) j[name] = params[key];
    }
  }
  // The robot model's name and its scene (doc/scene.md), as the file's robot JSON says.
  const auto robot = nlohmann::json::parse(m.robot_json, nullptr, /*allow_exceptions=*/false);
  const nlohmann::json* model = nullptr;
  const nlohmann::json* scene = nullptr;
  if (robot.is_object()) {
    detail::JsonFields fields = detail::JsonFields::metadata(robot, "robot");
    model = fields.optional_member("model");
    scene = fields.optional_member("scene");
  }
  j["robot_model"] = model ? *model : nlohmann::json(nullptr);
  j["scene"] = scene ? *scene : nlohmann::json(nullptr);
  return j.dump(1);
}

}  // namespace cspz
