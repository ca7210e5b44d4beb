// The lossless scheme's tiled layout over cells (codec version 5): every tile decodes alone, from
// its chunk's directory and cells, to exactly the true mask; a voxel of a uniform cell is known
// without a decode; bad chunks and metadata are rejected.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <random>

#include "cspz/mask.h"
#include "mask/mask_section_decoder.h"
#include "test_masks.h"

namespace cspz {
namespace {

MaskBlockClass class_of(const std::vector<uint8_t>& v) {
  const auto n = std::count(v.begin(), v.end(), uint8_t{1});
  return n == 0 ? MaskBlockClass::kAllFree
                : (n == static_cast<long>(v.size()) ? MaskBlockClass::kAllForbidden : MaskBlockClass::kMixed);
}

// What the metadata's "mixed" must say, counted here from the true mask by the definitions of
// doc/mask.md: the tiles holding a mixed cell, the mixed cells, and their mixed groups (a cell's
// positions over its full box in C order, 8 at a time, mixed when its voxels in the grid are of
// both values).
nlohmann::json brute_force_mixed(const SampledSpace& sp, const BlockTiling& tiles, const Coord& cell_edge) {
  const int rank = sp.grid.rank();
  const BlockTiling cells =
      BlockTiling::make(sp.grid, std::vector<int64_t>(cell_edge.begin(), cell_edge.begin() + rank)).value();
  int64_t positions = 1;
  for (int a = 0; a < rank; ++a) positions *= cell_edge[a];
  std::vector<bool> tile_mixed(static_cast<size_t>(tiles.block_count()), false);
  int64_t mixed_cells = 0, mixed_groups = 0;
  for (int64_t c = 0; c < cells.block_count(); ++c) {
    const IndexBox box = cells.block_box(c);
    std::vector<uint8_t> truth(static_cast<size_t>(box.voxels(rank)));
    copy_box_out(sp.grid, box, sp.forbidden.data(), truth.data());
    if (class_of(truth) != MaskBlockClass::kMixed) continue;
    ++mixed_cells;
    tile_mixed[static_cast<size_t>(tiles.block_of_voxel(box.lo))] = true;
    for (int64_t g = 0; g * 8 < positions; ++g) {
      bool free = false, forbidden = false;
      for (int64_t j = g * 8; j < std::min(positions, g * 8 + 8); ++j) {
        int64_t rest = j;
        Coord v{};
        bool inside = true;
        for (int a = rank - 1; a >= 0; --a) {
          v[a] = box.lo[a] + rest % cell_edge[a];
          rest /= cell_edge[a];
          inside = inside && v[a] < sp.grid.axis(a).samples;
        }
        if (!inside) continue;
        const bool f = sp.forbidden[static_cast<size_t>(sp.grid.flat_index(v))] != 0;
        free = free || !f;
        forbidden = forbidden || f;
      }
      mixed_groups += free && forbidden;
    }
  }
  return {{"tiles", std::count(tile_mixed.begin(), tile_mixed.end(), true)},
          {"cells", mixed_cells},
          {"groups", mixed_groups}};
}

// Binds a decoder to copies of the blocks (each its own buffer) and checks every tile, decoded
// alone in its own scratch, against the true mask over the tile's box.
void expect_every_tile_exact(const EncodedMask& enc, const SampledSpace& sp) {
  auto made = detail::MaskSectionDecoder::from_text(enc.metadata, enc.tiling, sp.grid, "");
  ASSERT_TRUE(made.is_ok()) << made.status().to_string();
  MaskTileAccess* tiles = (*made)->tile_access();
  ASSERT_NE(tiles, nullptr);
  const std::vector<std::vector<uint8_t>> copies = enc.blocks;
  std::vector<std::span<const uint8_t>> spans(copies.begin(), copies.end());
  ASSERT_TRUE(tiles->bind(spans, std::pmr::get_default_resource()).is_ok());
  const BlockTiling& t = tiles->tiles();
  // The tiles cover the grid and lie inside the blocks.
  int64_t covered = 0;
  for (int64_t i = 0; i < t.block_count(); ++i) {
    const IndexBox box = t.block_box(i);
    covered += box.voxels(sp.grid.rank());
    const IndexBox chunk = enc.tiling.block_box(enc.tiling.block_of_voxel(box.lo));
    for (int a = 0; a < sp.grid.rank(); ++a) ASSERT_TRUE(box.lo[a] >= chunk.lo[a] && box.hi[a] <= chunk.hi[a]);
  }
  EXPECT_EQ(covered, sp.grid.size());
  std::vector<uint8_t> scratch((*made)->scratch_bytes() + 64);
  const std::span<uint8_t> aligned(scratch.data() + (64 - reinterpret_cast<uintptr_t>(scratch.data()) % 64) % 64,
                                   (*made)->scratch_bytes());
  (*made)->prepare_scratch(aligned);
  // The cells, from the metadata's edges, classified here from the true mask.
  const nlohmann::json cell = nlohmann::json::parse(enc.metadata)["cell"];
  const int rank = sp.grid.rank();
  Coord cells_edge{};
  for (int a = 0; a < rank; ++a) cells_edge[a] = cell[static_cast<size_t>(a)].get<int64_t>();
  const BlockTiling cells =
      BlockTiling::make(sp.grid, std::vector<int64_t>(cells_edge.begin(), cells_edge.begin() + rank)).value();
  for (int64_t c = 0; c < cells.block_count(); ++c) {
    const IndexBox box = cells.block_box(c);
    std::vector<uint8_t> truth(static_cast<size_t>(box.voxels(rank)));
    copy_box_out(sp.grid, box, sp.forbidden.data(), truth.data());
    const MaskBlockClass want = class_of(truth);
    Coord v = box.lo;
    do {
      ASSERT_EQ(tiles->voxel_class(v), want) << "cell " << c;
    } while (next_coord(rank, box.lo, box.hi, v) >= 0);
  }
  for (int64_t i = 0; i < t.block_count(); ++i) {
    std::vector<uint8_t> want(static_cast<size_t>(t.block_voxels(i)));
    copy_box_out(sp.grid, t.block_box(i), sp.forbidden.data(), want.data());
    EXPECT_EQ(tiles->tile_class(i), class_of(want)) << "tile " << i;
    std::vector<uint8_t> got(want.size(), 7);
    const Status s = tiles->decode_tile_with(i, got, aligned);
    ASSERT_TRUE(s.is_ok()) << s.to_string();
    ASSERT_EQ(got, want) << "tile " << i;
  }
  // The metadata's counts of the mixed cells, and every tile's record: its mixed cells' voxels
  // answered from it, the records' lengths summing to what the counts give.
  const nlohmann::json mixed = brute_force_mixed(sp, t, cells_edge);
  ASSERT_EQ(nlohmann::json::parse(enc.metadata)["mixed"], mixed);
  ASSERT_EQ(tiles->records_bytes() > 0, mixed["cells"].get<int64_t>() > 0);
  size_t records = 0;
  std::vector<uint8_t> record(tiles->max_record_bytes());
  for (int64_t i = 0; i < t.block_count(); ++i) {
    const IndexBox box = t.block_box(i);
    std::vector<uint8_t> decoded(static_cast<size_t>(t.block_voxels(i)));
    copy_box_out(sp.grid, box, sp.forbidden.data(), decoded.data());
    bool has_mixed_cell = false;
    Coord v = box.lo;
    do {
      has_mixed_cell = has_mixed_cell || tiles->voxel_class(v) == MaskBlockClass::kMixed;
    } while (next_coord(rank, box.lo, box.hi, v) >= 0);
    if (!has_mixed_cell) continue;
    const size_t n = tiles->write_record(i, decoded, record.data());
    ASSERT_LE(n, record.size());
    records += n;
    v = box.lo;
    do {
      if (tiles->voxel_class(v) != MaskBlockClass::kMixed) continue;
      ASSERT_EQ(tiles->record_forbidden(i, record.data(), v),
                sp.forbidden[static_cast<size_t>(sp.grid.flat_index(v))] != 0)
          << "tile " << i;
    } while (next_coord(rank, box.lo, box.hi, v) >= 0);
  }
  EXPECT_EQ(records, tiles->records_bytes());
}

// Each block decoded whole from its own bytes.
void expect_blocks_exact(const EncodedMask& enc, const SampledSpace& sp) {
  auto dec = detail::MaskSectionDecoder::from_text(enc.metadata, enc.tiling, sp.grid, "").value();
  for (int64_t b = 0; b < enc.tiling.block_count(); ++b) {
    std::vector<uint8_t> want(static_cast<size_t>(enc.tiling.block_voxels(b)));
    copy_box_out(sp.grid, enc.tiling.block_box(b), sp.forbidden.data(), want.data());
    std::vector<uint8_t> got(want.size(), 7);
    ASSERT_TRUE(dec->decode_block(b, enc.blocks[static_cast<size_t>(b)], got).is_ok());
    ASSERT_EQ(got, want) << "block " << b;
  }
}

TEST(MaskTiled, EveryTileDecodesAloneExactlyOnEveryTestMask) {
  for (const auto& m : testing::all_test_masks()) {
    for (const std::vector<int64_t>& tile :
         {std::vector<int64_t>{}, std::vector<int64_t>{2}, std::vector<int64_t>{3}}) {
      SCOPED_TRACE(m.name + ", tile " + (tile.empty() ? std::string("default") : std::to_string(tile[0])));
      MaskOptions opt;
      opt.tile_edge = tile;
      if (!tile.empty()) opt.block_edge = {tile[0] * 2};  // several blocks of several tiles
      auto enc = encode_mask(m.space, opt);
      ASSERT_TRUE(enc.is_ok()) << enc.status().to_string();
      EXPECT_EQ(nlohmann::json::parse(enc->metadata)["codec_version"], 6);
      expect_every_tile_exact(*enc, m.space);
      expect_blocks_exact(*enc, m.space);
    }
  }
}

// The chunks are coded and checked on worker threads: the bytes and the error counts do not
// depend on how many.
TEST(MaskTiled, ThreadsDoNotChangeTheBytes) {
  for (const auto& m : testing::all_test_masks()) {
    SCOPED_TRACE(m.name);
    MaskOptions opt;
    opt.tile_edge = {2};
    opt.block_edge = {4};
    opt.threads = 1;
    const EncodedMask one = encode_mask(m.space, opt).value();
    for (const int threads : {2, 3, 8}) {
      opt.threads = threads;
      const EncodedMask many = encode_mask(m.space, opt).value();
      EXPECT_EQ(many.blocks, one.blocks) << threads << " threads";
      EXPECT_EQ(many.metadata, one.metadata) << threads << " threads";
      EXPECT_EQ(many.errors.measured_voxels, m.space.grid.size());
      EXPECT_EQ(many.errors.false_free + many.errors.false_forbidden, 0);
    }
  }
}

TEST(MaskTiled, DefaultTilesAreTheLargestEvenCubeOf16384Voxels) {
  // A grid of `samples` per axis, one more than the tile edge expected, so that no axis caps it.
  auto tile_of = [](int rank, int64_t samples) {
    const SampledSpace sp = testing::random_space(std::vector<int64_t>(static_cast<size_t>(rank), samples), 0.5, 3);
    const auto enc = encode_mask(sp, MaskOptions{}).value();
    return nlohmann::json::parse(enc.metadata)["tile"][0].get<int64_t>();
  };
  EXPECT_EQ(tile_of(6, 5), 4);      // 4^6 = 4096, 6^6 = 46656
  EXPECT_EQ(tile_of(7, 5), 4);      // 4^7 = 16384
  EXPECT_EQ(tile_of(5, 7), 6);      // 6^5 = 7776, 8^5 = 32768
  EXPECT_EQ(tile_of(4, 11), 10);    // 10^4 = 10000, 12^4 = 20736
  EXPECT_EQ(tile_of(3, 25), 24);    // 24^3 = 13824, 26^3 = 17576
  EXPECT_EQ(tile_of(2, 129), 128);  // 128^2 = 16384
  EXPECT_EQ(tile_of(6, 3), 3);      // at most the axis
}

TEST(MaskTiled, UniformTilesCostNoCodeAndAreKnownWithoutDecoding) {
  SampledSpace sp = testing::blank_space({12, 12, 12});
  for (int64_t f = 0; f < sp.grid.size(); ++f) sp.forbidden[static_cast<size_t>(f)] = sp.grid.voxel_of(f)[0] < 4;
  sp.forbidden[static_cast<size_t>(sp.grid.flat_index(Coord{9, 9, 9}))] = 1;  // one mixed tile
  MaskOptions opt;
  opt.tile_edge = {4};
  const EncodedMask enc = encode_mask(sp, opt).value();
  ASSERT_EQ(enc.blocks.size(), 1u);
  auto dec = detail::MaskSectionDecoder::from_text(enc.metadata, enc.tiling, sp.grid, "").value();
  const std::span<const uint8_t> block = enc.blocks[0];
  ASSERT_TRUE(dec->tile_access()->bind({&block, 1}, std::pmr::get_default_resource()).is_ok());
  int mixed = 0;
  for (int64_t i = 0; i < dec->tile_access()->tiles().block_count(); ++i)
    mixed += dec->tile_access()->tile_class(i) == MaskBlockClass::kMixed;
  EXPECT_EQ(mixed, 1);
  // Uniform blocks are one class byte.
  SampledSpace free_space = testing::blank_space({12, 12, 12});
  EXPECT_EQ(encode_mask(free_space, opt).value().blocks[0], std::vector<uint8_t>{0});
}

TEST(MaskTiled, DamagedChunksAreCorruption) {
  const SampledSpace sp = testing::smooth_space({17, 17, 17}, 9);
  MaskOptions opt;
  opt.tile_edge = {4};
  const EncodedMask enc = encode_mask(sp, opt).value();
  ASSERT_EQ(enc.blocks.size(), 1u);
  const std::vector<uint8_t>& good = enc.blocks[0];
  ASSERT_GT(good.size(), 20u);
  auto dec = detail::MaskSectionDecoder::from_text(enc.metadata, enc.tiling, sp.grid, "").value();
  std::vector<uint8_t> out(static_cast<size_t>(sp.grid.size()));
  auto both_reject = [&](const std::vector<uint8_t>& bad, const char* what) {
    SCOPED_TRACE(what);
    EXPECT_EQ(dec->decode_block(0, bad, out).code(), StatusCode::kCorruption);
    auto fresh = detail::MaskSectionDecoder::from_text(enc.metadata, enc.tiling, sp.grid, "").value();
    const std::span<const uint8_t> span = bad;
    EXPECT_EQ(fresh->tile_access()->bind({&span, 1}, std::pmr::get_default_resource()).code(), StatusCode::kCorruption);
  };
  both_reject(std::vector<uint8_t>(good.begin(), good.begin() + 3), "head cut short");
  both_reject(std::vector<uint8_t>(good.begin(), good.end() - 1), "codes one byte short");
  std::vector<uint8_t> longer = good;
  longer.push_back(0);
  both_reject(longer, "a byte past the codes");
  std::vector<uint8_t> huge_directory = good;
  huge_directory[4] = 0xff;
  both_reject(huge_directory, "directory longer than the chunk");
  // Flipped bits in the codes: any outcome but a crash or an out-of-range voxel.
  std::mt19937 rng(2);
  for (int k = 0; k < 20; ++k) {
    std::vector<uint8_t> flipped = good;
    flipped[good.size() / 2 + rng() % (good.size() / 2)] ^= static_cast<uint8_t>(1 + rng() % 255);
    (void)dec->decode_block(0, flipped, out);
    for (uint8_t v : out) ASSERT_LE(v, 1);
  }
}

TEST(MaskTiled, MalformedTileMetadataIsCorruption) {
  const SampledSpace sp = testing::smooth_space({9, 9, 9}, 1);
  MaskOptions opt;
  opt.tile_edge = {3};
  opt.block_edge = {6};
  const EncodedMask enc = encode_mask(sp, opt).value();
  const nlohmann::json stored = nlohmann::json::parse(enc.metadata);
  for (const nlohmann::json& tile :
       {nlohmann::json::array({3, 3}), nlohmann::json::array({1, 3, 3}), nlohmann::json::array({3, 3, 10}),
        nlohmann::json::array({4, 3, 3}), nlohmann::json("3"), nlohmann::json::array({3, "3", 3})}) {
    nlohmann::json j = stored;
    j["tile"] = tile;
    EXPECT_EQ(detail::MaskSectionDecoder::make(j, enc.tiling, sp.grid, "").status().code(), StatusCode::kCorruption)
        << tile.dump();
  }
  // The cells' edges: 1 .. the tile edge, dividing it (tiles of 3 on 9 samples).
  for (const nlohmann::json& cell :
       {nlohmann::json::array({1, 1}), nlohmann::json::array({0, 1, 1}), nlohmann::json::array({4, 1, 1}),
        nlohmann::json::array({2, 1, 1}), nlohmann::json("1")}) {
    nlohmann::json j = stored;
    j["cell"] = cell;
    EXPECT_EQ(detail::MaskSectionDecoder::make(j, enc.tiling, sp.grid, "").status().code(), StatusCode::kCorruption)
        << cell.dump();
  }
  // The counts of the mixed cells: in range, and equal to the cells' (checked when the decoder
  // binds the blocks).
  for (const char* key : {"tiles", "cells", "groups"}) {
    for (const nlohmann::json& bad : {nlohmann::json(-1), nlohmann::json(int64_t{1} << 40), nlohmann::json("1")}) {
      nlohmann::json j = stored;
      j["mixed"][key] = bad;
      EXPECT_EQ(detail::MaskSectionDecoder::make(j, enc.tiling, sp.grid, "").status().code(), StatusCode::kCorruption)
          << key << " " << bad.dump();
    }
  }
  {
    // Version 5 had no counts: such a file is read, with no records.
    nlohmann::json j = stored;
    j.erase("mixed");
    EXPECT_EQ(detail::MaskSectionDecoder::make(j, enc.tiling, sp.grid, "").status().code(), StatusCode::kCorruption);
    j["codec_version"] = 5;
    auto dec = detail::MaskSectionDecoder::make(j, enc.tiling, sp.grid, "");
    ASSERT_TRUE(dec.is_ok()) << dec.status().to_string();
    EXPECT_EQ((*dec)->tile_access()->records_bytes(), 0u);
  }
  const std::vector<std::span<const uint8_t>> spans(enc.blocks.begin(), enc.blocks.end());
  for (const auto& [key, change] : {std::pair{"tiles", -1}, std::pair{"cells", 1}}) {
    nlohmann::json j = stored;
    j["mixed"][key] = j["mixed"][key].get<int64_t>() + change;
    auto made = detail::MaskSectionDecoder::make(j, enc.tiling, sp.grid, "");
    ASSERT_TRUE(made.is_ok()) << made.status().to_string();
    auto& dec = *made;
    EXPECT_EQ(dec->tile_access()->bind(spans, std::pmr::get_default_resource()).code(), StatusCode::kCorruption) << key;
  }
  for (const char* key : {"tile", "cell", "cell_context"}) {
    nlohmann::json j = stored;
    j.erase(key);
    EXPECT_EQ(detail::MaskSectionDecoder::make(j, enc.tiling, sp.grid, "").status().code(), StatusCode::kCorruption)
        << key;
  }
}

TEST(MaskTiled, BadTileOptionsAreInvalidArguments) {
  const SampledSpace sp = testing::smooth_space({9, 9}, 1);
  MaskOptions opt;
  opt.tile_edge = {1};
  EXPECT_EQ(encode_mask(sp, opt).status().code(), StatusCode::kInvalidArgument);
  opt.tile_edge = {2, 2, 2};
  EXPECT_EQ(encode_mask(sp, opt).status().code(), StatusCode::kInvalidArgument);
  opt.tile_edge = {3};
  opt.scheme = MaskScheme::kConservative;
  EXPECT_EQ(encode_mask(sp, opt).status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace cspz
