#include "mask/tiled_mask_scheme.h"

#include <algorithm>
#include <numeric>
#include <string>

#include "container/limits.h"
#include "core/parallel_for.h"
#include "io/little_endian.h"
#include "mask/mask_block_class.h"
#include "mask/mask_context_model.h"
#include "mask/mixed_block_coder.h"
#include "mask/neighbour_tiles.h"
#include "mask/tile_directory.h"

namespace cspz::detail {

namespace {

// Version 4: the tiled layout. Version 3 (blocks coded whole) is read by coded_mask_scheme.h.
constexpr int kCodecVersion = 4;
// At most this many voxels a tile by default: a query decodes one tile.
constexpr int64_t kDefaultTileVoxels = 4096;
// The context model is trained on mixed tiles of about this many voxels in all, taken at an even
// stride over the section: encoding time stays linear in the mask.
constexpr int64_t kTrainingVoxels = int64_t{1} << 22;
constexpr size_t kChunkHeadBytes = 5;  // class, u32 directory length

int64_t voxels_of(int rank, const Coord& shape) {
  int64_t n = 1;
  for (int a = 0; a < rank; ++a) n *= shape[a];
  return n;
}

Coord shape_of(int rank, const IndexBox& box) {
  Coord s{};
  for (int a = 0; a < rank; ++a) s[a] = box.hi[a] - box.lo[a];
  return s;
}

// The tiles of one chunk.
struct ChunkTiles {
  Coord shape{};  // the chunk's voxels per axis
  Coord tiles{};  // its tiles per axis
  int64_t count = 1;

  ChunkTiles(const BlockTiling& chunks, const Coord& tile_edge, int64_t chunk) : shape(chunks.block_shape(chunk)) {
    for (int a = 0; a < chunks.rank(); ++a) {
      tiles[a] = (shape[a] + tile_edge[a] - 1) / tile_edge[a];
      count *= tiles[a];
    }
  }
  // Tile `index`'s coordinates among the chunk's tiles (C order).
  Coord tile(int rank, int64_t index) const {
    Coord t{};
    for (int a = rank - 1; a >= 0; --a) {
      t[a] = index % tiles[a];
      index /= tiles[a];
    }
    return t;
  }
  // Tile t's voxels, relative to the chunk's origin.
  IndexBox box(int rank, const Coord& tile_edge, const Coord& t) const {
    IndexBox b;
    for (int a = 0; a < rank; ++a) {
      b.lo[a] = t[a] * tile_edge[a];
      b.hi[a] = std::min(b.lo[a] + tile_edge[a], shape[a]);
    }
    return b;
  }
};

// Splits a tiled chunk's bytes: fills classes and sizes (one per tile) from its directory and
// sets *codes to the tile codes, which the sizes must cover exactly. Allocates nothing.
Status parse_chunk(int rank, const ChunkTiles& layout, std::span<const uint8_t> bytes,
                   std::span<MaskBlockClass> classes, std::span<uint32_t> sizes, std::span<const uint8_t>* codes) {
  if (bytes.size() < kChunkHeadBytes || bytes[0] != static_cast<uint8_t>(MaskBlockClass::kMixed))
    return Status::corruption("tiled mask chunk has no valid head");
  const uint32_t directory = get_u32(bytes.data() + 1);
  if (directory > bytes.size() - kChunkHeadBytes) return Status::corruption("tiled mask directory runs past its chunk");
  CSPZ_RETURN_IF_ERROR(
      decode_tile_directory(bytes.subspan(kChunkHeadBytes, directory), rank, layout.tiles, classes, sizes));
  *codes = bytes.subspan(kChunkHeadBytes + directory);
  uint64_t total = 0;
  for (const uint32_t s : sizes) total += s;
  if (total != codes->size()) return Status::corruption("tiled mask tile codes do not fill their chunk");
  return Status::ok();
}

class TiledMaskDecoder final : public MaskSectionDecoder, public MaskTileAccess {
 public:
  TiledMaskDecoder(MaskContextModel model, BlockTiling chunks, BlockTiling tiles)
      : model_(std::move(model)), chunks_(std::move(chunks)), tiles_(std::move(tiles)) {
    int64_t first = 0;
    for (int64_t c = 0; c < chunks_.block_count(); ++c) {
      chunk_first_.push_back(first);
      first += ChunkTiles(chunks_, tiles_.edge(), c).count;
    }
  }

