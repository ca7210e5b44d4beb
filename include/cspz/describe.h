// What a .cspz file holds, as `cspz info --json` prints it and the Python module's Map.info()
// returns it: the grid, the field's name and unit, each section's codec, tiling and bytes, the
// ratio against the field as float32, and the forbidden fraction.
#pragma once

#include <string>
#include <vector>

#include "cspz/container.h"

namespace cspz {

// The tt field's bond ranks (the field section's parameters, checked against the payload when
// it is decoded); empty for other codecs.
std::vector<int> field_tt_ranks(const ContainerMetadata& metadata);

// One JSON object's text: format_version, tool_version, rank, axes, voxels, field_name,
// field_unit, total_bytes, ratio_f32 (the file against 4 bytes a voxel), forbidden_fraction,
// then <section>_codec, _codec_id, _block_edge, _blocks, _bytes for the field and the mask,
// field_ranks for a tt field, robot_model ("inchworm", "urdf") and scene (the robot JSON's scene
// object, doc/scene.md), both null when the file carries no robot.
std::string describe_json(const ContainerReader& reader);

}  // namespace cspz
