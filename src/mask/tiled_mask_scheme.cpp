#include "mask/tiled_mask_scheme.h"

#include <algorithm>
#include <numeric>
#include <optional>
#include <string>

#include "container/limits.h"
#include "core/parallel_for.h"
#include "io/little_endian.h"
#include "mask/cell_records.h"
#include "mask/cell_tile_coder.h"
#include "mask/mask_block_class.h"
#include "mask/mask_cells.h"
#include "mask/mask_context_model.h"
#include "mask/mixed_block_coder.h"
#include "mask/neighbour_tiles.h"
#include "mask/tile_directory.h"

namespace cspz::detail {

namespace {

// Version 6: tiles over a coarse level of cells (mask_cells.h), the metadata counting the mixed
// cells (cell_records.h). Version 5 (the same without the counts) and version 4 (tiles without
// cells) are still read; version 3 (blocks coded whole) is read by coded_mask_scheme.h.
constexpr int kCodecVersion = 6;
constexpr int kCellsWithoutCounts = 5;
constexpr int kTilesWithoutCells = 4;
// At most this many voxels a tile by default (its edge even, so that cells of 2 fit it): a
// query into a mixed cell decodes one tile's mixed cells.
constexpr int64_t kDefaultTileVoxels = 16384;
// The tiles' template: at most this many offsets (secondary tables of 768 KiB a decoder).
constexpr int kTileTemplateMax = 15;
// The cell blocks' template: at most this many offsets (tables of 96 KiB, used at open).
constexpr int kCellTemplateMax = 12;
// Each context model is trained on blocks of about this many coded voxels in all, taken at an
// even stride over the section: encoding time stays linear in the mask.
constexpr int64_t kTrainingVoxels = int64_t{1} << 22;
constexpr size_t kChunkHeadBytes = 5;     // class, u32 directory length
constexpr size_t kCellCodeHeadBytes = 4;  // u32 cell code length (versions 5, 6)

size_t round_up_64(size_t n) { return (n + 63) / 64 * 64; }

// `box` moved by `origin`.
IndexBox shifted_box(IndexBox box, const Coord& origin) {
  for (int a = 0; a < kMaxRank; ++a) {
    box.lo[a] += origin[a];
    box.hi[a] += origin[a];
  }
  return box;
}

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

// A tiled chunk's parts.
struct ChunkParts {
  std::span<const uint8_t> directory, cell_code, codes;
};

// Splits a tiled chunk's bytes. Corruption when a length runs past the chunk.
Status split_chunk(std::span<const uint8_t> bytes, bool cells, ChunkParts* parts) {
  if (bytes.size() < kChunkHeadBytes || bytes[0] != static_cast<uint8_t>(MaskBlockClass::kMixed))
    return Status::corruption("tiled mask chunk has no valid head");
  const uint32_t directory = get_u32(bytes.data() + 1);
  if (directory > bytes.size() - kChunkHeadBytes) return Status::corruption("tiled mask directory runs past its chunk");
  parts->directory = bytes.subspan(kChunkHeadBytes, directory);
  std::span<const uint8_t> rest = bytes.subspan(kChunkHeadBytes + directory);
  if (cells) {
    if (rest.size() < kCellCodeHeadBytes) return Status::corruption("tiled mask chunk has no cell code length");
    const uint32_t cell_code = get_u32(rest.data());
    if (cell_code > rest.size() - kCellCodeHeadBytes)
      return Status::corruption("tiled mask cell code runs past its chunk");
    parts->cell_code = rest.subspan(kCellCodeHeadBytes, cell_code);
    rest = rest.subspan(kCellCodeHeadBytes + cell_code);
  }
  parts->codes = rest;
  return Status::ok();
}

Status check_sizes_fill(std::span<const uint32_t> sizes, std::span<const uint8_t> codes) {
  uint64_t total = 0;
  for (const uint32_t s : sizes) total += s;
  if (total != codes.size()) return Status::corruption("tiled mask tile codes do not fill their chunk");
  return Status::ok();
}

// What the metadata's "mixed" says of the section (version 6): its coded tiles, its mixed cells
// and their mixed groups (cell_records.h).
struct MixedCounts {
  int64_t tiles = 0, cells = 0, groups = 0;
};

class TiledMaskDecoder final : public MaskSectionDecoder, public MaskTileAccess {
 public:
  // `cell_model` and `cell_tiles` for versions 5 and 6 (nullopt: version 4, no cells); `mixed`
  // for version 6.
  TiledMaskDecoder(MaskContextModel model, std::optional<MaskContextModel> cell_model,
                   std::optional<CellTiles> cell_tiles, std::optional<MixedCounts> mixed, BlockTiling chunks,
                   BlockTiling tiles)
      : model_(std::move(model)),
        cell_model_(std::move(cell_model)),
        cell_tiles_(std::move(cell_tiles)),
        mixed_(mixed),
        chunks_(std::move(chunks)),
        tiles_(std::move(tiles)) {
    if (cell_tiles_) records_.emplace(cell_tiles_->cells(), cell_tiles_->tile_edge());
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
    const auto named = [block](Status st) {
      return st.is_ok() ? st : st.with_context("mask block " + std::to_string(block));
    };
    std::vector<MaskBlockClass> classes(static_cast<size_t>(layout.count));
    std::vector<uint32_t> sizes(classes.size());
    std::span<const uint8_t> codes;
    std::optional<CellClasses> cells;
    if (cell_model_) cells.emplace(cell_grid().cells());
    std::vector<uint8_t> cell_block(cells ? static_cast<size_t>(max_cell_block_voxels()) : 0);
    CSPZ_RETURN_IF_ERROR(named(read_chunk(block, bytes, classes, sizes, &codes, cells ? &*cells : nullptr, cell_block,
                                          cells ? &thread_mask_predictor(cell_offsets()) : nullptr, nullptr)));
    std::vector<uint8_t> tile(static_cast<size_t>(tiles_.max_block_voxels()));
    // Version 5: each tile in a comb (cell_tile_walk.h), the walk made for this decode.
    std::vector<uint8_t> comb(cells ? cell_tiles_->comb_bytes() : 0), coded(cells ? cell_tiles_->tile_voxels() : 0);
    std::optional<CellTileWalk> walk;
    if (cells) walk.emplace(*cell_tiles_, model_.tmpl);
    const Coord origin = chunks_.block_origin(block);
    size_t offset = 0;
    for (int64_t i = 0; i < layout.count; ++i) {
      const Coord t = layout.tile(rank, i);
      const IndexBox box = layout.box(rank, tiles_.edge(), t);
      const MaskBlockClass c = classes[static_cast<size_t>(i)];
      const size_t size = sizes[static_cast<size_t>(i)];
      const std::span<const uint8_t> code = codes.subspan(offset, size);
      offset += size;
      if (c != MaskBlockClass::kMixed) {
        std::fill(tile.begin(), tile.end(), c == MaskBlockClass::kAllForbidden ? 1 : 0);
      } else if (cells) {
        CSPZ_RETURN_IF_ERROR(
            named(decode_cell_tile_into(*walk, *cells, block, shifted_box(box, origin), code, comb.data(), coded.data(),
                                        &thread_mask_predictor(offsets()), tile.data())));
      } else {
        const TilePlace place{rank, layout.tiles, t, classes};
        CSPZ_RETURN_IF_ERROR(
            named(decode_mixed_block(model_.tmpl, shape_of(rank, box), code, model_.primary_p0, tile, &place)));
      }
      copy_box_part(rank, box, box, tile.data(), IndexBox{Coord{}, layout.shape}, out.data());
    }
    return Status::ok();
  }

