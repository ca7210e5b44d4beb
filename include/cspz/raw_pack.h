// Packing a space into a container with the raw codecs, reading it box by box so that spaces
// larger than memory stream through. The `cspz pack` command and the tests use it.
#pragma once

#include <functional>
#include <span>
#include <string>

#include "cspz/container.h"
#include "cspz/field.h"

namespace cspz {

// Fills field and forbidden (dense, C order over the box) with the voxels of a box.
using BoxSource = std::function<Status(const IndexBox& box, std::span<float> field, std::span<uint8_t> forbidden)>;

struct RawPackInput {
  Grid grid;
  FieldInfo info;
  std::string robot_json;
  std::vector<int64_t> field_edge;  // one per axis
  std::vector<int64_t> mask_edge;   // one per axis
  std::string tool_version;         // empty: this build's (golden files pin it)
};

// Appends every block of both sections (interleaved when the tilings agree) and commits.
// REQUIRES: the source gives mask values 0 or 1.
Status pack_raw(const RawPackInput& input, const BoxSource& source, ContainerWriter& writer);

// A BoxSource over a space in memory. REQUIRES: space outlives the source.
BoxSource box_source_of(const SampledSpace& space);

}  // namespace cspz
