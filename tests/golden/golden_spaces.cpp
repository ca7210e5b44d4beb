#include "golden_spaces.h"

#include "../container/container_patch.h"
#include "cspz/container.h"
#include "cspz/raw_pack.h"

namespace cspz::golden {

SampledSpace golden_space(int rank) {
  static const int64_t samples3[] = {5, 4, 6};
  static const int64_t samples6[] = {3, 2, 3, 2, 2, 3};
  SampledSpace s;
  std::vector<Axis> axes;
  for (int a = 0; a < rank; ++a) {
    const int64_t n = rank == 3 ? samples3[a] : samples6[a];
    axes.push_back({-90.0 + 10.0 * a, -90.0 + 10.0 * a + 30.0 * static_cast<double>(n - 1), n});
  }
  s.grid = Grid::make(axes).value();
  s.info = {"tau1", "N m"};
  if (rank == 6) s.robot_json = R"({"name":"golden","links":6})";
  for (int64_t i = 0; i < s.grid.size(); ++i) {
    const Coord c = s.grid.voxel_of(i);
    int64_t weighted = 0, key = 0;
    for (int a = 0; a < rank; ++a) {
      weighted += (a + 1) * c[a];
      key += (a + 2) * c[a];
    }
    s.field.push_back(0.25f * static_cast<float>(weighted) - 1.5f);
    s.forbidden.push_back(key % 4 == 0 ? 1 : 0);
  }
  return s;
}

std::vector<uint8_t> golden_container(int rank) {
  const SampledSpace s = golden_space(rank);
  std::vector<uint8_t> bytes;
  auto writer = ContainerWriter::create(std::make_unique<MemoryAppendFile>(&bytes)).value();
  const std::vector<int64_t> field_edge(static_cast<size_t>(rank), rank == 3 ? 4 : 2);
  const std::vector<int64_t> mask_edge(static_cast<size_t>(rank), rank == 3 ? 3 : 2);
  const RawPackInput in{s.grid, s.info, s.robot_json, field_edge, mask_edge, kToolVersion};
  const Status st = pack_raw(in, box_source_of(s), *writer);
  return st.is_ok() ? bytes : std::vector<uint8_t>();
}

std::vector<BadFile> bad_files() {
  using namespace testing;
  const std::vector<uint8_t> good = golden_container(3);
  std::vector<BadFile> out;
  out.push_back({"empty", "empty file", {}});
  auto b = good;
  b[0] = 'X';
  out.push_back({"wrong_magic", "wrong magic", b});
  b = good;
  set_le32(b, 8, 2);
  reseal(b);
  out.push_back({"future_version", "newer cspz", b});
  b = good;
  set_le32(b, 12, 1u << 31);
  reseal(b);
  out.push_back({"reserved_bit", "reserved flag bits", b});
  b = good;
  set_le64(b, b.size() - 64 + 16, b.size() + 4096);
  reseal(b);
  out.push_back({"index_past_end", "does not end at the footer", b});
  b = good;
  set_le64(b, b.size() - 64 + 8, UINT64_MAX);
  reseal(b);
  out.push_back({"metadata_size_overflow", "metadata", b});
  out.push_back({"block_2pow40", "field block 0 at byte 32", with_entry(good, 0, 32, uint64_t{1} << 40)});
  out.push_back(
      {"entries_overlap", "field block 1", with_entry(good, 1, 40, le64(good, index_offset(good) + 48 + 24))});
  out.push_back({"truncated", "no footer", std::vector<uint8_t>(good.begin(), good.end() - 1)});
  b = good;
  b[40] ^= 1;  // inside field block 0, whose checksum the index holds
  out.push_back({"block_checksum", "field block 0 at byte 32: checksum mismatch", b});
  return out;
}

}  // namespace cspz::golden