  // The scratch of a tile decode: a predictor and its tables, then (versions 5, 6) the tile's comb
  // and its coded voxels.
  size_t scratch_bytes() const override {
    size_t bytes = MixedBlockPredictor::placed_bytes(offsets());
    if (cell_tiles_) bytes += round_up_64(cell_tiles_->comb_bytes()) + round_up_64(cell_tiles_->tile_voxels());
    return bytes;
  }
  void prepare_scratch(std::span<uint8_t> scratch) const override { MixedBlockPredictor::place(scratch, offsets()); }

  const BlockTiling& tiles() const override { return tiles_; }

  size_t bind_bytes() const override {
    const auto n = static_cast<size_t>(tiles_.block_count());
    const auto chunks = static_cast<size_t>(chunks_.block_count());
    size_t bytes = n * (2 * sizeof(MaskBlockClass) + 2 * sizeof(uint32_t)) + chunks * sizeof(std::span<const uint8_t>) +
                   5 * alignof(std::max_align_t);
    if (cell_model_) {
      // The cells' classes and the tiles' walk; while binding, a predictor for the cell blocks
      // and one chunk's cell block.
      bytes += CellClasses::bytes(cell_grid().cells()) + 64 + MixedBlockPredictor::placed_bytes(cell_offsets()) +
               static_cast<size_t>(max_cell_block_voxels()) + 64 + CellTileWalk::bytes(*cell_tiles_, offsets());
    }
    return bytes;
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
    // While binding (versions 5, 6): a predictor for the cell blocks, then one chunk's cell block.
    struct Scratch {
      std::pmr::memory_resource* memory;
      size_t bytes;
      uint8_t* data;
      ~Scratch() {
        if (data != nullptr) memory->deallocate(data, bytes, 64);
      }
    };
    Scratch scratch{memory, 0, nullptr};
    MixedBlockPredictor* cell_predictor = nullptr;
    std::span<uint8_t> cell_block;
    if (cell_model_) {
      cells_.emplace(cell_grid().cells(), memory);
      const size_t predictor_bytes = MixedBlockPredictor::placed_bytes(cell_offsets());
      const auto block_bytes = static_cast<size_t>(max_cell_block_voxels());
      scratch.bytes = predictor_bytes + block_bytes;
      scratch.data = static_cast<uint8_t*>(memory->allocate(scratch.bytes, 64));
      MixedBlockPredictor::place(std::span<uint8_t>(scratch.data, predictor_bytes), cell_offsets());
      cell_predictor = MixedBlockPredictor::placed(std::span<uint8_t>(scratch.data, predictor_bytes));
      cell_block = std::span<uint8_t>(scratch.data + predictor_bytes, block_bytes);
      walk_.emplace(*cell_tiles_, model_.tmpl, memory);
    }
    MixedCounts seen;
    for (int64_t c = 0; c < chunks_.block_count(); ++c) {
      const ChunkTiles layout(chunks_, tiles_.edge(), c);
      const auto first = static_cast<size_t>(chunk_first_[static_cast<size_t>(c)]);
      const auto count = static_cast<size_t>(layout.count);
      const std::span<MaskBlockClass> classes(class_.data() + first, count);
      const std::span<uint32_t> sizes(size_.data() + first, count);
      CSPZ_RETURN_IF_ERROR(read_chunk(c, blocks[static_cast<size_t>(c)], classes, sizes,
                                      &codes_[static_cast<size_t>(c)], cells_ ? &*cells_ : nullptr, cell_block,
                                      cell_predictor, &seen)
                               .with_context("mask block " + std::to_string(c)));
      uint32_t offset = 0;
      for (size_t i = 0; i < count; ++i) {
        offset_[first + i] = offset;
        offset += sizes[i];
      }
    }
    if (mixed_ && (seen.tiles != mixed_->tiles || seen.cells != mixed_->cells)) {
      return Status::corruption("mask metadata says " + std::to_string(mixed_->tiles) + " coded tiles and " +
                                std::to_string(mixed_->cells) + " mixed cells; the cells give " +
                                std::to_string(seen.tiles) + " and " + std::to_string(seen.cells));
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

  MaskBlockClass voxel_class(const Coord& voxel) const override {
    if (cells_) return cells_->get(cell_grid().cell_of(voxel));
    return tile_class(tiles_.block_of_voxel(voxel));
  }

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
    const std::span<const uint8_t> code = codes_[static_cast<size_t>(at.chunk)].subspan(offset_[slot], size_[slot]);
    MixedBlockPredictor* predictor = MixedBlockPredictor::placed(scratch);
    if (cells_) {
      const size_t at_comb = MixedBlockPredictor::placed_bytes(offsets());
      const size_t at_coded = at_comb + round_up_64(cell_tiles_->comb_bytes());
      const Status st =
          decode_cell_tile_into(*walk_, *cells_, at.chunk, tiles_.block_box(tile), code, scratch.data() + at_comb,
                                scratch.data() + at_coded, predictor, out.data());
      return st.is_ok() ? st : st.with_context("mask tile " + std::to_string(tile));
    }
    const auto first = static_cast<size_t>(chunk_first_[static_cast<size_t>(at.chunk)]);
    const TilePlace place{rank, at.layout.tiles, at.local,
                          std::span<const MaskBlockClass>(class_.data() + first, static_cast<size_t>(at.layout.count))};
    const Status st =
        decode_mixed_block(model_.tmpl, tiles_.block_shape(tile), code, model_.primary_p0, out, predictor, &place);
    return st.is_ok() ? st : st.with_context("mask tile " + std::to_string(tile));
  }

  size_t records_bytes() const override {
    return mixed_ ? records_->held_bytes(mixed_->tiles, mixed_->cells, mixed_->groups) : 0;
  }
  size_t max_record_bytes() const override { return records_ ? records_->max_record_bytes() : 0; }
  size_t write_record(int64_t tile, std::span<const uint8_t> decoded, uint8_t* out) const override {
    int64_t groups = 0;
    return records_->write(*cells_, tiles_.block_box(tile), decoded.data(), tiles_.block_shape(tile), out, &groups);
  }
  bool record_forbidden(int64_t /*tile*/, const uint8_t* record, const Coord& voxel) const override {
    return records_->forbidden(record, voxel);
  }

 private:
  int offsets() const { return static_cast<int>(model_.tmpl.offsets.size()); }
  int cell_offsets() const { return static_cast<int>(cell_model_->tmpl.offsets.size()); }
  // Version 5: where the cells lie.
  const CellGrid& cell_grid() const { return cell_tiles_->cells(); }
  // Version 5: decodes the tile at `box` (grid voxels) of chunk `chunk` into out (its shape)
  // through a comb and its coded voxels (the caller's memory, as CellTiles sizes them).
  Status decode_cell_tile_into(const CellTileWalk& walk, const CellClasses& cells, int64_t chunk, const IndexBox& box,
                               std::span<const uint8_t> code, uint8_t* comb, uint8_t* coded,
                               MixedBlockPredictor* predictor, uint8_t* out) const {
    const int rank = tiles_.rank();
    if (cell_tiles_->fill_tile(cells, box, comb, coded).mixed) {
      walk.fill_around(cells, box, cell_grid().cells_of(chunks_.block_box(chunk)), comb);
      CSPZ_RETURN_IF_ERROR(decode_cell_tile(walk, model_.tmpl, code, model_.primary_p0, comb, coded, predictor));
    }
    IndexBox part;
    bool full = true;
    for (int a = 0; a < rank; ++a) {
      part.hi[a] = box.hi[a] - box.lo[a];
      full = full && part.hi[a] == cell_tiles_->tile_edge()[a];
    }
    if (full) {
      std::copy_n(comb, cell_tiles_->tile_voxels(), out);
    } else {
      copy_box_part(rank, part, IndexBox{Coord{}, cell_tiles_->tile_edge()}, comb, part, out);
    }
    return Status::ok();
  }
  // The voxels of the largest chunk's cell block.
  int64_t max_cell_block_voxels() const {
    IndexBox box;
    for (int a = 0; a < chunks_.rank(); ++a) box.hi[a] = chunks_.edge()[a];
    return 2 * cell_grid().cells_of(box).voxels(chunks_.rank());
  }

  // Reads chunk `c`'s head, fills classes and sizes (one per tile), sets *codes to its tile codes
  // and, for versions 5 and 6, decodes its cells into *cells (through `cell_block`, max_cell_block_voxels
  // bytes, with `predictor`): the classes come from the cells, and the directory holds the coded
  // tiles' lengths; adds its coded tiles and mixed cells to *seen (when given). Allocates nothing.
  Status read_chunk(int64_t c, std::span<const uint8_t> bytes, std::span<MaskBlockClass> classes,
                    std::span<uint32_t> sizes, std::span<const uint8_t>* codes, CellClasses* cells,
                    std::span<uint8_t> cell_block, MixedBlockPredictor* predictor, MixedCounts* seen) const {
    const int rank = chunks_.rank();
    const ChunkTiles layout(chunks_, tiles_.edge(), c);
    CSPZ_ASSIGN_OR_RETURN(const MaskBlockClass cls, block_class(c, bytes));
    if (cls != MaskBlockClass::kMixed) {
      std::fill(classes.begin(), classes.end(), cls);
      std::fill(sizes.begin(), sizes.end(), 0);
      if (cells != nullptr) {
        const IndexBox box = cell_grid().cells_of(chunks_.block_box(c));
        Coord at = box.lo;
        do {
          cells->set(cell_grid().cell_id(at), cls);
        } while (next_coord(rank, box.lo, box.hi, at) >= 0);
      }
      return Status::ok();
    }
    ChunkParts parts;
    CSPZ_RETURN_IF_ERROR(split_chunk(bytes, cells != nullptr, &parts));
    *codes = parts.codes;
    if (cells == nullptr) {
      CSPZ_RETURN_IF_ERROR(decode_tile_directory(parts.directory, rank, layout.tiles, classes, sizes));
      return check_sizes_fill(sizes, parts.codes);
    }
    const IndexBox cell_box = cell_grid().cells_of(chunks_.block_box(c));
    const Coord cell_shape = cell_block_shape(rank, cell_box);
    const std::span<uint8_t> block = cell_block.first(static_cast<size_t>(voxels_of(rank, cell_shape)));
    const Status decoded =
        decode_mixed_block(cell_model_->tmpl, cell_shape, parts.cell_code, cell_model_->primary_p0, block, predictor);
    CSPZ_RETURN_IF_ERROR(decoded.is_ok() ? decoded : decoded.with_context("mask cells"));
    CSPZ_RETURN_IF_ERROR(cells_from_block(cell_grid(), block, cell_box, cells));
    // The classes from the cells; the directory holds the lengths of the tiles with a mixed cell.
    const Coord origin = chunks_.block_origin(c);
    TileLengthReader lengths(parts.directory);
    for (int64_t i = 0; i < layout.count; ++i) {
      const auto k = static_cast<size_t>(i);
      const CellSummary s = summarize_cells(cell_grid(), *cells,
                                            shifted_box(layout.box(rank, tiles_.edge(), layout.tile(rank, i)), origin));
      classes[k] = s.box_class();
      sizes[k] = 0;
      if (s.mixed) CSPZ_RETURN_IF_ERROR(lengths.next(&sizes[k]));
      if (seen != nullptr) {
        seen->tiles += s.mixed;
        seen->cells += s.mixed_cells;
      }
    }
    return check_sizes_fill(sizes, parts.codes);
  }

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
  std::optional<MaskContextModel> cell_model_;  // versions 5, 6
  std::optional<CellTiles> cell_tiles_;         // versions 5, 6
  std::optional<CellRecords> records_;          // versions 5, 6
  std::optional<MixedCounts> mixed_;            // version 6
  BlockTiling chunks_, tiles_;
  std::vector<int64_t> chunk_first_;  // per chunk, the slot of its first tile
  // Set by bind(), per slot (chunk by chunk, each chunk's tiles in C order).
  std::pmr::vector<MaskBlockClass> class_;
  std::pmr::vector<MaskBlockClass> tile_class_;       // the same by tile index, for tile_class()
  std::pmr::vector<uint32_t> size_, offset_;          // a mixed tile's code: its bytes and where in its chunk's codes
  std::pmr::vector<std::span<const uint8_t>> codes_;  // per chunk
  std::optional<CellClasses> cells_;                  // versions 5, 6: every cell's class
  std::optional<CellTileWalk> walk_;                  // versions 5, 6: the tiles' walk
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
  while (cube(e + 2) <= kDefaultTileVoxels) e += 2;
  std::vector<int64_t> edge(static_cast<size_t>(rank));
  for (int a = 0; a < rank; ++a) edge[static_cast<size_t>(a)] = std::min(e, grid.axis(a).samples);
  return edge;
}

Coord mask_cell_edge(const Grid& grid, const Coord& tile_edge) {
  Coord c{};
  for (int a = 0; a < grid.rank(); ++a) {
    const int64_t samples = grid.axis(a).samples;
    const int64_t t = tile_edge[a];
    int64_t d = std::min<int64_t>(2, t);
    if (t < samples) {
      while (t % d != 0) ++d;
    }
    c[a] = d;
  }
  return c;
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
  const Coord ce = mask_cell_edge(grid, te);
  const CellGrid cell_grid(grid, ce);
  CSPZ_ASSIGN_OR_RETURN(const CellTiles cell_tiles, CellTiles::make(cell_grid, te));
  CSPZ_ASSIGN_OR_RETURN(const CellClasses cells, classify_cells(grid, space.forbidden, cell_grid, threads));
  const IndexBox whole{Coord{}, grid.shape()};
  // A tile's comb with the true voxels (cell_tile_walk.h) and its coded voxels.
  const auto fill_comb = [&](const IndexBox& box, uint8_t* comb, uint8_t* coded) {
    const CellSummary s = cell_tiles.fill_tile(cells, box, comb, coded);
    IndexBox full = box;
    for (int a = 0; a < rank; ++a) full.hi[a] = box.lo[a] + te[a];
    copy_box_part(rank, box, whole, space.forbidden.data(), full, comb);
    const IndexBox chunk = cell_grid.cells_of(chunks.block_box(chunks.block_of_voxel(box.lo)));
    cell_tiles.fill_around_all(cells, box, chunk, comb);
    return s;
  };
  struct Chunk {
    std::vector<MaskBlockClass> classes;  // per tile, from its cells
    std::vector<uint8_t> coded;           // per tile: whether it holds a mixed cell
    IndexBox cell_box;                    // the chunk's cells
    std::vector<uint8_t> cell_block;      // their cell block (mask_cells.h); empty when uniform
  };
  std::vector<Chunk> all(static_cast<size_t>(chunks.block_count()));
  CSPZ_RETURN_IF_ERROR(parallel_for(chunks.block_count(), threads, [&](int64_t c) -> Status {
    const ChunkTiles layout(chunks, te, c);
    const IndexBox chunk_box = chunks.block_box(c);
    Chunk& ch = all[static_cast<size_t>(c)];
    ch.classes.resize(static_cast<size_t>(layout.count));
    ch.coded.resize(ch.classes.size());
    for (int64_t i = 0; i < layout.count; ++i) {
      const CellSummary s =
          summarize_cells(cell_grid, cells, shifted_box(layout.box(rank, te, layout.tile(rank, i)), chunk_box.lo));
      ch.classes[static_cast<size_t>(i)] = s.box_class();
      ch.coded[static_cast<size_t>(i)] = s.mixed;
    }
    ch.cell_box = cell_grid.cells_of(chunk_box);
    const bool uniform = std::all_of(ch.classes.begin(), ch.classes.end(), [&](MaskBlockClass k) {
      return k != MaskBlockClass::kMixed && k == ch.classes[0];
    });
    if (!uniform) {
      ch.cell_block.resize(static_cast<size_t>(voxels_of(rank, cell_block_shape(rank, ch.cell_box))));
      cells_to_block(cell_grid, cells, ch.cell_box, ch.cell_block);
    }
    return Status::ok();
  }));
  // The coded tiles, in section order.
  std::vector<IndexBox> coded_tiles;
  for (int64_t c = 0; c < chunks.block_count(); ++c) {
    const ChunkTiles layout(chunks, te, c);
    const Chunk& ch = all[static_cast<size_t>(c)];
    for (int64_t i = 0; i < layout.count; ++i) {
      if (ch.coded[static_cast<size_t>(i)])
        coded_tiles.push_back(shifted_box(layout.box(rank, te, layout.tile(rank, i)), chunks.block_origin(c)));
    }
  }

  // The tiles' model, trained on every s-th coded tile (s from the mean coded voxels of a tile,
  // counted on the cells); the cells' model on every s-th chunk's cell block.
  int64_t mixed_cells = 0;
  for (int64_t i = 0; i < cell_grid.cells(); ++i) mixed_cells += cells.get(i) == MaskBlockClass::kMixed;
  int64_t cell_voxels_each = 1;
  for (int a = 0; a < rank; ++a) cell_voxels_each *= ce[a];
  const int64_t stride = std::max<int64_t>(1, (mixed_cells * cell_voxels_each + kTrainingVoxels - 1) / kTrainingVoxels);
  std::vector<std::vector<uint8_t>> sample_combs, sample_coded;
  for (size_t k = 0; k < coded_tiles.size(); k += static_cast<size_t>(stride)) {
    sample_combs.emplace_back(cell_tiles.comb_bytes());
    sample_coded.emplace_back(cell_tiles.tile_voxels());
    fill_comb(coded_tiles[k], sample_combs.back().data(), sample_coded.back().data());
  }
  std::vector<CellTileSample> samples(sample_combs.size());
  std::vector<MaskBlockSample> training(samples.size());
  for (size_t k = 0; k < samples.size(); ++k) {
    samples[k] = CellTileSample{&cell_tiles, sample_combs[k], sample_coded[k]};
    training[k] =
        MaskBlockSample{te, std::span<const uint8_t>(sample_combs[k]).first(cell_tiles.tile_voxels()), &samples[k]};
  }
  int64_t cell_voxels = 0;
  for (const Chunk& ch : all) cell_voxels += static_cast<int64_t>(ch.cell_block.size());
  const int64_t cell_stride = std::max<int64_t>(1, (cell_voxels + kTrainingVoxels - 1) / kTrainingVoxels);
  std::vector<MaskBlockSample> cell_training;
  int64_t cell_seen = 0;
  for (const Chunk& ch : all) {
    if (!ch.cell_block.empty() && cell_seen++ % cell_stride == 0)
      cell_training.push_back({cell_block_shape(rank, ch.cell_box), ch.cell_block});
  }
  CSPZ_ASSIGN_OR_RETURN(const MaskContextModel model,
                        MaskContextModel::train(rank, training, threads, kTileTemplateMax));
  CSPZ_ASSIGN_OR_RETURN(const MaskContextModel cell_model,
                        MaskContextModel::train(rank, cell_training, threads, kCellTemplateMax));

  // Every coded tile on its own and every chunk's cell block, on the threads (a few chunks may
  // hold most of the tiles); then each chunk joins its parts.
  // Each tile's record is written too, for the mixed groups that the metadata counts.
  const CellRecords records(cell_grid, te);
  std::vector<std::vector<uint8_t>> tile_codes(coded_tiles.size());
  std::vector<int64_t> tile_groups(coded_tiles.size());
  CSPZ_RETURN_IF_ERROR(parallel_for(static_cast<int64_t>(coded_tiles.size()), threads, [&](int64_t k) -> Status {
    thread_local std::vector<uint8_t> comb, coded, record;
    comb.resize(cell_tiles.comb_bytes());
    coded.resize(cell_tiles.tile_voxels());
    record.resize(records.max_record_bytes());
    const IndexBox& box = coded_tiles[static_cast<size_t>(k)];
    fill_comb(box, comb.data(), coded.data());
    encode_cell_tile(model.tmpl, CellTileSample{&cell_tiles, comb, coded}, model.primary_p0,
                     &tile_codes[static_cast<size_t>(k)]);
    records.write(cells, box, comb.data(), te, record.data(), &tile_groups[static_cast<size_t>(k)]);
    return Status::ok();
  }));
  std::vector<std::vector<uint8_t>> cell_codes(all.size());
  CSPZ_RETURN_IF_ERROR(parallel_for(chunks.block_count(), threads, [&](int64_t c) -> Status {
    const Chunk& ch = all[static_cast<size_t>(c)];
    if (!ch.cell_block.empty()) {
      encode_mixed_block(cell_model.tmpl, cell_block_shape(rank, ch.cell_box), ch.cell_block, cell_model.primary_p0,
                         &cell_codes[static_cast<size_t>(c)]);
    }
    return Status::ok();
  }));

  EncodedMask enc;
  enc.scheme = MaskScheme::kLossless;
  enc.tiling = chunks;
  enc.blocks.resize(all.size());
  size_t next_code = 0;
  for (int64_t c = 0; c < chunks.block_count(); ++c) {
    const Chunk& ch = all[static_cast<size_t>(c)];
    std::vector<uint8_t>& out = enc.blocks[static_cast<size_t>(c)];
    if (ch.cell_block.empty()) {
      out = {static_cast<uint8_t>(ch.classes[0])};
      continue;
    }
    std::vector<uint8_t> codes;
    std::vector<uint32_t> sizes;
    for (size_t i = 0; i < ch.classes.size(); ++i) {
      if (!ch.coded[i]) continue;
      const std::vector<uint8_t>& code = tile_codes[next_code++];
      sizes.push_back(static_cast<uint32_t>(code.size()));
      codes.insert(codes.end(), code.begin(), code.end());
    }
    const std::vector<uint8_t> directory = encode_tile_lengths(sizes);
    const std::vector<uint8_t>& cell_code = cell_codes[static_cast<size_t>(c)];
    out.resize(kChunkHeadBytes);
    out[0] = static_cast<uint8_t>(MaskBlockClass::kMixed);
    put_u32(out.data() + 1, static_cast<uint32_t>(directory.size()));
    out.insert(out.end(), directory.begin(), directory.end());
    const size_t at = out.size();
    out.resize(at + kCellCodeHeadBytes);
    put_u32(out.data() + at, static_cast<uint32_t>(cell_code.size()));
    out.insert(out.end(), cell_code.begin(), cell_code.end());
    out.insert(out.end(), codes.begin(), codes.end());
  }
  nlohmann::json tile = nlohmann::json::array();
  nlohmann::json cell = nlohmann::json::array();
  for (int a = 0; a < rank; ++a) {
    tile.push_back(te[a]);
    cell.push_back(ce[a]);
  }
  enc.metadata = nlohmann::json{{"scheme", "lossless"},
                                {"codec_version", kCodecVersion},
                                {"rank", rank},
                                {"tile", std::move(tile)},
                                {"cell", std::move(cell)},
                                {"context", model.to_json()},
                                {"cell_context", cell_model.to_json()},
                                {"mixed",
                                 {{"tiles", coded_tiles.size()},
                                  {"cells", mixed_cells},
                                  {"groups", std::accumulate(tile_groups.begin(), tile_groups.end(), int64_t{0})}}}}
                     .dump();
  return enc;
}

Result<std::unique_ptr<MaskSectionDecoder>> make_tiled_mask_decoder(const nlohmann::json& metadata,
                                                                    const BlockTiling& chunks, const Grid& grid) {
  const int rank = chunks.rank();
  JsonFields fields = JsonFields::metadata(metadata, kMaskParamsPath);
  CSPZ_ASSIGN_OR_RETURN(const int64_t version, fields.int64("codec_version"));
  if (version != kTilesWithoutCells && version != kCellsWithoutCounts)
    CSPZ_RETURN_IF_ERROR(check_mask_codec_version(fields, "lossless", kCodecVersion, "3, 4, 5 and 6"));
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
  if (version == kTilesWithoutCells) {
    return std::unique_ptr<MaskSectionDecoder>(std::make_unique<TiledMaskDecoder>(
        std::move(model), std::nullopt, std::nullopt, std::nullopt, chunks, std::move(tiles)));
  }
  CSPZ_ASSIGN_OR_RETURN(const std::vector<int64_t> cell, fields.int64_array("cell", static_cast<size_t>(rank)));
  if (cell.size() != static_cast<size_t>(rank))
    return Status::corruption("tiled mask metadata lacks one cell edge per axis");
  Coord ce{};
  for (int a = 0; a < rank; ++a) {
    const int64_t t = te[static_cast<size_t>(a)];
    ce[a] = cell[static_cast<size_t>(a)];
    if (ce[a] < 1 || ce[a] > t || (t % ce[a] != 0 && t != grid.axis(a).samples))
      return Status::corruption("tiled mask cell edge of axis " + std::to_string(a) +
                                " is outside 1..tile edge or does not divide the tile");
  }
  CSPZ_ASSIGN_OR_RETURN(const BlockTiling cell_tiling,
                        BlockTiling::make(grid, std::vector<int64_t>(ce.begin(), ce.begin() + rank)));
  CSPZ_RETURN_IF_ERROR(check_tiling_limits(cell_tiling, 1, "the mask's cells"));
  Result<CellTiles> cell_tiles = CellTiles::make(CellGrid(grid, ce), edge_coord(rank, te));
  if (!cell_tiles) return Status::corruption("tiled mask metadata: " + cell_tiles.status().message());
  CSPZ_ASSIGN_OR_RETURN(const nlohmann::json* cell_context, fields.object("cell_context"));
  CSPZ_ASSIGN_OR_RETURN(
      MaskContextModel cell_model,
      MaskContextModel::from_json(*cell_context, rank, std::string(kMaskParamsPath) + ".cell_context"));
  std::optional<MixedCounts> mixed;
  if (version != kCellsWithoutCounts) {
    CSPZ_ASSIGN_OR_RETURN(const nlohmann::json* m, fields.object("mixed"));
    JsonFields counts = JsonFields::metadata(*m, std::string(kMaskParamsPath) + ".mixed");
    CSPZ_ASSIGN_OR_RETURN(const int64_t t, counts.int64("tiles"));
    CSPZ_ASSIGN_OR_RETURN(const int64_t c, counts.int64("cells"));
    CSPZ_ASSIGN_OR_RETURN(const int64_t g, counts.int64("groups"));
    const CellRecords records(cell_tiles->cells(), cell_tiles->tile_edge());
    if (t < 0 || t > tiles.block_count() || c < t || c > cell_tiling.block_count() || g < 0 ||
        g > c * records.groups_per_cell())
      return Status::corruption("tiled mask metadata's mixed counts are out of range");
    mixed = MixedCounts{t, c, g};
  }
  CSPZ_RETURN_IF_ERROR(fields.finish());
  return std::unique_ptr<MaskSectionDecoder>(std::make_unique<TiledMaskDecoder>(
      std::move(model), std::move(cell_model), std::move(*cell_tiles), mixed, chunks, std::move(tiles)));
}

}  // namespace cspz::detail