  MaskScheme scheme() const override { return MaskScheme::kLossless; }
  MaskTileAccess* tile_access() override { return this; }

  Result<MaskBlockClass> block_class(int64_t block, std::span<const uint8_t> bytes) const override {
    return read_mask_block_class(block, chunks_.block_count(), bytes);
  }

  Status decode_block(int64_t block, std::span<const uint8_t> bytes, std::span<uint8_t> out) const override {
    CSPZ_ASSIGN_OR_RETURN(const MaskBlockClass cls, block_class(block, bytes));
    const int rank = chunks_.rank();
    const ChunkTiles layout(chunks_, tiles_.edge(), block);
    const auto n = static_cast<size_t>(voxels_of(rank, layout.shape));
    if (out.size() < n) return Status::invalid_argument("mask block output holds fewer voxels than the block");
    if (cls != MaskBlockClass::kMixed) {
      std::fill(out.begin(), out.begin() + static_cast<long>(n), cls == MaskBlockClass::kAllForbidden ? 1 : 0);
      return Status::ok();
    }
    std::vector<MaskBlockClass> classes(static_cast<size_t>(layout.count));
    std::vector<uint32_t> sizes(classes.size());
    std::span<const uint8_t> codes;
    const auto named = [block](Status st) {
      return st.is_ok() ? st : st.with_context("mask block " + std::to_string(block));
    };
    CSPZ_RETURN_IF_ERROR(named(parse_chunk(rank, layout, bytes, classes, sizes, &codes)));
    std::vector<uint8_t> tile(static_cast<size_t>(tiles_.max_block_voxels()));
    size_t offset = 0;
    for (int64_t i = 0; i < layout.count; ++i) {
      const Coord t = layout.tile(rank, i);
      const IndexBox box = layout.box(rank, tiles_.edge(), t);
      const MaskBlockClass c = classes[static_cast<size_t>(i)];
      const size_t size = sizes[static_cast<size_t>(i)];
      if (c == MaskBlockClass::kMixed) {
        const TilePlace place{rank, layout.tiles, t, classes};
        CSPZ_RETURN_IF_ERROR(named(decode_mixed_block(model_.tmpl, shape_of(rank, box), codes.subspan(offset, size),
                                                      model_.primary_p0, tile, &place)));
        offset += size;
      } else {
        std::fill(tile.begin(), tile.end(), c == MaskBlockClass::kAllForbidden ? 1 : 0);
      }
      copy_box_part(rank, box, box, tile.data(), IndexBox{Coord{}, layout.shape}, out.data());
    }
    return Status::ok();
  }

  // The scratch of a tile decode: a predictor and its tables.
  size_t scratch_bytes() const override { return MixedBlockPredictor::placed_bytes(offsets()); }
  void prepare_scratch(std::span<uint8_t> scratch) const override { MixedBlockPredictor::place(scratch, offsets()); }

  const BlockTiling& tiles() const override { return tiles_; }

  size_t bind_bytes() const override {
    const auto n = static_cast<size_t>(tiles_.block_count());
    const auto chunks = static_cast<size_t>(chunks_.block_count());
    return n * (2 * sizeof(MaskBlockClass) + 2 * sizeof(uint32_t)) + chunks * sizeof(std::span<const uint8_t>) +
           5 * alignof(std::max_align_t);
  }

