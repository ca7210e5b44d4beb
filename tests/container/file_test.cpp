// The file abstraction: reads in place, bounds, clear errors, and atomic writes that leave
// nothing behind unless committed.
#include "cspz/file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "temp_dir.h"

namespace cspz {
namespace {

namespace fs = std::filesystem;
using testing::read_file_bytes;
using testing::TempDir;

TEST(MemoryFile, ReadsInPlaceAndChecksBounds) {
  std::vector<uint8_t> bytes{1, 2, 3, 4, 5};
  auto f = MemoryFile::borrowing(bytes, "buf");
  std::span<const uint8_t> got;
  ASSERT_TRUE(f->read(1, 3, &got, nullptr).is_ok());
  EXPECT_EQ(got.data(), bytes.data() + 1);  // no copy
  EXPECT_EQ(got.size(), 3u);
  EXPECT_TRUE(f->read(5, 0, &got, nullptr).is_ok());
  const Status past = f->read(3, 3, &got, nullptr);
  EXPECT_EQ(past.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(past.message().find("buf"), std::string::npos) << past.message();
  EXPECT_FALSE(f->read(UINT64_MAX, 2, &got, nullptr).is_ok());  // offset + n overflows
}

TEST(MemoryFile, OwningKeepsItsBytes) {
  auto f = MemoryFile::owning({9, 8, 7});
  std::span<const uint8_t> got;
  ASSERT_TRUE(f->read(0, 3, &got, nullptr).is_ok());
  EXPECT_EQ(std::vector<uint8_t>(got.begin(), got.end()), (std::vector<uint8_t>{9, 8, 7}));
  EXPECT_EQ(f->size(), 3u);
}

TEST(AtomicFileWriter, CommitPublishesExactBytes) {
  TempDir dir;
  const std::string path = dir.file("out.bin");
  std::vector<uint8_t> expected;
  {
    auto w = AtomicFileWriter::create(path).value();
    for (int i = 0; i < 5; ++i) {
      std::vector<uint8_t> chunk(static_cast<size_t>(700000 * i + 3), static_cast<uint8_t>(i));
      ASSERT_TRUE(w->append(chunk).is_ok());
      expected.insert(expected.end(), chunk.begin(), chunk.end());
    }
    EXPECT_FALSE(fs::exists(path));  // invisible until committed
    EXPECT_EQ(w->size(), expected.size());
    ASSERT_TRUE(w->commit().is_ok());
  }
  EXPECT_EQ(read_file_bytes(path), expected);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.bin"});  // no temporary left
  auto f = PosixFile::open(path).value();
  std::span<const uint8_t> got;
  ASSERT_TRUE(f->read(0, expected.size(), &got, nullptr).is_ok());
  EXPECT_TRUE(std::equal(got.begin(), got.end(), expected.begin()));
}

TEST(AtomicFileWriter, UncommittedLeavesNothingAndKeepsTheOldFile) {
  TempDir dir;
  const std::string path = dir.file("out.bin");
  { std::ofstream(path) << "old"; }
  {
    auto w = AtomicFileWriter::create(path).value();
    ASSERT_TRUE(w->append(std::vector<uint8_t>(10, 1)).is_ok());
    EXPECT_TRUE(fs::exists(w->temp_path()));
  }
  EXPECT_EQ(read_file_bytes(path), (std::vector<uint8_t>{'o', 'l', 'd'}));
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.bin"});
}

TEST(AtomicFileWriter, RejectsDirectoriesAndMissingFolders) {
  TempDir dir;
  auto d = AtomicFileWriter::create(dir.file(""));
  EXPECT_EQ(d.status().code(), StatusCode::kInvalidArgument);
  fs::create_directories(dir.file("sub"));
  auto sub = AtomicFileWriter::create(dir.file("sub"));
  EXPECT_EQ(sub.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(sub.status().message().find("is a directory"), std::string::npos) << sub.status().message();
  auto missing = AtomicFileWriter::create(dir.file("nowhere/out.bin"));
  EXPECT_EQ(missing.status().code(), StatusCode::kNotFound);
}

TEST(PosixFile, ClearErrors) {
  TempDir dir;
  auto missing = PosixFile::open(dir.file("absent"));
  EXPECT_EQ(missing.status().code(), StatusCode::kNotFound);
  EXPECT_NE(missing.status().message().find("absent"), std::string::npos);
  auto folder = PosixFile::open(dir.file(""));
  EXPECT_EQ(folder.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(folder.status().message().find("is a directory"), std::string::npos) << folder.status().message();
  { std::ofstream(dir.file("empty")); }
  auto empty = PosixFile::open(dir.file("empty"));
  ASSERT_TRUE(empty.is_ok());
  EXPECT_EQ(empty.value()->size(), 0u);
  std::span<const uint8_t> got;
  EXPECT_TRUE(empty.value()->read(0, 0, &got, nullptr).is_ok());
  EXPECT_FALSE(empty.value()->read(0, 1, &got, nullptr).is_ok());
}

}  // namespace
}  // namespace cspz
