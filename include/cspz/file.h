// Files as cspz reads and writes them: random access for reading (from memory or from disk),
// append-then-commit for writing, so that an interrupted write never leaves a half-written file
// under the output name.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "cspz/status.h"

namespace cspz {

class RandomAccessFile {
 public:
  virtual ~RandomAccessFile() = default;

  // Reads the n bytes at `offset`. On success *result views them: either the file's own memory
  // (memory-backed and mapped files; valid as long as the file lives) or `scratch`.
  // REQUIRES: scratch holds n bytes, or the file reads in place (reads_in_place()).
  // A range past the end is kInvalidArgument; nothing is read then.
  virtual Status read(uint64_t offset, size_t n, std::span<const uint8_t>* result, uint8_t* scratch) const = 0;
  virtual uint64_t size() const = 0;
  // True when read() never touches scratch (it may then be null).
  virtual bool reads_in_place() const = 0;
  // The path, or a label for a file in memory; used in messages.
  virtual const std::string& name() const = 0;
};

// A file held in memory: a buffer the file owns, or one it borrows (which must outlive it).
class MemoryFile final : public RandomAccessFile {
 public:
  static std::shared_ptr<MemoryFile> owning(std::vector<uint8_t> bytes, std::string name = "<memory>");
  static std::shared_ptr<MemoryFile> borrowing(std::span<const uint8_t> bytes, std::string name = "<memory>");

  Status read(uint64_t offset, size_t n, std::span<const uint8_t>* result, uint8_t* scratch) const override;
  uint64_t size() const override { return view_.size(); }
  bool reads_in_place() const override { return true; }
  const std::string& name() const override { return name_; }

  MemoryFile(std::vector<uint8_t> owned, std::span<const uint8_t> view, std::string name);

 private:
  std::vector<uint8_t> owned_;
  std::span<const uint8_t> view_;
  std::string name_;
};

// A regular file on disk, mapped read-only into memory.
class PosixFile final : public RandomAccessFile {
 public:
  // kNotFound when the path does not exist, kInvalidArgument when it is not a regular file (a
  // directory, a device), kIOError when the system refuses to open or map it.
  static Result<std::shared_ptr<PosixFile>> open(const std::string& path);
  ~PosixFile() override;
  PosixFile(const PosixFile&) = delete;
  PosixFile& operator=(const PosixFile&) = delete;

  Status read(uint64_t offset, size_t n, std::span<const uint8_t>* result, uint8_t* scratch) const override;
  uint64_t size() const override { return size_; }
  bool reads_in_place() const override { return true; }
  const std::string& name() const override { return path_; }

  PosixFile(std::string path, const uint8_t* map, uint64_t size);

 private:
  std::string path_;
  const uint8_t* map_;  // null when size_ == 0
  uint64_t size_;
};

// Where a writer puts its bytes: appended in order, then made visible at once by commit().
class AppendFile {
 public:
  virtual ~AppendFile() = default;
  virtual Status append(std::span<const uint8_t> bytes) = 0;
  // Bytes appended so far.
  virtual uint64_t size() const = 0;
  // Makes the file visible under its name. REQUIRES: called at most once; no append after it.
  virtual Status commit() = 0;
};

// Appends to a vector in memory (for tests); commit() does nothing. The vector must outlive it.
class MemoryAppendFile final : public AppendFile {
 public:
  explicit MemoryAppendFile(std::vector<uint8_t>* out) : out_(out) {}
  Status append(std::span<const uint8_t> bytes) override;
  uint64_t size() const override { return out_->size(); }
  Status commit() override { return Status::ok(); }

 private:
  std::vector<uint8_t>* out_;
};

// Writes to a temporary file in the destination's folder; commit() flushes, fsyncs and renames
// it into place. Destroying an uncommitted writer removes the temporary file, so nothing is
// ever left half-written under the destination's name.
class AtomicFileWriter final : public AppendFile {
 public:
  // kInvalidArgument when `path` names a directory, kNotFound when its folder does not exist.
  static Result<std::unique_ptr<AtomicFileWriter>> create(const std::string& path);
  ~AtomicFileWriter() override;
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  Status append(std::span<const uint8_t> bytes) override;
  uint64_t size() const override { return size_; }
  Status commit() override;
  const std::string& temp_path() const { return temp_path_; }

  AtomicFileWriter(std::string path, std::string temp_path, int fd);

 private:
  Status write_all(std::span<const uint8_t> bytes);
  Status flush_buffer();

  std::string path_;
  std::string temp_path_;
  int fd_;  // -1 once closed
  bool committed_ = false;
  uint64_t size_ = 0;
  std::vector<uint8_t> buffer_;
};

}  // namespace cspz