  Status bind(std::span<const std::span<const uint8_t>> blocks, std::pmr::memory_resource* memory) override {
    if (blocks.size() != static_cast<size_t>(chunks_.block_count()))
      return Status::invalid_argument("tiled mask bind needs every block of the section");
    const int rank = chunks_.rank();
    const auto n = static_cast<size_t>(tiles_.block_count());
    class_ = std::pmr::vector<MaskBlockClass>(n, memory);
    tile_class_ = std::pmr::vector<MaskBlockClass>(n, memory);
    size_ = std::pmr::vector<uint32_t>(n, memory);
    offset_ = std::pmr::vector<uint32_t>(n, memory);
    codes_ = std::pmr::vector<std::span<const uint8_t>>(blocks.size(), memory);
    for (int64_t c = 0; c < chunks_.block_count(); ++c) {
      const ChunkTiles layout(chunks_, tiles_.edge(), c);
      const auto first = static_cast<size_t>(chunk_first_[static_cast<size_t>(c)]);
      const auto count = static_cast<size_t>(layout.count);
      const std::span<const uint8_t> bytes = blocks[static_cast<size_t>(c)];
      CSPZ_ASSIGN_OR_RETURN(const MaskBlockClass cls, block_class(c, bytes));
      const std::span<MaskBlockClass> classes(class_.data() + first, count);
      const std::span<uint32_t> sizes(size_.data() + first, count);
      if (cls != MaskBlockClass::kMixed) {
        std::fill(classes.begin(), classes.end(), cls);
        continue;
      }
      CSPZ_RETURN_IF_ERROR(parse_chunk(rank, layout, bytes, classes, sizes, &codes_[static_cast<size_t>(c)])
                               .with_context("mask block " + std::to_string(c)));
      uint32_t offset = 0;
      for (size_t i = 0; i < count; ++i) {
        offset_[first + i] = offset;
        offset += sizes[i];
      }
    }
    // The classes again by tile index, chunk by chunk: a chunk's tiles are the grid's tiles from
    // the chunk's origin on (its edges are whole tiles), its slots those tiles in C order.
    for (int64_t c = 0; c < chunks_.block_count(); ++c) {
      const ChunkTiles layout(chunks_, tiles_.edge(), c);
      const Coord origin = chunks_.block_origin(c);
      IndexBox box;
      for (int a = 0; a < rank; ++a) {
        box.lo[a] = origin[a] / tiles_.edge()[a];
        box.hi[a] = box.lo[a] + layout.tiles[a];
      }
      auto slot = static_cast<size_t>(chunk_first_[static_cast<size_t>(c)]);
      Coord at = box.lo;
      do {
        tile_class_[static_cast<size_t>(tiles_.block_id(at))] = class_[slot++];
      } while (next_coord(rank, box.lo, box.hi, at) >= 0);
    }
    return Status::ok();
  }

  MaskBlockClass tile_class(int64_t tile) const override { return tile_class_[static_cast<size_t>(tile)]; }

  Status decode_tile_with(int64_t tile, std::span<uint8_t> out, std::span<uint8_t> scratch) const override {
    const int rank = tiles_.rank();
    const Located at = locate(tile);
    const auto slot = static_cast<size_t>(at.slot);
    const auto n = static_cast<size_t>(tiles_.block_voxels(tile));
    if (out.size() < n) return Status::invalid_argument("mask tile output holds fewer voxels than the tile");
    if (class_[slot] != MaskBlockClass::kMixed) {
      std::fill(out.begin(), out.begin() + static_cast<long>(n), class_[slot] == MaskBlockClass::kAllForbidden ? 1 : 0);
      return Status::ok();
    }
    const auto first = static_cast<size_t>(chunk_first_[static_cast<size_t>(at.chunk)]);
    const TilePlace place{rank, at.layout.tiles, at.local,
                          std::span<const MaskBlockClass>(class_.data() + first, static_cast<size_t>(at.layout.count))};
    const std::span<const uint8_t> code = codes_[static_cast<size_t>(at.chunk)].subspan(offset_[slot], size_[slot]);
    MixedBlockPredictor* predictor = MixedBlockPredictor::placed(scratch);
    const Status st =
        decode_mixed_block(model_.tmpl, tiles_.block_shape(tile), code, model_.primary_p0, out, predictor, &place);
    return st.is_ok() ? st : st.with_context("mask tile " + std::to_string(tile));
  }

 private:
  int offsets() const { return static_cast<int>(model_.tmpl.offsets.size()); }

