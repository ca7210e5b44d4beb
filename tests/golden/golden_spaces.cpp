#include "golden_spaces.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <xxhash.h>

#include "../container/container_patch.h"
#include "../reader/dct_test_file.h"
#include "../robot/default_inchworm.h"
#include "cspz/container.h"
#include "cspz/raw_pack.h"
#include "cspz/sampler.h"
#include "mask/coded_mask_scheme.h"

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

namespace {

// sin-sum field over `grid`, forbidden inside the ball of radii 0.3 of each axis' span about the
// grid's centre.
SampledSpace smooth_ball(const Grid& grid) {
  SampledSpace s;
  s.grid = grid;
  s.info = {"tau1", "N m"};
  for (int64_t i = 0; i < grid.size(); ++i) {
    const Coord c = grid.voxel_of(i);
    double v = 0.0, r2 = 0.0;
    for (int a = 0; a < grid.rank(); ++a) {
      const double x = static_cast<double>(c[a]) / static_cast<double>(grid.axis(a).samples - 1);
      v += std::sin(1.7 * x + 0.4 * a) * (1.0 + 0.25 * a);
      r2 += (x - 0.5) * (x - 0.5) / (0.3 * 0.3);
    }
    s.field.push_back(static_cast<float>(v));
    s.forbidden.push_back(r2 < 1.0 ? 1 : 0);
  }
  return s;
}

double max_abs_free(const SampledSpace& s) {
  double m = 0.0;
  for (size_t i = 0; i < s.field.size(); ++i) {
    if (s.forbidden[i] == 0) m = std::max(m, std::abs(static_cast<double>(s.field[i])));
  }
  return m;
}

CompressOptions field_options(FieldCodec codec, std::vector<int64_t> edge, RateControl rate) {
  CompressOptions o;
  o.codec = codec;
  o.block_edge = std::move(edge);
  o.rate = rate;
  o.threads = 1;
  o.fill = std::nullopt;
  return o;
}

CodedGolden coded(std::string name, std::string field_codec, int field_version, std::string mask_codec,
                  int mask_version, const SampledSpace& s, const CompressOptions& o, const Result<EncodedMask>& mask) {
  CodedGolden g{std::move(name),
                std::move(field_codec),
                field_version,
                std::move(mask_codec),
                mask_version,
                false,
                false,
                0.0,
                o.rate.mode == RateMode::kRmse,
                s,
                {}};
  g.bound = o.rate.mode == RateMode::kMaxAbsError ? o.rate.value : o.rate.value * max_abs_free(s);
  g.mask_exact = g.mask_codec == "mask-lossless" || g.mask_codec == "mask-analytic";
  g.conservative = g.mask_exact || g.mask_codec == "mask-conservative";
  if (mask) g.bytes = test::pack_space(s, o, *mask, kToolVersion);
  return g;
}

}  // namespace

SampledSpace coded_space() {
  return smooth_ball(Grid::make({{-90, 90, 8}, {-60, 60, 7}, {0, 50, 6}, {-40, 40, 9}}).value());
}

std::vector<CodedGolden> coded_goldens() {
  const SampledSpace s = coded_space();
  std::vector<CodedGolden> out;
  const RateControl max_error{RateMode::kMaxError, 1e-3};
  {
    // Version 6: tiles over cells, the metadata counting the mixed cells.
    MaskOptions mo;
    mo.tile_edge = {4};
    mo.block_edge = {8};
    out.push_back(coded("dct2-lossless6", "dct", 2, "mask-lossless", 6, s,
                        field_options(FieldCodec::kDct, {3}, max_error), encode_mask(s, mo)));
  }
  {
    // Version 5 of the lossless scheme: as version 6 without the counts, read and no longer
    // written.
    out.push_back(coded("dct2-lossless5", "dct", 2, "mask-lossless", 5, s,
                        field_options(FieldCodec::kDct, {3}, max_error), Status::unsupported("not written")));
    out.back().written = false;
  }
  {
    // Version 4 of the lossless scheme: tiles without cells, read and no longer written.
    out.push_back(coded("dct2-lossless4", "dct", 2, "mask-lossless", 4, s,
                        field_options(FieldCodec::kDct, {3}, max_error), Status::unsupported("not written")));
    out.back().written = false;
  }
  {
    MaskOptions mo;
    mo.scheme = MaskScheme::kConservative;
    mo.max_free_loss = 0.2;
    const RateControl abs{RateMode::kMaxAbsError, 2e-3};
    out.push_back(coded("tt2-conservative3", "tt", 2, "mask-conservative", 3, s,
                        field_options(FieldCodec::kTt, {}, abs), encode_mask(s, mo)));
  }
  {
    // Version 3 of the lossless scheme: blocks coded whole, no longer written by encode_mask.
    MaskOptions mo;
    const BlockTiling tiling = BlockTiling::make(s.grid, std::vector<int64_t>{4}).value();
    out.push_back(coded("dct2-lossless3", "dct", 2, "mask-lossless", 3, s,
                        field_options(FieldCodec::kDct, {}, {RateMode::kRmse, 1e-3}),
                        detail::encode_coded_mask(s, tiling, mo)));
  }
  {
    MaskOptions mo;
    mo.scheme = MaskScheme::kHull;
    out.push_back(coded("dct2-hull1", "dct", 2, "mask-hull", 1, s, field_options(FieldCodec::kDct, {4}, max_error),
                        encode_mask(s, mo)));
  }
  {
    // The analytic mask: the 4-link inchworm's own grid and model; the section holds no blocks.
    // Its forbidden voxels are the sampler's, which the analytic answers must equal.
    const auto model = testing::default_inchworm(4);
    const Grid grid = Grid::make(model->default_axes(5)).value();
    SampledSpace a = smooth_ball(grid);
    a.forbidden = sample_in_memory(*model, grid, {}).value().forbidden;
    a.robot_json = model->to_json();
    MaskOptions mo;
    mo.scheme = MaskScheme::kAnalytic;
    out.push_back(coded("dct2-analytic1", "dct", 2, "mask-analytic", 1, a,
                        field_options(FieldCodec::kDct, {}, max_error), encode_mask(a, mo)));
  }
  return out;
}

namespace {
std::string hex64(uint64_t v) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(v));
  return text;
}
}  // namespace

std::string field_checksum(const SampledSpace& s) {
  return hex64(XXH64(s.field.data(), s.field.size() * sizeof(float), 0));
}
std::string mask_checksum(const SampledSpace& s) { return hex64(XXH64(s.forbidden.data(), s.forbidden.size(), 0)); }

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
