// ContainerMetadata <-> the JSON text of the metadata section (doc/format.md, "Metadata").
#include <cmath>

#include "container/json_fields.h"
#include "cspz/container.h"

namespace cspz {

using nlohmann::json;

const char* section_name(Section s) { return s == Section::kField ? "field" : "mask"; }

Result<std::string> ContainerMetadata::to_json() const {
  json robot = nullptr;
  if (!robot_json.empty()) {
    robot = json::parse(robot_json, nullptr, /*allow_exceptions=*/false);
    if (robot.is_discarded()) return Status::invalid_argument("the robot description is not valid JSON");
    if (!robot.is_object()) return Status::invalid_argument("the robot description is not a JSON object");
  }
  json sections_json = json::object();
  for (Section s : kSections) {
    const SectionLayout& l = section(s);
    json params = l.params.empty() ? json::object() : json::parse(l.params, nullptr, /*allow_exceptions=*/false);
    if (!params.is_object()) {
      return Status::invalid_argument(std::string("the ") + section_name(s) +
                                      " section's params are not a JSON object");
    }
    sections_json[section_name(s)] = {
        {"codec", l.codec}, {"codec_id", l.codec_id}, {"block_edge", l.block_edge}, {"params", std::move(params)}};
  }
  const json j = {{"format_version", kFormatVersion},
                  {"tool_version", tool_version},
                  {"grid", {{"axes", detail::axes_to_json(grid)}}},
                  {"field", {{"name", info.name}, {"unit", info.unit}, {"forbidden_fraction", forbidden_fraction}}},
                  {"sections", sections_json},
                  {"robot", robot}};
  return j.dump(1, ' ', /*ensure_ascii=*/false, json::error_handler_t::replace);
}

Result<ContainerMetadata> ContainerMetadata::from_json(std::string_view text) {
  using namespace detail;
  const json j = json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) return Status::corruption("metadata is not a JSON object");
  ContainerMetadata m;
  JsonFields top = JsonFields::metadata(j, "");
  CSPZ_ASSIGN_OR_RETURN(const int64_t version, top.int64("format_version"));
  if (version != kFormatVersion) {
    return Status::corruption("metadata says format version " + std::to_string(version) + ", the header " +
                              std::to_string(kFormatVersion));
  }
  CSPZ_ASSIGN_OR_RETURN(m.tool_version, top.string("tool_version"));

  CSPZ_ASSIGN_OR_RETURN(const json* grid, top.object("grid"));
  CSPZ_ASSIGN_OR_RETURN(std::vector<Axis> grid_axes, JsonFields::metadata(*grid, "grid").axes("axes"));
  auto g = Grid::make(std::move(grid_axes));
  if (!g.is_ok()) return Status::corruption("metadata grid: " + g.status().message());
  m.grid = std::move(g).value();

  CSPZ_ASSIGN_OR_RETURN(const json* field, top.object("field"));
  JsonFields field_fields = JsonFields::metadata(*field, "field");
  CSPZ_ASSIGN_OR_RETURN(m.info.name, field_fields.string("name"));
  CSPZ_ASSIGN_OR_RETURN(m.info.unit, field_fields.string("unit"));
  CSPZ_ASSIGN_OR_RETURN(m.forbidden_fraction, field_fields.number("forbidden_fraction"));
  if (!(m.forbidden_fraction >= 0.0 && m.forbidden_fraction <= 1.0)) {
    return Status::corruption("metadata field.forbidden_fraction lies outside [0, 1]");
  }

  CSPZ_ASSIGN_OR_RETURN(const json* sections, top.object("sections"));
  for (Section s : kSections) {
    CSPZ_ASSIGN_OR_RETURN(const json* sec, JsonFields::metadata(*sections, "sections").object(section_name(s)));
    const std::string path = std::string("sections.") + section_name(s);
    JsonFields section_fields = JsonFields::metadata(*sec, path);
    SectionLayout& l = m.section(s);
    CSPZ_ASSIGN_OR_RETURN(l.codec, section_fields.string("codec"));
    CSPZ_ASSIGN_OR_RETURN(const int64_t id, section_fields.int64("codec_id"));
    if (id <= 0 || id > UINT32_MAX) return Status::corruption("metadata " + path + ".codec_id is out of range");
    l.codec_id = static_cast<uint32_t>(id);
    CSPZ_ASSIGN_OR_RETURN(l.block_edge, section_fields.int64_array("block_edge", kMaxRank));
    if (l.block_edge.size() != static_cast<size_t>(m.grid.rank())) {
      return Status::corruption("metadata " + path + ".block_edge has " + std::to_string(l.block_edge.size()) +
                                " entries for rank " + std::to_string(m.grid.rank()));
    }
    auto t = m.tiling(s);
    if (!t.is_ok()) return Status::corruption("metadata " + path + ": " + t.status().message());
    CSPZ_ASSIGN_OR_RETURN(const json* params, section_fields.object("params"));
    l.params = params->dump();
  }

  CSPZ_ASSIGN_OR_RETURN(const json* robot, top.member("robot"));
  if (!robot->is_null() && !robot->is_object()) return Status::corruption("metadata robot is not an object or null");
  if (!robot->is_null()) m.robot_json = robot->dump();
  return m;
}

std::string axes_json(const Grid& grid) { return detail::axes_to_json(grid).dump(); }

Result<BlockTiling> ContainerMetadata::tiling(Section s) const {
  return BlockTiling::make(grid, section(s).block_edge);
}

}  // namespace cspz
