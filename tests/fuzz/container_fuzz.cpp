// Fuzz target: a whole .cspz file, read as a planner and the tool read it (open from memory,
// info, verify, queries, a region read, a whole decode). Besides not crashing, the read paths
// must agree: every voxel of a region read equals the single-voxel queries' answer and, when
// the whole space decodes, the whole decode's.
#include <cstdint>
#include <cstring>
#include <span>

#include "cspz/box_decoder.h"
#include "cspz/reader.h"
#include "cspz/robot.h"
#include "fuzz_check.h"

namespace {

// A whole decode of the fuzzer's files stays this small (the format allows 2^32 voxels).
constexpr int64_t kMaxDecodedVoxels = int64_t{1} << 16;

bool same_float(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The box of at most 3 voxels per axis at the grid's centre.
cspz::IndexBox centre_box(const cspz::Grid& grid) {
  cspz::IndexBox box;
  for (int a = 0; a < grid.rank(); ++a) {
    box.lo[a] = grid.shape()[a] / 2;
    box.hi[a] = std::min(grid.shape()[a], box.lo[a] + 3);
  }
  return box;
}

void query(const cspz::Reader& reader) {
  const cspz::Grid& grid = reader.grid();
  std::vector<double> deg(static_cast<size_t>(grid.rank()));
  for (int a = 0; a < grid.rank(); ++a)
    deg[static_cast<size_t>(a)] = 0.3 * grid.axis(a).min_deg + 0.7 * grid.axis(a).max_deg;
  float value = 0;
  bool free = false;
  (void)reader.value(deg, cspz::Interpolation::kLinear, &value);
  (void)reader.value(deg, cspz::Interpolation::kNearest, &value);
  (void)reader.is_free(deg, &free);
  cspz::Region region;
  (void)reader.neighbourhood(deg, 1, &region);
}

// The region read of `box` against single-voxel queries and, when given, the whole decode.
void check_region(const cspz::Reader& reader, const cspz::IndexBox& box, const cspz::SampledSpace* whole) {
  const cspz::Grid& grid = reader.grid();
  cspz::Region region;
  if (!reader.region(box, &region)) return;
  int64_t i = 0;
  cspz::Coord v = box.lo;
  for (;; ++i) {
    float value = 0;
    bool free = false;
    CSPZ_FUZZ_CHECK(reader.value_at(v, &value) && same_float(value, region.field[static_cast<size_t>(i)]));
    CSPZ_FUZZ_CHECK(reader.is_free_at(v, &free) && free == (region.forbidden[static_cast<size_t>(i)] == 0));
    if (whole != nullptr) {
      const auto flat = static_cast<size_t>(grid.flat_index(v));
      CSPZ_FUZZ_CHECK(same_float(whole->field[flat], value) && (whole->forbidden[flat] == 0) == free);
    }
    int a = grid.rank() - 1;
    while (a >= 0 && ++v[a] == box.hi[a]) v[a] = box.lo[a], --a;
    if (a < 0) break;
  }
  CSPZ_FUZZ_CHECK(i + 1 == box.voxels(grid.rank()));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // So that files whose mask is analytic (the robot model's) read.
  static const bool robots = (cspz::install_robot_models(), true);
  (void)robots;
  cspz::ReaderOptions options;
  options.cache_bytes = size_t{1} << 20;
  options.decode_scratches = 1;
  options.sparse_evaluation = false;  // so that every answer is the decode's, bit for bit
  auto opened = cspz::Reader::open_memory(std::span(data, size), options);
  if (!opened) return 0;
  const cspz::Reader& reader = **opened;
  CSPZ_FUZZ_CHECK(reader.metadata().to_json());
  const bool sound = static_cast<bool>(reader.container().verify());
  query(reader);
  cspz::Result<cspz::SampledSpace> whole = cspz::Status::unsupported("not decoded");
  if (reader.grid().size() <= kMaxDecodedVoxels) whole = cspz::decode_space(reader.container());
  CSPZ_FUZZ_CHECK(!whole || sound);
  check_region(reader, centre_box(reader.grid()), whole ? &*whole : nullptr);
  return 0;
}
