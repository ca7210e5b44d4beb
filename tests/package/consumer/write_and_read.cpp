// Writes the closed form of field.h to a map with the block DCT codec and the lossless mask,
// reads every voxel back through cspz::Reader and checks it. Usage: write_and_read OUT.cspz
#include <cmath>
#include <cstdio>

#include "cspz/map_file.h"
#include "cspz/reader.h"
#include "field.h"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  cspz::SampledSpace space;
  std::vector<cspz::Axis> axes;
  for (int k = 0; k < 3; ++k) axes.push_back({kMin[k], kMax[k], kSamples[k]});
  space.grid = cspz::Grid::make(axes).value();
  for (int i = 0; i < kSamples[0]; ++i)
    for (int j = 0; j < kSamples[1]; ++j)
      for (int k = 0; k < kSamples[2]; ++k) {  // C order: the last axis fastest
        const double deg[3] = {consumer_angle(0, i), consumer_angle(1, j), consumer_angle(2, k)};
        space.field.push_back(static_cast<float>(consumer_field(deg)));
        space.forbidden.push_back(consumer_forbidden(deg) ? 1 : 0);
      }
  cspz::CompressOptions field;
  field.rate = {cspz::RateMode::kMaxAbsError, kMaxError};
  auto writer = cspz::ContainerWriter::create(argv[1]);
  if (!writer) return std::fprintf(stderr, "%s\n", writer.status().message().c_str()), 1;
  const auto summary = cspz::write_map(space, field, cspz::MaskOptions{}, **writer);
  if (!summary) return std::fprintf(stderr, "%s\n", summary.status().message().c_str()), 1;

  const auto reader = cspz::Reader::open(argv[1]);
  if (!reader) return std::fprintf(stderr, "%s\n", reader.status().message().c_str()), 1;
  int bad = 0;
  for (int64_t v = 0; v < space.grid.size(); ++v) {
    const cspz::Coord c = space.grid.voxel_of(v);
    const double deg[3] = {consumer_angle(0, static_cast<int>(c[0])), consumer_angle(1, static_cast<int>(c[1])),
                           consumer_angle(2, static_cast<int>(c[2]))};
    float value = 0;
    bool free = false;
    if (!(*reader)->value(deg, cspz::Interpolation::kNearest, &value).is_ok() ||
        !(*reader)->is_free(deg, &free).is_ok())
      return 1;
    if (free == consumer_forbidden(deg)) ++bad;
    if (free && std::fabs(value - consumer_field(deg)) > kMaxError * 1.0001) ++bad;
  }
  std::printf("write_and_read: %lld voxels, %d wrong\n", static_cast<long long>(space.grid.size()), bad);
  return bad == 0 ? 0 : 1;
}
