// Codecs give the container's blocks meaning. A decoder is made from its section's metadata and
// tiling by a registry keyed by codec id (checked against the codec name); each codec adds one
// line to src/container/codec_registry.cpp.
//
// A block's voxels are in block-local C order: tiling.block_shape(block) elements.
#pragma once

#include <cstdint>
#include <memory>
#include <memory_resource>
#include <span>
#include <string_view>

#include "cspz/container.h"
#include "cspz/forbidden_oracle.h"
#include "cspz/grid.h"
#include "cspz/status.h"

namespace cspz {

// How a field block sits in a reader's memory: decoded (float32 per voxel, block-local C order),
// or in its codec's sparse form (the few terms whose sum gives each voxel).
enum class BlockForm : uint8_t { kDecoded = 0, kSparse = 1 };

// What a codec whose blocks are sums of few basis functions (the DCT's nonzero coefficients)
// offers a reader: a block kept as its terms, and single voxels evaluated from them, which for
// a large block and few voxels asked costs less than decoding the block.
class SparseFieldForm {
 public:
  virtual ~SparseFieldForm() = default;
  // Loads block `block` into `slot` and says how in *form: in sparse form when the block has
  // one, of at most `max_sparse_terms` terms, that fits the slot; otherwise decoded into the
  // slot's first block_voxels floats (as FieldDecoder::decode_block). kInvalidArgument when the
  // form chosen does not fit the slot. REQUIRES: slot is 8-byte aligned. Safe from many threads.
  // `scratch`: the field decoder's working memory, as for FieldDecoder::decode_block_with.
  virtual Status load_block(int64_t block, std::span<const uint8_t> bytes, uint64_t max_sparse_terms,
                            std::span<uint8_t> slot, std::span<uint8_t> scratch, BlockForm* form) const = 0;
  // The value at block-local voxel `local` of the block load_block left in sparse form in
  // `slot`; rounded to float, it is decode_block's value there, bit for bit (so the value the
  // encoder verified).
  virtual double sparse_value(const uint8_t* slot, const Coord& local) const = 0;
  // The terms sparse_value sums for the block in `slot` (its cost per voxel).
  virtual uint64_t sparse_terms(const uint8_t* slot) const = 0;
  // The slot bytes that block `block`'s sparse form takes, told from its stored bytes without
  // decoding them; 0 when the codec cannot tell so cheaply. A reader holds a field of one block
  // whose size it can tell in that form, in a slot of that size, loaded when it opens.
  virtual Result<size_t> sparse_bytes(int64_t /*block*/, std::span<const uint8_t> /*bytes*/) const { return size_t{0}; }
};

class FieldDecoder {
 public:
  virtual ~FieldDecoder() = default;
  // Decodes block `block` from its stored bytes (empty when the section stores no block) into
  // `out`. REQUIRES: out.size() == tiling.block_voxels(block). Safe to call from many threads.
  virtual Status decode_block(int64_t block, std::span<const uint8_t> bytes, std::span<float> out) const = 0;
  // The codec's sparse form, or nullptr when it has none.
  virtual const SparseFieldForm* sparse_form() const { return nullptr; }

  // Working memory for decode_block_with (and SparseFieldForm::load_block): its size in bytes,
  // 0 when the codec needs none; prepare_scratch sets up a scratch once before its first use.
  virtual size_t scratch_bytes() const { return 0; }
  virtual void prepare_scratch(std::span<uint8_t> /*scratch*/) const {}
  // As decode_block, in caller-provided working memory (scratch_bytes(), 64-byte aligned, made
  // ready by prepare_scratch, used by one call at a time): allocates nothing.
  virtual Status decode_block_with(int64_t block, std::span<const uint8_t> bytes, std::span<float> out,
                                   std::span<uint8_t> /*scratch*/) const {
    return decode_block(block, bytes, out);
  }
};

// What a mask block holds, readable without decoding it.
enum class MaskBlockClass : uint8_t { kAllFree = 0, kAllForbidden = 1, kMixed = 2 };

// What a mask codec whose blocks say cheaply whether they are uniform offers a reader: a block
// known to be all free or all forbidden is never decoded.
class MaskBlockClassifier {
 public:
  virtual ~MaskBlockClassifier() = default;
  // The class of block `block` from its stored bytes. Corruption when the bytes are bad.
  virtual Result<MaskBlockClass> block_class(int64_t block, std::span<const uint8_t> bytes) const = 0;
};

// What a mask codec whose blocks hold many small tiles, each decodable alone, offers a reader:
// it caches and decodes tiles instead of blocks, and knows every tile's class without decoding.
class MaskTileAccess {
 public:
  virtual ~MaskTileAccess() = default;
  // The tiles: their own tiling of the grid, each inside one block.
  virtual const BlockTiling& tiles() const = 0;
  // What bind() takes from its memory resource.
  virtual size_t bind_bytes() const = 0;
  // Reads the tile directories of the section's blocks (blocks[b]: block b's stored bytes, which
  // must stay valid as long as this decoder). Corruption when a directory is bad.
  virtual Status bind(std::span<const std::span<const uint8_t>> blocks, std::pmr::memory_resource* memory) = 0;
  // REQUIRES (of both below): bind() succeeded; 0 <= tile < tiles().block_count().
  virtual MaskBlockClass tile_class(int64_t tile) const = 0;
  // The class of the smallest part known without decoding that holds `voxel` (a cell of the
  // coarse level, or its tile when the section has none): a query answers a voxel of a uniform
  // part from it. REQUIRES: the voxel lies in the grid.
  virtual MaskBlockClass voxel_class(const Coord& voxel) const = 0;
  // As MaskDecoder::decode_block_with, for one tile: out holds tiles().block_voxels(tile) bytes.
  virtual Status decode_tile_with(int64_t tile, std::span<uint8_t> out, std::span<uint8_t> scratch) const = 0;

