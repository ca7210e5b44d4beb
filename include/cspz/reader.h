// The region-of-interest reader: answers a planner's questions about a .cspz file by reading,
// checking and decoding only the blocks a question touches, through a bounded cache.
//
//   auto reader = cspz::Reader::open("map.cspz").value();
//   float v;  bool free;
//   reader->value(angles, cspz::Interpolation::kLinear, &v);
//   reader->is_free(angles, &free);
//
// A Reader is a SpaceView, so the planners run on a compressed file as on an array in memory.
// Every query is const and safe to call from many threads at once; they share the cache.
// Once open, queries do not allocate (region() and neighbourhood() reuse the Region's
// storage, so they allocate only when it must grow), as far as the codecs' decoders do not
// (cspz.h says which do).
//
// Field blocks whose codec has a sparse form (the DCT's nonzero coefficients) may be kept in it
// and answered voxel by voxel from it, when that costs less than decoding the block: the rule is
// in src/reader/section_caches.h (sparse while terms x voxels asked < voxels, then decoded;
// always sparse when a decoded block exceeds the budget). A field of one block whose sparse form's
// size the codec tells from its bytes (a tensor train) is loaded in that form when the reader
// opens, into one cache slot (of that size when the budget does not hold the decoded block), and
// stays: no query loads it. Such answers equal the decoded block's bit for bit (doc/codec.md, "One
// guarantee on every path"). Mask blocks that are all free or all forbidden are answered
// without a decode or a cache slot.
//
// Errors: a query's Status names what was wrong: the number of angles, a NaN or out-of-range
// angle, or the file, section and block whose bytes failed their checksum or their codec. A
// damaged block fails exactly the queries that touch it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <memory_resource>
#include <span>
#include <string>
#include <vector>

#include "cspz/container.h"
#include "cspz/file.h"
#include "cspz/grid.h"
#include "cspz/space.h"
#include "cspz/status.h"

namespace cspz {

enum class Interpolation {
  // The value of the voxel nearest to the angles.
  kNearest,
  // Multilinear interpolation over the 2^n corners of the grid cell holding the angles, using
  // only the free corners, their weights renormalised to sum to 1; when no corner of nonzero
  // weight is free, the value of the nearest voxel (a forbidden voxel's value is what the
  // codec filled in, and carries no meaning).
  kLinear,
};

struct ReaderOptions {
  // Bytes of decoded blocks the cache keeps, shared by the field and the mask in proportion to
  // their decoded block sizes. Whatever the budget, at least one block of each is kept; but when
  // a decoded field block exceeds a nonzero budget and its codec has a sparse form, the field
  // gets half the budget (at least 64 KiB) and keeps its blocks in sparse form only (a query on
  // a block whose sparse form exceeds that fails, naming the block and the sizes); a field of one
  // block loaded at open (see above) takes only its sparse form's size, the mask the rest.
  // A nonzero budget smaller than that one-block minimum is refused at open (kInvalidArgument,
  // naming the budget the file needs) when the minimum exceeds kMaxOverBudgetBlockBytes
  // (cspz/limits.h, 64 MiB); 0 asks for the minimum, whatever it is (up to the format's limits).
  size_t cache_bytes = size_t{64} << 20;
  // Angles outside an axis's range are an error, or, when clamp is set, moved to its nearer end.
  bool clamp = false;
  // Keep field blocks in their codec's sparse form where the cost rule says so (see above).
  // Off: every block is decoded, so every answer is the decode's bit for bit whatever the order
  // of the queries (with it on, a block's answers change in their last bits when the block
  // passes from sparse to decoded, so threads racing on it may see either).
  bool sparse_evaluation = true;
  // Decode scratches (working memory of the block decoders, each sized for the largest block)
  // kept from open: 0 keeps one per hardware thread. Loads on more threads than scratches wait
  // for one; none allocates.
  size_t decode_scratches = 0;
};

struct ReaderStats {
  uint64_t blocks_decoded = 0;  // blocks read, checked and decoded into the cache
  uint64_t blocks_sparse = 0;   // field blocks read, checked and kept in sparse form instead
  uint64_t cache_hits = 0;      // block lookups answered from the cache
  uint64_t evictions = 0;       // decoded blocks dropped to make room
  uint64_t bytes_read = 0;      // stored (compressed) bytes read from the file and checksummed
  // Tiles of a tiled mask held whole (in compact form, answered without a decode ever after);
  // the reader holds a mask so when all its tiles fit the mask's share of cache_bytes.
  uint64_t mask_tiles_held = 0;
};

// What a reader takes from its memory resource, by use (the C API's work memory is their sum and
// the C reader's own few bytes).
struct ReaderMemory {
  size_t field_cache = 0;     // the field's cache slots and block map
  size_t mask_cache = 0;      // the mask's cache slots and block map
  size_t mask_state = 0;      // the mask blocks' classes, or a tiled mask's decoded cells and tables
  size_t decode_scratch = 0;  // the block decoders' working memory, shared by the two sections
  size_t total() const { return field_cache + mask_cache + mask_state + decode_scratch; }
};

// A dense box of the space, C order over the box.
struct Region {
  IndexBox box;
  Coord shape{};  // box.hi - box.lo on each axis (1 past the rank)
  std::vector<float> field;
  std::vector<uint8_t> forbidden;  // 1 = forbidden, 0 = free
};

class Reader final : public SpaceView {
 public:
  // Maps a file (kNotFound, kInvalidArgument for a directory, kCorruption for a damaged or
  // truncated file, kUnsupported for a newer format, an unknown codec or a file beyond the
  // limits of cspz/limits.h).
  static Result<std::unique_ptr<Reader>> open(const std::string& path, const ReaderOptions& options = {});
  // A file in memory. REQUIRES: bytes outlive the reader.
  static Result<std::unique_ptr<Reader>> open_memory(std::span<const uint8_t> bytes, const ReaderOptions& options = {},
                                                     std::string name = "<memory>");
  // Refused at compile time: a temporary's bytes are gone before the reader reads them.
  static Result<std::unique_ptr<Reader>> open_memory(std::vector<uint8_t>&& bytes, const ReaderOptions& options = {},
                                                     std::string name = "<memory>") = delete;
  // Any file that reads in place (file.reads_in_place()); kUnsupported otherwise. The cache's
  // slots and map are taken from `memory` (the C API hands in the caller's work memory).
  static Result<std::unique_ptr<Reader>> open(std::shared_ptr<RandomAccessFile> file, const ReaderOptions& options,
                                              std::pmr::memory_resource* memory = std::pmr::get_default_resource());
  // What open() will take from `memory` for this container and options.
  static ReaderMemory cache_memory(const ContainerReader& container, const ReaderOptions& options);

