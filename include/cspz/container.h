// The .cspz container (doc/format.md): a header, the blocks of two sections (the field and the
// mask) in any interleaving, a JSON metadata section written at commit time, a block index with
// a checksum per block, and a fixed footer that locates the metadata and the index.
//
// The container does not look inside blocks: codecs (cspz/codec.h) give them meaning.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "cspz/field.h"
#include "cspz/file.h"
#include "cspz/grid.h"
#include "cspz/status.h"

namespace cspz {

inline constexpr uint32_t kFormatVersion = 1;

enum class Section : uint8_t { kField = 0, kMask = 1 };
inline constexpr std::array<Section, 2> kSections{Section::kField, Section::kMask};
const char* section_name(Section s);  // "field", "mask"

// How one section is cut and coded.
struct SectionLayout {
  std::string codec;                // the codec's name, e.g. "raw"
  uint32_t codec_id = 0;            // per section; 0 is never a valid id
  std::vector<int64_t> block_edge;  // one edge per axis
  std::string params = "{}";        // the codec's own parameters: a JSON object's text
};

// What the metadata section holds.
struct ContainerMetadata {
  Grid grid;
  FieldInfo info;
  std::string robot_json;  // empty when unknown; otherwise a JSON value
  double forbidden_fraction = 0.0;
  std::string tool_version;               // the writer's; ContainerWriter fills it in when empty
  std::array<SectionLayout, 2> sections;  // indexed by Section

  SectionLayout& section(Section s) { return sections[static_cast<size_t>(s)]; }
  const SectionLayout& section(Section s) const { return sections[static_cast<size_t>(s)]; }

  // The JSON text of doc/format.md. Fails when robot_json is not JSON.
  Result<std::string> to_json() const;
  // Parses and checks the keys, their types, the grid and the block edges.
  static Result<ContainerMetadata> from_json(std::string_view text);
  // The tiling of a section. REQUIRES: the metadata passed from_json or ContainerWriter::commit.
  Result<BlockTiling> tiling(Section s) const;
};

// The grid's axes as the metadata writes them, JSON text:
// [{"min_deg": -90.0, "max_deg": 90.0, "samples": 19}, ...].
std::string axes_json(const Grid& grid);

// One block's place in the file.
struct BlockEntry {
  uint64_t offset = 0;
  uint64_t size = 0;
  uint64_t checksum = 0;  // XXH64, seed 0
};

class ContainerWriter {
 public:
  // Writes to `path` through an AtomicFileWriter: nothing appears there until commit().
  static Result<std::unique_ptr<ContainerWriter>> create(const std::string& path);
  // Writes to any AppendFile (a MemoryAppendFile in tests).
  static Result<std::unique_ptr<ContainerWriter>> create(std::unique_ptr<AppendFile> out);

  // Appends block `block` of section `s`.
  // REQUIRES: each section's blocks come in order 0, 1, 2, ... (sections may interleave).
  Status append_block(Section s, int64_t block, std::span<const uint8_t> bytes);
  // Blocks appended to section s so far.
  int64_t blocks_written(Section s) const { return static_cast<int64_t>(entries_[static_cast<size_t>(s)].size()); }

  // Writes metadata, index and footer and makes the file visible. Each section must hold no
  // block or every block of its tiling. After a failed commit the file is not written.
  Status commit(const ContainerMetadata& metadata);

  explicit ContainerWriter(std::unique_ptr<AppendFile> out);

 private:
  std::unique_ptr<AppendFile> out_;
  std::array<std::vector<BlockEntry>, 2> entries_;
  bool committed_ = false;
};

class ContainerReader {
 public:
  // Checks header, footer, index and metadata (and their checksums) once; block checksums are
  // checked as blocks are read, or all at once by verify().
  static Result<std::unique_ptr<ContainerReader>> open(std::shared_ptr<RandomAccessFile> file);
  // Opens a file on disk (PosixFile).
  static Result<std::unique_ptr<ContainerReader>> open(const std::string& path);

  const ContainerMetadata& metadata() const { return metadata_; }
  const RandomAccessFile& file() const { return *file_; }
  const BlockTiling& tiling(Section s) const { return tilings_[static_cast<size_t>(s)]; }
  uint32_t codec_id(Section s) const { return metadata_.section(s).codec_id; }
  // False for a section that stores no block (its codec needs none).
  bool stores_blocks(Section s) const { return !entries_[static_cast<size_t>(s)].empty(); }
  // REQUIRES: stores_blocks(s) and 0 <= block < tiling(s).block_count().
  const BlockEntry& entry(Section s, int64_t block) const {
    return entries_[static_cast<size_t>(s)][static_cast<size_t>(block)];
  }
  // The bytes of all of a section's blocks.
  uint64_t section_bytes(Section s) const { return section_bytes_[static_cast<size_t>(s)]; }
  // The largest block of a section: the scratch read_block needs.
  uint64_t max_block_bytes(Section s) const { return max_block_bytes_[static_cast<size_t>(s)]; }

  // Reads block `block` of section s and checks its checksum. *bytes views the file's memory or
  // `scratch`; a section that stores no block gives an empty view.
  // REQUIRES: scratch holds max_block_bytes(s) bytes unless file().reads_in_place().
  // Does not allocate on success.
  Status read_block(Section s, int64_t block, uint8_t* scratch, std::span<const uint8_t>* bytes) const;

  // Reads every block and checks its checksum; the error names the first bad block.
  Status verify() const;

  ContainerReader() = default;

 private:
  std::shared_ptr<RandomAccessFile> file_;
  ContainerMetadata metadata_;
  std::array<BlockTiling, 2> tilings_;
  std::array<std::vector<BlockEntry>, 2> entries_;
  std::array<uint64_t, 2> section_bytes_{};
  std::array<uint64_t, 2> max_block_bytes_{};

  friend class ContainerOpener;
};

}  // namespace cspz