  // A decoded tile's compact form, its record, when the codec has one (a reader may then hold
  // every tile decoded in little memory). records_bytes(): what the records of every tile that
  // needs one take, known before bind() (0 when the codec has no records or the section does not
  // say). write_record: tile's record from its voxels as decode_tile_with wrote them, into out
  // (at least max_record_bytes()); returns its length. record_forbidden: the voxel's answer from
  // the record. REQUIRES (of the last two): bind() succeeded and records_bytes() > 0; of the
  // last, that `record` is tile's and voxel_class(voxel) is kMixed.
  virtual size_t records_bytes() const = 0;
  virtual size_t max_record_bytes() const = 0;
  virtual size_t write_record(int64_t tile, std::span<const uint8_t> decoded, uint8_t* out) const = 0;
  virtual bool record_forbidden(int64_t tile, const uint8_t* record, const Coord& voxel) const = 0;
};

class MaskDecoder {
 public:
  virtual ~MaskDecoder() = default;
  // The codec's block classifier, or nullptr when it has none.
  virtual const MaskBlockClassifier* classifier() const { return nullptr; }
  // The codec's tile access, or nullptr when its blocks are decoded whole.
  virtual MaskTileAccess* tile_access() { return nullptr; }
  // What answers one voxel without decoding its block (the analytic scheme's model), or nullptr
  // when voxels are read from decoded blocks.
  virtual const ForbiddenOracle* voxel_oracle() const { return nullptr; }
  // As FieldDecoder::decode_block; writes 1 for a forbidden voxel, 0 for a free one.
  virtual Status decode_block(int64_t block, std::span<const uint8_t> bytes, std::span<uint8_t> out) const = 0;

  // As FieldDecoder's: working memory for decode_block_with, which then allocates nothing.
  virtual size_t scratch_bytes() const { return 0; }
  virtual void prepare_scratch(std::span<uint8_t> /*scratch*/) const {}
  virtual Status decode_block_with(int64_t block, std::span<const uint8_t> bytes, std::span<uint8_t> out,
                                   std::span<uint8_t> /*scratch*/) const {
    return decode_block(block, bytes, out);
  }
};

// What a decoder factory learns about its section.
struct DecoderContext {
  const ContainerMetadata& metadata;  // the whole metadata (grid, the section's params)
  Section section;
  const BlockTiling& tiling;
  bool stores_blocks;  // false when the section holds no block
};

// A decoder for the section's codec. kUnsupported for a codec id this build does not know;
// kCorruption when the metadata's codec name disagrees with the id, or the codec rejects its
// parameters or the section's shape.
Result<std::unique_ptr<FieldDecoder>> make_field_decoder(const DecoderContext& ctx);
Result<std::unique_ptr<MaskDecoder>> make_mask_decoder(const DecoderContext& ctx);
// The decoders for an open container's sections.
Result<std::unique_ptr<FieldDecoder>> make_field_decoder(const ContainerReader& reader);
Result<std::unique_ptr<MaskDecoder>> make_mask_decoder(const ContainerReader& reader);

// The registered id of a codec name in a section; kNotFound when there is none.
Result<uint32_t> codec_id_of(Section section, std::string_view name);

}  // namespace cspz
