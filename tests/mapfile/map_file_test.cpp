// Whole map files, read back through the region reader: from a space in memory (lossless mask)
// and from the inchworm sampled as a stream (analytic mask), each against the space sampled in
// memory by the sampler library, an independent path.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "../robot/default_inchworm.h"
#include "cspz/file.h"
#include "cspz/map_file.h"
#include "cspz/reader.h"
#include "cspz/sampler.h"

namespace cspz {
namespace {

struct Decoded {
  std::vector<float> field;
  std::vector<uint8_t> forbidden;
};

Decoded read_whole(const std::vector<uint8_t>& file) {
  auto reader = Reader::open_memory(file).value();
  Decoded d;
  d.field.resize(static_cast<size_t>(reader->grid().size()));
  d.forbidden.resize(d.field.size());
  EXPECT_TRUE(reader->read_box(reader->grid().whole(), d.field, d.forbidden).is_ok());
  return d;
}

// max |a - b| over free voxels / max |b| over free voxels.
double normalised_max_error(const SampledSpace& truth, const std::vector<float>& decoded) {
  double err = 0.0, norm = 0.0;
  for (size_t i = 0; i < decoded.size(); ++i) {
    if (truth.forbidden[i]) continue;
    err = std::max(err, std::abs(static_cast<double>(decoded[i]) - truth.field[i]));
    norm = std::max(norm, std::abs(static_cast<double>(truth.field[i])));
  }
  return err / norm;
}

int64_t count_forbidden(const std::vector<uint8_t>& mask) {
  int64_t n = 0;
  for (const uint8_t f : mask) n += f;
  return n;
}

TEST(MapFile, FromMemoryRestoresTheMaskExactlyAndTheFieldWithinTheBound) {
  const auto model = testing::default_inchworm(4);
  const Grid grid = Grid::make(model->default_axes(9)).value();
  const SampledSpace space = sample_in_memory(*model, grid, {}).value();
  std::vector<uint8_t> file;
  auto writer = ContainerWriter::create(std::make_unique<MemoryAppendFile>(&file)).value();
  CompressOptions o;
  o.rate = {RateMode::kMaxError, 1e-3};
  o.block_edge = {4};
  const MapSummary s = write_map(space, o, MaskOptions{}, *writer).value();
  EXPECT_EQ(s.mask_codec, "mask-lossless");
  EXPECT_EQ(s.forbidden_voxels, count_forbidden(space.forbidden));
  EXPECT_GT(s.mask_bytes, 0);

  const Decoded d = read_whole(file);
  EXPECT_EQ(d.forbidden, space.forbidden);
  EXPECT_LE(normalised_max_error(space, d.field), 1e-3);
  const auto reader = Reader::open_memory(file).value();
  EXPECT_EQ(reader->grid(), grid);
  EXPECT_EQ(reader->metadata().section(Section::kField).codec, "dct");
  EXPECT_EQ(reader->metadata().section(Section::kField).block_edge, (std::vector<int64_t>{4, 4, 4, 4}));
  EXPECT_DOUBLE_EQ(reader->metadata().forbidden_fraction, space.forbidden_fraction());
}

TEST(MapFile, SampledAsAStreamEqualsTheSpaceSampledInMemory) {
  const auto model = testing::default_inchworm(3);
  const Grid grid = Grid::make(model->default_axes(11)).value();
  const SampledSpace space = sample_in_memory(*model, grid, {}).value();
  std::vector<uint8_t> file;
  auto writer = ContainerWriter::create(std::make_unique<MemoryAppendFile>(&file)).value();
  CompressOptions o;
  o.rate = {RateMode::kMaxError, 1e-3};
  o.block_edge = {5};
  o.fill.reset();  // the sampled field is defined at forbidden voxels
  SampleOptions so;
  so.threads = 2;
  const MapSummary s = write_sampled_map(*model, grid, so, o, *writer).value();
  EXPECT_EQ(s.mask_codec, "mask-analytic");
  EXPECT_EQ(s.mask_bytes, 0);
  EXPECT_EQ(s.forbidden_voxels, count_forbidden(space.forbidden));

  const Decoded d = read_whole(file);
  EXPECT_EQ(d.forbidden, space.forbidden);  // the reader reran the collision checks
  EXPECT_LE(normalised_max_error(space, d.field), 1e-3);
  const auto reader = Reader::open_memory(file).value();
  EXPECT_DOUBLE_EQ(reader->metadata().forbidden_fraction, space.forbidden_fraction());
  EXPECT_EQ(reader->metadata().info.name, "tau1");
}

TEST(MapFile, TargetBytesCannotStream) {
  const auto model = testing::default_inchworm(3);
  const Grid grid = Grid::make(model->default_axes(5)).value();
  std::vector<uint8_t> file;
  auto writer = ContainerWriter::create(std::make_unique<MemoryAppendFile>(&file)).value();
  CompressOptions o;
  o.rate = {RateMode::kTargetBytes, 1000};
  const auto r = write_sampled_map(*model, grid, {}, o, *writer);
  EXPECT_FALSE(r.is_ok());
}

}  // namespace
}  // namespace cspz
