// Every single-byte corruption and every truncation of a small container is rejected by open or
// verify with a message, or decodes to exactly the original (never a silent difference).
#include <gtest/gtest.h>

#include "cspz/box_decoder.h"
#include "cspz/container.h"
#include "cspz/raw_pack.h"

namespace cspz {
namespace {

SampledSpace tiny_space() {
  SampledSpace s;
  s.grid = Grid::make({{-10, 10, 3}, {0, 30, 4}, {5, 5, 1}}).value();
  s.robot_json = R"({"name":"t"})";
  for (int64_t i = 0; i < s.grid.size(); ++i) {
    s.field.push_back(static_cast<float>(i) - 4.5f);
    s.forbidden.push_back(static_cast<uint8_t>(i % 4 == 1));
  }
  return s;
}

// Ok when the damaged bytes decode to exactly `original`; otherwise the first error met.
Status open_verify_decode(const std::vector<uint8_t>& bytes, const SampledSpace& original) {
  CSPZ_ASSIGN_OR_RETURN(auto r, ContainerReader::open(MemoryFile::borrowing(bytes, "c.cspz")));
  CSPZ_RETURN_IF_ERROR(r->verify());
  CSPZ_ASSIGN_OR_RETURN(const SampledSpace back, decode_space(*r));
  if (back.field != original.field || back.forbidden != original.forbidden || !(back.grid == original.grid)) {
    return Status::internal("decoded a damaged file to different values without an error");
  }
  return Status::ok();
}

TEST(Corruption, EveryFlippedByteAndEveryTruncation) {
  const SampledSpace s = tiny_space();
  std::vector<uint8_t> good;
  auto w = ContainerWriter::create(std::make_unique<MemoryAppendFile>(&good)).value();
  ASSERT_TRUE(pack_raw({s.grid, s.info, s.robot_json, {2, 3, 1}, {3, 2, 1}, ""}, box_source_of(s), *w).is_ok());
  ASSERT_TRUE(open_verify_decode(good, s).is_ok());
  size_t rejected = 0;
  for (size_t i = 0; i < good.size(); ++i) {
    for (const uint8_t mask : {uint8_t{0x01}, uint8_t{0x80}, uint8_t{0xff}}) {
      auto bad = good;
      bad[i] ^= mask;
      const Status st = open_verify_decode(bad, s);
      ASSERT_NE(st.code(), StatusCode::kInternal) << "byte " << i << ": " << st.message();
      if (!st.is_ok()) {
        ++rejected;
        EXPECT_FALSE(st.message().empty());
        EXPECT_NE(st.message().find("c.cspz"), std::string::npos) << st.message();
      }
    }
  }
  // every byte is under a checksum, so every flip is caught
  EXPECT_EQ(rejected, 3 * good.size());
  for (size_t n = 0; n < good.size(); ++n) {
    const std::vector<uint8_t> cut(good.begin(), good.begin() + static_cast<long>(n));
    const Status st = open_verify_decode(cut, s);
    EXPECT_EQ(st.code(), StatusCode::kCorruption) << "length " << n << ": " << st.to_string();
  }
}

}  // namespace
}  // namespace cspz
