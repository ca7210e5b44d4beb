// .npy in and out: the bytes numpy expects, hand-made numpy files read back, and bad inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "../container/temp_dir.h"
#include "cspz/raw_io.h"

namespace cspz {
namespace {

using testing::TempDir;

// An .npy file as numpy 1.x writes it: magic, version 1.0, header padded to 64 with '\n' last.
std::vector<uint8_t> npy_bytes(const std::string& dict, const std::vector<uint8_t>& data) {
  std::string h = dict;
  while ((10 + h.size() + 1) % 64 != 0) h += ' ';
  h += '\n';
  const std::string prefix{
      '\x93', 'N', 'U', 'M', 'P', 'Y', 1, 0, static_cast<char>(h.size()), static_cast<char>(h.size() >> 8)};
  const std::string head = prefix + h;
  std::vector<uint8_t> out(head.begin(), head.end());
  out.insert(out.end(), data.begin(), data.end());
  return out;
}

std::vector<uint8_t> f32_bytes(const std::vector<float>& v) {
  std::vector<uint8_t> out(v.size() * 4);
  std::memcpy(out.data(), v.data(), out.size());  // the test host is little-endian
  return out;
}

void expect_invalid(const std::string& path, const std::string& words) {
  const auto r = read_npy(path);
  ASSERT_FALSE(r.is_ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument) << r.status().to_string();
  EXPECT_NE(r.status().message().find(words), std::string::npos) << r.status().message();
}

TEST(Npy, RoundTripWithSidecars) {
  TempDir dir;
  SampledSpace s;
  s.grid = Grid::make({{-90, 90, 3}, {-10, 10, 2}, {0, 45, 4}}).value();
  s.robot_json = R"({"links":6})";
  s.info.defined_at_forbidden = true;
  for (int64_t i = 0; i < s.grid.size(); ++i) {
    s.field.push_back(static_cast<float>(i) / 8.0f);
    s.forbidden.push_back(static_cast<uint8_t>(i % 5 == 0));
  }
  ASSERT_TRUE(write_npy(dir.file("x.npy"), s).is_ok());
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"x.mask.npy", "x.meta.json", "x.npy"}));
  const auto bytes = testing::read_file_bytes(dir.file("x.npy"));
  const size_t header_len = bytes[8] | (size_t{bytes[9]} << 8);
  EXPECT_EQ((10 + header_len) % 64, 0u);
  const std::string header(bytes.begin() + 10, bytes.begin() + 10 + static_cast<long>(header_len));
  EXPECT_NE(header.find("'descr': '<f4'"), std::string::npos) << header;
  EXPECT_NE(header.find("'shape': (3, 2, 4)"), std::string::npos) << header;
  EXPECT_EQ(header.back(), '\n');
  EXPECT_EQ(bytes.size(), 10 + header_len + 4 * 24);
  const SampledSpace back = read_space(dir.file("x.npy")).value();
  EXPECT_EQ(back.grid, s.grid);
  EXPECT_EQ(back.field, s.field);
  EXPECT_EQ(back.forbidden, s.forbidden);
  EXPECT_EQ(back.robot_json, s.robot_json);
  EXPECT_TRUE(back.info.defined_at_forbidden);
}

TEST(Npy, NumpyFilesWithoutSidecars) {
  TempDir dir;
  testing::write_file_bytes(dir.file("f.npy"), npy_bytes("{'descr': '<f4', 'fortran_order': False, 'shape': (3,), }",
                                                         f32_bytes({1, NAN, 3})));
  testing::write_file_bytes(dir.file("f.mask.npy"),
                            npy_bytes("{'descr': '|b1', 'fortran_order': False, 'shape': (3,), }", {0, 1, 0}));
  const SampledSpace s = read_npy(dir.file("f.npy")).value();
  EXPECT_EQ(s.forbidden, (std::vector<uint8_t>{0, 1, 0}));  // NaN at the forbidden voxel: fine
  EXPECT_EQ(s.field[2], 3.0f);
  EXPECT_EQ(s.grid.axis(0), (Axis{-90, 90, 3}));
  testing::write_file_bytes(
      dir.file("g.npy"), npy_bytes("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 1), }", f32_bytes({1, 2})));
  EXPECT_EQ(read_npy(dir.file("g.npy")).value().forbidden, (std::vector<uint8_t>{0, 0}));  // no mask: all free
}

TEST(Npy, BadInputs) {
  TempDir dir;
  const auto f = [&](const std::string& name, const std::string& dict, const std::vector<uint8_t>& data) {
    testing::write_file_bytes(dir.file(name), npy_bytes(dict, data));
    return dir.file(name);
  };
  const auto three = f32_bytes({1, 2, 3});
  EXPECT_EQ(read_npy(dir.file("absent.npy")).status().code(), StatusCode::kNotFound);
  std::filesystem::create_directories(dir.file("d.npy"));
  expect_invalid(dir.file("d.npy"), "is a directory");
  expect_invalid(f("f8.npy", "{'descr': '<f8', 'fortran_order': False, 'shape': (3,), }", std::vector<uint8_t>(24)),
                 "float32");
  expect_invalid(f("fo.npy", "{'descr': '<f4', 'fortran_order': True, 'shape': (3,), }", three), "Fortran");
  expect_invalid(f("short.npy", "{'descr': '<f4', 'fortran_order': False, 'shape': (4,), }", three), "data bytes");
  expect_invalid(f("r9.npy", "{'descr': '<f4', 'fortran_order': False, 'shape': (1, 1, 1, 1, 1, 1, 1, 1, 3), }", three),
                 "rank 9");
  expect_invalid(f("r0.npy", "{'descr': '<f4', 'fortran_order': False, 'shape': (), }", f32_bytes({1})), "rank 0");
  f("m.npy", "{'descr': '<f4', 'fortran_order': False, 'shape': (3,), }", f32_bytes({1, INFINITY, 3}));
  expect_invalid(dir.file("m.npy"), "infinite at voxel [1]");
  f("m.mask.npy", "{'descr': '|u1', 'fortran_order': False, 'shape': (1, 3), }", {0, 0, 0});
  expect_invalid(dir.file("m.npy"), "shape differs");
  testing::write_file_bytes(dir.file("junk.npy"), {'n', 'o', 'p', 'e', 0, 0, 0, 0, 0, 0, 0});
  expect_invalid(dir.file("junk.npy"), "not an .npy file");
  EXPECT_EQ(write_npy(dir.file("x.h5"), SampledSpace{}).code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace cspz
