// The reader over a file written by `cspz compress` (the DCT field codec and a mask codec):
// every voxel equals the full decompress of the same file bit for bit, and regions equal its
// slices.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <random>

#include "container/box_decoder.h"
#include "cspz/raw_io.h"
#include "cspz/reader.h"
#include "test_space.h"

namespace cspz {
namespace {

TEST(ReaderOnDct, EveryVoxelAndRegionEqualsTheFullDecompress) {
  SampledSpace s = test::irregular_space({{-90, 90, 9}, {-60, 60, 7}, {0, 45, 6}, {-30, 30, 5}});
  // A smooth field, as a DCT codec expects (the irregular one would store nearly raw blocks).
  for (int64_t i = 0; i < s.grid.size(); ++i) {
    const Coord c = s.grid.voxel_of(i);
    s.field[static_cast<size_t>(i)] = static_cast<float>(std::sin(0.3 * c[0]) * std::cos(0.2 * c[1]) + 0.05 * c[2] * c[3]);
  }
  const std::string dir = testing::TempDir();
  const std::string raw = dir + "/dct_reader.h5", packed = dir + "/dct_reader.cspz";
  ASSERT_TRUE(write_raw(raw, s).is_ok());
  const std::string cmd = std::string(CSPZ_TOOL) + " compress " + raw + " -o " + packed + " --max-error 1e-3 --block 3 --threads 1 >/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;

  auto container = ContainerReader::open(packed).value();
  ASSERT_NE(container->codec_id(Section::kField), 1u) << "expected the DCT codec, not raw";
  const SampledSpace full = detail::decode_space(*container).value();
  for (size_t budget : {size_t{0}, size_t{1} << 20}) {
    auto r = Reader::open(packed, {.cache_bytes = budget}).value();
    for (int64_t i = 0; i < full.grid.size(); ++i) {
      const Coord v = full.grid.voxel_of(i);
      float value;
      bool free;
      ASSERT_TRUE(r->value_at(v, &value).is_ok());
      ASSERT_EQ(0, std::memcmp(&value, &full.field[static_cast<size_t>(i)], sizeof value)) << "voxel " << i;
      ASSERT_TRUE(r->is_free_at(v, &free).is_ok());
      ASSERT_EQ(free, full.forbidden[static_cast<size_t>(i)] == 0) << "voxel " << i;
    }
    std::mt19937_64 rng(21);
    Region region;
    for (int k = 0; k < 100; ++k) {
      IndexBox box;
      for (int a = 0; a < 4; ++a) {
        const auto n = static_cast<uint64_t>(full.grid.shape()[a]);
        const int64_t x = static_cast<int64_t>(rng() % n), y = static_cast<int64_t>(rng() % n);
        box.lo[a] = std::min(x, y);
        box.hi[a] = k % 4 == 0 ? box.lo[a] + 1 : std::max(x, y) + 1;
      }
      ASSERT_TRUE(r->region(box, &region).is_ok());
      std::vector<float> want(static_cast<size_t>(box.voxels(4)));
      std::vector<uint8_t> want_mask(want.size());
      copy_box_out(full.grid, box, full.field.data(), want.data());
      copy_box_out(full.grid, box, full.forbidden.data(), want_mask.data());
      ASSERT_EQ(0, std::memcmp(region.field.data(), want.data(), want.size() * sizeof(float)));
      ASSERT_EQ(region.forbidden, want_mask);
    }
  }
}

}  // namespace
}  // namespace cspz
