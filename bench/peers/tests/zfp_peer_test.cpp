// The zfp peer's tolerance search, checked by running libzfp directly at the tolerances it
// reports: the kept tolerance meets the bound with the bytes and error reported, and twice that
// tolerance (the next step of the upward search) does not.
#include "peers/zfp_peer.h"

#include <gtest/gtest.h>
#include <zfp.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace cspz::peers {
namespace {

// A smooth field (|f| <= 1.5) on a 3-axis grid with a forbidden corner holding larger values
// (5 to 8), which must count neither in the error nor in its normalisation.
SampledSpace smooth_space() {
  SampledSpace s;
  s.grid = Grid::make(std::vector<Axis>(3, Axis{-90, 90, 24})).value();
  const auto n = static_cast<size_t>(s.grid.size());
  s.field.resize(n);
  s.forbidden.resize(n);
  for (int64_t i = 0; i < s.grid.size(); ++i) {
    const Coord c = s.grid.voxel_of(i);
    const bool corner = c[0] < 6 && c[1] < 6;
    s.forbidden[static_cast<size_t>(i)] = corner ? 1 : 0;
    s.field[static_cast<size_t>(i)] =
        corner ? 5.0f + 0.5f * static_cast<float>(i % 7)
               : static_cast<float>(std::sin(0.2 * c[0]) * std::cos(0.15 * c[1]) + 0.01 * c[2]);
  }
  return s;
}

struct DirectRun {
  size_t bytes = 0;
  double max_error = 0;  // normalised, free voxels only
};

DirectRun zfp_direct(const SampledSpace& s, double tolerance) {
  std::vector<float> in = s.field, out(in.size());
  const auto e = static_cast<size_t>(s.grid.axis(0).samples);
  zfp_field* fin = zfp_field_3d(in.data(), zfp_type_float, e, e, e);
  zfp_field* fout = zfp_field_3d(out.data(), zfp_type_float, e, e, e);
  zfp_stream* zs = zfp_stream_open(nullptr);
  zfp_stream_set_accuracy(zs, tolerance);
  std::vector<unsigned char> buf(zfp_stream_maximum_size(zs, fin));
  bitstream* bs = stream_open(buf.data(), buf.size());
  zfp_stream_set_bit_stream(zs, bs);
  zfp_stream_rewind(zs);
  DirectRun r;
  r.bytes = zfp_compress(zs, fin);
  zfp_stream_rewind(zs);
  EXPECT_NE(zfp_decompress(zs, fout), 0u);
  stream_close(bs);
  zfp_stream_close(zs);
  zfp_field_free(fin);
  zfp_field_free(fout);
  double worst = 0, norm = 0;
  for (size_t i = 0; i < in.size(); ++i) {
    if (s.forbidden[i]) continue;
    worst = std::max(worst, std::abs(static_cast<double>(out[i]) - s.field[i]));
    norm = std::max(norm, std::abs(static_cast<double>(s.field[i])));
  }
  r.max_error = worst / norm;
  return r;
}

TEST(ZfpPeer, KeepsTheLargestToleranceOfItsSearchThatMeetsTheBound) {
  const SampledSpace s = smooth_space();
  ASSERT_TRUE(s.validate().is_ok());
  for (double bound : {1e-2, 1e-3, 1e-4}) {
    SCOPED_TRACE(bound);
    const auto z = zfp_to_max_error(s, bound);
    ASSERT_TRUE(z.is_ok()) << z.status().to_string();
    const DirectRun at = zfp_direct(s, z->tolerance);
    EXPECT_EQ(static_cast<size_t>(z->bytes), at.bytes);
    EXPECT_DOUBLE_EQ(z->max_error, at.max_error);
    EXPECT_LE(at.max_error, bound);
    EXPECT_GT(z->tries, 1);
    if (z->tolerance >= bound * s.max_abs_free()) {  // the search went up: its next step failed
      EXPECT_GT(zfp_direct(s, 2 * z->tolerance).max_error, bound);
    }
    EXPECT_GT(z->compress_seconds, 0.0);
    EXPECT_GT(z->decompress_seconds, 0.0);
  }
}

TEST(ZfpPeer, DecompressRunsChangeOnlyTheTiming) {
  const SampledSpace s = smooth_space();
  const auto one = zfp_to_max_error(s, 1e-3);
  const auto three = zfp_to_max_error(s, 1e-3, 3);
  ASSERT_TRUE(one.is_ok() && three.is_ok());
  EXPECT_EQ(one->bytes, three->bytes);
  EXPECT_EQ(one->tolerance, three->tolerance);
  EXPECT_EQ(one->tries, three->tries);
  EXPECT_EQ(zfp_to_max_error(s, 1e-3, 0).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(zfp_to_max_error(s, 0.0).status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace cspz::peers