  ~Reader() override;
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  const Grid& grid() const override;
  const ContainerMetadata& metadata() const { return container_->metadata(); }
  const ContainerReader& container() const { return *container_; }
  const ReaderOptions& options() const { return options_; }

  // SpaceView. REQUIRES: grid().contains(voxel).
  Status value_at(const Coord& voxel, float* value) const override;
  Status is_free_at(const Coord& voxel, bool* free) const override;

  // The voxel nearest to `deg` (grid().rank() angles in degrees).
  Status voxel(std::span<const double> deg, Coord* voxel) const;
  // The field at `deg`, by nearest sample or multilinear interpolation (see Interpolation).
  Status value(std::span<const double> deg, Interpolation interpolation, float* value) const;
  // Whether the voxel nearest to `deg` is free.
  Status is_free(std::span<const double> deg, bool* free) const;

  // The voxels of `box` into dense arrays. kInvalidArgument when the box is empty or leaves the
  // grid, or a span's size is not box.voxels(rank).
  Status read_box(const IndexBox& box, std::span<float> field, std::span<uint8_t> forbidden) const;
  // The same into *out, resizing its arrays.
  Status region(const IndexBox& box, Region* out) const;
  // Every voxel whose angles lie in [lo_deg, hi_deg] on each axis.
  Status region(std::span<const double> lo_deg, std::span<const double> hi_deg, Region* out) const;
  // The voxels within `radius` index steps on every axis (a box of edge 2 radius + 1, cut at the
  // grid's edges) of the voxel nearest to `deg`.
  Status neighbourhood(std::span<const double> deg, int64_t radius, Region* out) const;

  ReaderStats stats() const;
  // The bytes the cache holds decoded blocks in (the budget rounded to whole blocks).
  size_t cache_bytes() const;

 private:
  struct Caches;  // the field and mask block caches
  Reader(std::unique_ptr<ContainerReader> container, ReaderOptions options, std::unique_ptr<Caches> caches);

  std::unique_ptr<ContainerReader> container_;
  ReaderOptions options_;
  std::unique_ptr<Caches> caches_;
};

}  // namespace cspz
