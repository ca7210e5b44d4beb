// Small spaces for the reader's tests, packed into .cspz bytes in memory.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "cspz/container.h"
#include "cspz/field.h"
#include "cspz/file.h"
#include "cspz/raw_pack.h"

namespace cspz::test {

// A space over `axes` whose field has no pattern a block-mixing bug could preserve (distinct,
// irregular floats) and whose mask forbids about a third of the voxels, by a hash.
inline SampledSpace irregular_space(std::vector<Axis> axes) {
  SampledSpace s;
  s.grid = Grid::make(std::move(axes)).value();
  s.field.resize(static_cast<size_t>(s.grid.size()));
  s.forbidden.resize(static_cast<size_t>(s.grid.size()));
  for (int64_t i = 0; i < s.grid.size(); ++i) {
    s.field[static_cast<size_t>(i)] =
        static_cast<float>(std::sin(0.37 * static_cast<double>(i)) * 3.0 + 0.001 * static_cast<double>(i));
    const uint64_t h = (static_cast<uint64_t>(i) + 1) * 0x9E3779B97F4A7C15ull;
    s.forbidden[static_cast<size_t>(i)] = (h >> 60) < 5 ? 1 : 0;
  }
  return s;
}

// The space written with the raw codecs and the given block edges.
inline std::vector<uint8_t> pack(const SampledSpace& s, std::vector<int64_t> field_edge,
                                 std::vector<int64_t> mask_edge) {
  std::vector<uint8_t> bytes;
  auto w = ContainerWriter::create(std::make_unique<MemoryAppendFile>(&bytes)).value();
  RawPackInput in;
  in.grid = s.grid;
  in.info = s.info;
  in.robot_json = s.robot_json;
  in.field_edge = std::move(field_edge);
  in.mask_edge = std::move(mask_edge);
  const Status st = pack_raw(in, box_source_of(s), *w);
  if (!st.is_ok()) return {};
  return bytes;
}

}  // namespace cspz::test