  // Where a tile lies: its chunk, the chunk's tiles, its coordinates among them and its slot.
  struct Located {
    int64_t chunk;
    ChunkTiles layout;
    Coord local{};
    int64_t slot = 0;
  };
  Located locate(int64_t tile) const {
    const int rank = tiles_.rank();
    const Coord t = tiles_.block_coord(tile);
    Coord chunk_coord{};
    for (int a = 0; a < rank; ++a) chunk_coord[a] = t[a] * tiles_.edge()[a] / chunks_.edge()[a];
    const int64_t chunk = chunks_.block_id(chunk_coord);
    Located at{chunk, ChunkTiles(chunks_, tiles_.edge(), chunk)};
    int64_t local = 0;
    for (int a = 0; a < rank; ++a) {
      at.local[a] = t[a] - chunk_coord[a] * chunks_.edge()[a] / tiles_.edge()[a];
      local = local * at.layout.tiles[a] + at.local[a];
    }
    at.slot = chunk_first_[static_cast<size_t>(chunk)] + local;
    return at;
  }

  MaskContextModel model_;
  BlockTiling chunks_, tiles_;
  std::vector<int64_t> chunk_first_;  // per chunk, the slot of its first tile
  // Set by bind(), per slot (chunk by chunk, each chunk's tiles in C order).
  std::pmr::vector<MaskBlockClass> class_;
  std::pmr::vector<MaskBlockClass> tile_class_;       // the same by tile index, for tile_class()
  std::pmr::vector<uint32_t> size_, offset_;          // a mixed tile's code: its bytes and where in its chunk's codes
  std::pmr::vector<std::span<const uint8_t>> codes_;  // per chunk
};

Coord edge_coord(int rank, std::span<const int64_t> edge) {
  Coord e{};
  for (int a = 0; a < rank; ++a) e[a] = edge.size() == 1 ? edge[0] : edge[static_cast<size_t>(a)];
  return e;
}

}  // namespace

std::vector<int64_t> default_mask_tile_edge(const Grid& grid) {
  const int rank = grid.rank();
  int64_t e = 2;
  auto cube = [rank](int64_t edge) {
    int64_t n = 1;
    for (int a = 0; a < rank && n <= kDefaultTileVoxels; ++a) n *= edge;
    return n;
  };
  while (cube(e + 1) <= kDefaultTileVoxels) ++e;
  std::vector<int64_t> edge(static_cast<size_t>(rank));
  for (int a = 0; a < rank; ++a) edge[static_cast<size_t>(a)] = std::min(e, grid.axis(a).samples);
  return edge;
}

Result<BlockTiling> tiled_chunk_tiling(const Grid& grid, std::span<const int64_t> block_edge,
                                       std::span<const int64_t> tile_edge) {
  const int rank = grid.rank();
  std::vector<int64_t> edge(static_cast<size_t>(rank));
  for (int a = 0; a < rank; ++a) {
    const int64_t samples = grid.axis(a).samples;
    const int64_t t = tile_edge.size() == 1 ? tile_edge[0] : tile_edge[static_cast<size_t>(a)];
    const int64_t b = block_edge.size() == 1 ? block_edge[0] : block_edge[static_cast<size_t>(a)];
    if (t < 1 || (t < 2 && samples > 1))
      return Status::invalid_argument("MaskOptions::tile_edge must be at least 2 on axes of 2 samples or more");
    const int64_t tc = std::min(t, samples);
    edge[static_cast<size_t>(a)] = std::min(samples, (std::min(b, samples) + tc - 1) / tc * tc);
  }
  return BlockTiling::make(grid, edge);
}

Result<EncodedMask> encode_tiled_mask(const SampledSpace& space, const BlockTiling& chunks,
                                      std::span<const int64_t> tile_edge, int threads) {
  const Grid& grid = space.grid;
  const int rank = grid.rank();
  Coord te = edge_coord(rank, tile_edge);
  for (int a = 0; a < rank; ++a) te[a] = std::min(te[a], grid.axis(a).samples);
  struct Chunk {
    std::vector<MaskBlockClass> classes;
    std::vector<std::vector<uint8_t>> voxels;  // per tile; empty for a uniform one
    std::vector<TilePlace> places;             // per tile
  };
  std::vector<Chunk> all(static_cast<size_t>(chunks.block_count()));
  std::vector<int64_t> chunk_mixed_voxels(all.size(), 0);
  CSPZ_RETURN_IF_ERROR(parallel_for(chunks.block_count(), threads, [&](int64_t c) -> Status {
    const ChunkTiles layout(chunks, te, c);
    const Coord origin = chunks.block_origin(c);
    Chunk& ch = all[static_cast<size_t>(c)];
    ch.classes.resize(static_cast<size_t>(layout.count));
    ch.voxels.resize(ch.classes.size());
    ch.places.resize(ch.classes.size());
    for (int64_t i = 0; i < layout.count; ++i) {
      const Coord t = layout.tile(rank, i);
      IndexBox box = layout.box(rank, te, t);
      for (int a = 0; a < rank; ++a) {
        box.lo[a] += origin[a];
        box.hi[a] += origin[a];
      }
      std::vector<uint8_t> v(static_cast<size_t>(box.voxels(rank)));
      copy_box_out(grid, box, space.forbidden.data(), v.data());
      const MaskBlockClass cls = mask_voxels_class(v);
      ch.classes[static_cast<size_t>(i)] = cls;
      if (cls == MaskBlockClass::kMixed) {
        chunk_mixed_voxels[static_cast<size_t>(c)] += static_cast<int64_t>(v.size());
        ch.voxels[static_cast<size_t>(i)] = std::move(v);
      }
    }
    for (int64_t i = 0; i < layout.count; ++i)
      ch.places[static_cast<size_t>(i)] = TilePlace{rank, layout.tiles, layout.tile(rank, i), ch.classes};
    return Status::ok();
  }));
  const int64_t mixed_voxels = std::accumulate(chunk_mixed_voxels.begin(), chunk_mixed_voxels.end(), int64_t{0});
  // Train on every s-th mixed tile.
  const int64_t stride = std::max<int64_t>(1, (mixed_voxels + kTrainingVoxels - 1) / kTrainingVoxels);
  std::vector<MaskBlockSample> training;
  int64_t seen = 0;
  for (int64_t c = 0; c < chunks.block_count(); ++c) {
    const ChunkTiles layout(chunks, te, c);
    const Chunk& ch = all[static_cast<size_t>(c)];
    for (size_t i = 0; i < ch.classes.size(); ++i) {
      if (ch.classes[i] != MaskBlockClass::kMixed) continue;
      if (seen++ % stride == 0) {
        const IndexBox box = layout.box(rank, te, ch.places[i].tile);
        training.push_back({shape_of(rank, box), ch.voxels[i], &ch.places[i]});
      }
    }
  }
  CSPZ_ASSIGN_OR_RETURN(const MaskContextModel model, MaskContextModel::train(rank, training, threads));

  // Every mixed tile is coded on its own (on the threads: a few chunks may hold most of them),
  // then each chunk joins its directory and its tiles' codes.
  struct TileRef {
    int64_t chunk;
    size_t tile;
  };
  std::vector<TileRef> mixed;
  for (int64_t c = 0; c < chunks.block_count(); ++c) {
    const Chunk& ch = all[static_cast<size_t>(c)];
    for (size_t i = 0; i < ch.classes.size(); ++i) {
      if (ch.classes[i] == MaskBlockClass::kMixed) mixed.push_back({c, i});
    }
  }
  std::vector<std::vector<uint8_t>> tile_codes(mixed.size());
  CSPZ_RETURN_IF_ERROR(parallel_for(static_cast<int64_t>(mixed.size()), threads, [&](int64_t k) -> Status {
    const TileRef& r = mixed[static_cast<size_t>(k)];
    const Chunk& ch = all[static_cast<size_t>(r.chunk)];
    const IndexBox box = ChunkTiles(chunks, te, r.chunk).box(rank, te, ch.places[r.tile].tile);
    encode_mixed_block(model.tmpl, shape_of(rank, box), ch.voxels[r.tile], model.primary_p0,
                       &tile_codes[static_cast<size_t>(k)], &ch.places[r.tile]);
    return Status::ok();
  }));

  EncodedMask enc;
  enc.scheme = MaskScheme::kLossless;
  enc.tiling = chunks;
  enc.blocks.resize(all.size());
  size_t next_code = 0;
  for (int64_t c = 0; c < chunks.block_count(); ++c) {
    const ChunkTiles layout(chunks, te, c);
    const Chunk& ch = all[static_cast<size_t>(c)];
    std::vector<uint8_t>& out = enc.blocks[static_cast<size_t>(c)];
    const bool uniform = std::all_of(ch.classes.begin(), ch.classes.end(), [&](MaskBlockClass k) {
      return k != MaskBlockClass::kMixed && k == ch.classes[0];
    });
    if (uniform) {
      out = {static_cast<uint8_t>(ch.classes[0])};
      continue;
    }
    std::vector<uint8_t> codes;
    std::vector<uint32_t> sizes(ch.classes.size(), 0);
    for (size_t i = 0; i < ch.classes.size(); ++i) {
      if (ch.classes[i] != MaskBlockClass::kMixed) continue;
      const std::vector<uint8_t>& code = tile_codes[next_code++];
      sizes[i] = static_cast<uint32_t>(code.size());
      codes.insert(codes.end(), code.begin(), code.end());
    }
    const std::vector<uint8_t> directory = encode_tile_directory(rank, layout.tiles, ch.classes, sizes);
    out.resize(kChunkHeadBytes);
    out[0] = static_cast<uint8_t>(MaskBlockClass::kMixed);
    put_u32(out.data() + 1, static_cast<uint32_t>(directory.size()));
    out.insert(out.end(), directory.begin(), directory.end());
    out.insert(out.end(), codes.begin(), codes.end());
  }
  nlohmann::json tile = nlohmann::json::array();
  for (int a = 0; a < rank; ++a) tile.push_back(te[a]);
  enc.metadata = nlohmann::json{{"scheme", "lossless"},
                                {"codec_version", kCodecVersion},
                                {"rank", rank},
                                {"tile", std::move(tile)},
                                {"context", model.to_json()}}
                     .dump();
  return enc;
}

Result<std::unique_ptr<MaskSectionDecoder>> make_tiled_mask_decoder(const nlohmann::json& metadata,
                                                                    const BlockTiling& chunks, const Grid& grid) {
  const int rank = chunks.rank();
  JsonFields fields = JsonFields::metadata(metadata, kMaskParamsPath);
  CSPZ_RETURN_IF_ERROR(check_mask_rank(fields, rank));
  CSPZ_ASSIGN_OR_RETURN(const std::vector<int64_t> te, fields.int64_array("tile", static_cast<size_t>(rank)));
  if (te.size() != static_cast<size_t>(rank))
    return Status::corruption("tiled mask metadata lacks one tile edge per axis");
  for (int a = 0; a < rank; ++a) {
    const int64_t e = te[static_cast<size_t>(a)];
    const int64_t samples = grid.axis(a).samples;
    if (e < std::min<int64_t>(2, samples) || e > samples)
      return Status::corruption("tiled mask tile edge of axis " + std::to_string(a) + " is outside 2..samples");
    const int64_t ce = chunks.edge()[a];
    if (ce % te[static_cast<size_t>(a)] != 0 && ce != samples)
      return Status::corruption("tiled mask block edge of axis " + std::to_string(a) + " is not whole tiles");
  }
  CSPZ_ASSIGN_OR_RETURN(BlockTiling tiles, BlockTiling::make(grid, te));
  CSPZ_RETURN_IF_ERROR(check_tiling_limits(tiles, 1, "the mask's tiling of tiles"));
  CSPZ_ASSIGN_OR_RETURN(const nlohmann::json* context, fields.object("context"));
  CSPZ_ASSIGN_OR_RETURN(MaskContextModel model, MaskContextModel::from_json(*context, rank));
  return std::unique_ptr<MaskSectionDecoder>(
      std::make_unique<TiledMaskDecoder>(std::move(model), chunks, std::move(tiles)));
}

}  // namespace cspz::detail
