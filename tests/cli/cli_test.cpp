// The command line as a user meets it: pack, info, verify and decompress end to end, exit codes,
// one-line messages that name the problem, and no output file left behind by a failure.
#include <hdf5.h>

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "../container/temp_dir.h"
#include "cspz/raw_io.h"
#include "run_tool.h"

namespace cspz {
namespace {

using testing::run_tool;
using testing::TempDir;

SampledSpace cli_space() {
  SampledSpace s;
  s.grid = Grid::make({{-90, 90, 7}, {-60, 60, 5}, {0, 90, 4}, {-10, 10, 3}}).value();
  s.info = {"tau1", "N m"};
  s.robot_json = R"({"links":4})";
  for (int64_t i = 0; i < s.grid.size(); ++i) {
    const Coord c = s.grid.voxel_of(i);
    s.forbidden.push_back(static_cast<uint8_t>((c[0] * 3 + c[1] + c[2] * c[3]) % 5 == 0));
    s.field.push_back(s.forbidden.back() ? NAN : std::ldexp(static_cast<float>(c[0] - 2 * c[1] + 5 * c[2] - c[3]), -4));
  }
  return s;
}

void expect_one_line_error(const testing::ToolRun& run, int code, const std::string& words) {
  EXPECT_EQ(run.exit_code, code) << run.err;
  EXPECT_NE(run.err.find(words), std::string::npos) << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  EXPECT_TRUE(run.out.empty()) << run.out;
}

// Writes an HDF5 file with the given float field and uint8 mask straight through the C API.
void write_h5(const std::string& path, std::vector<hsize_t> field_dims, const std::vector<float>& field,
              std::vector<hsize_t> mask_dims, const std::vector<uint8_t>& mask) {
  const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  auto put = [&](const char* name, const std::vector<hsize_t>& dims, hid_t type, const void* data) {
    const hid_t sp = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
    const hid_t ds = H5Dcreate2(f, name, type, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
    H5Dclose(ds);
    H5Sclose(sp);
  };
  if (!field_dims.empty()) put("field", field_dims, H5T_NATIVE_FLOAT, field.data());
  if (!mask_dims.empty()) put("forbidden", mask_dims, H5T_NATIVE_UINT8, mask.data());
  H5Fclose(f);
}

void expect_same_arrays(const SampledSpace& got, const SampledSpace& want) {
  EXPECT_EQ(got.grid, want.grid);
  EXPECT_EQ(got.forbidden, want.forbidden);
  ASSERT_EQ(got.field.size(), want.field.size());
  for (size_t i = 0; i < got.field.size(); ++i) {
    if (std::isnan(want.field[i])) {
      EXPECT_TRUE(std::isnan(got.field[i])) << i;
    } else {
      EXPECT_EQ(got.field[i], want.field[i]) << i;
    }
  }
}

TEST(Cli, PackInfoVerifyDecompressGiveBackTheInput) {
  TempDir dir;
  const SampledSpace s = cli_space();
  ASSERT_TRUE(write_raw(dir.file("raw.h5"), s).is_ok());
  for (const std::string block : {"3", "2,5,4,1", "7"}) {
    const auto pack =
        run_tool({"pack", dir.file("raw.h5"), "-o", dir.file("s.cspz"), "--block", block, "--mask-block", "4"});
    ASSERT_EQ(pack.exit_code, 0) << pack.err;
    const auto info = run_tool({"info", dir.file("s.cspz"), "--json"});
    ASSERT_EQ(info.exit_code, 0) << info.err;
    const auto j = nlohmann::json::parse(info.out);
    EXPECT_EQ(j["rank"], 4);
    EXPECT_EQ(j["axes"][1]["min_deg"], -60.0);
    EXPECT_EQ(j["axes"][2]["samples"], 4);
    EXPECT_EQ(j["field_codec"], "raw");
    EXPECT_EQ(j["field_bytes"], 4 * s.grid.size());
    EXPECT_DOUBLE_EQ(j["forbidden_fraction"].get<double>(), s.forbidden_fraction());
    EXPECT_EQ(j["total_bytes"], testing::read_file_bytes(dir.file("s.cspz")).size());
    EXPECT_EQ(run_tool({"info", dir.file("s.cspz")}).exit_code, 0);
    const auto verify = run_tool({"verify", dir.file("s.cspz")});
    EXPECT_EQ(verify.exit_code, 0) << verify.err;

    ASSERT_EQ(run_tool({"decompress", dir.file("s.cspz"), "-o", dir.file("back.h5")}).exit_code, 0);
    const SampledSpace h5 = read_raw(dir.file("back.h5")).value();
    expect_same_arrays(h5, s);
    EXPECT_EQ(h5.robot_json, s.robot_json);
    EXPECT_EQ(h5.info.name, "tau1");
    ASSERT_EQ(run_tool({"decompress", dir.file("s.cspz"), "-o", dir.file("back.npy")}).exit_code, 0);
    expect_same_arrays(read_npy(dir.file("back.npy")).value(), s);
  }
  // .npy in, .npy out
  ASSERT_EQ(run_tool({"pack", dir.file("back.npy"), "-o", dir.file("n.cspz")}).exit_code, 0);
  ASSERT_EQ(run_tool({"decompress", dir.file("n.cspz"), "-o", dir.file("again.npy")}).exit_code, 0);
  EXPECT_EQ(testing::read_file_bytes(dir.file("again.npy")), testing::read_file_bytes(dir.file("back.npy")));
  EXPECT_EQ(testing::read_file_bytes(dir.file("again.mask.npy")), testing::read_file_bytes(dir.file("back.mask.npy")));
}

TEST(Cli, VerifyNamesTheFirstBadBlock) {
  TempDir dir;
  ASSERT_TRUE(write_raw(dir.file("raw.h5"), cli_space()).is_ok());
  ASSERT_EQ(run_tool({"pack", dir.file("raw.h5"), "-o", dir.file("s.cspz"), "--block", "4"}).exit_code, 0);
  auto bytes = testing::read_file_bytes(dir.file("s.cspz"));
  bytes[32 + 4 * 64 + 1] ^= 0x10;  // inside field block 1 (block 0 is 4x4x4x3 = 192 voxels: bytes 32..800)
  bytes[900] ^= 0x01;
  testing::write_file_bytes(dir.file("bad.cspz"), bytes);
  const auto run = run_tool({"verify", dir.file("bad.cspz")});
  expect_one_line_error(run, 1, "field block 0 at byte 32: checksum mismatch");
}

TEST(Cli, BadInputsExit2WithOneLineAndLeaveNothing) {
  TempDir dir;
  const std::vector<float> f6{0, 1, 2, 3, 4, 5};
  const std::vector<uint8_t> m6{0, 0, 0, 0, 0, 1};
  write_h5(dir.file("nofield.h5"), {}, {}, {6}, m6);
  write_h5(dir.file("shape.h5"), {2, 3}, f6, {3, 2}, m6);
  std::vector<float> nan6 = f6;
  nan6[2] = NAN;
  write_h5(dir.file("nan.h5"), {2, 3}, nan6, {2, 3}, m6);
  std::vector<float> inf6 = f6;
  inf6[5] = -INFINITY;  // at the forbidden voxel: accepted
  write_h5(dir.file("inf_forbidden.h5"), {2, 3}, inf6, {2, 3}, m6);
  write_h5(dir.file("rank9.h5"), std::vector<hsize_t>(9, 2), std::vector<float>(512, 1), {}, {});
  std::filesystem::create_directories(dir.file("folder.h5"));
  const auto before = dir.entries();

  struct Case {
    std::vector<std::string> args;
    std::string words;
  };
  const std::vector<Case> cases{
      {{"pack", dir.file("absent.h5"), "-o", dir.file("o.cspz")}, "absent.h5: No such file"},
      {{"pack", dir.file("folder.h5"), "-o", dir.file("o.cspz")}, "is a directory"},
      {{"pack", dir.file("nofield.h5"), "-o", dir.file("o.cspz")}, "no dataset /field"},
      {{"pack", dir.file("shape.h5"), "-o", dir.file("o.cspz")}, "/forbidden has shape [3, 2], /field [2, 3]"},
      {{"pack", dir.file("nan.h5"), "-o", dir.file("o.cspz"), "--block", "1"}, "NaN at voxel [0, 2]"},
      {{"pack", dir.file("rank9.h5"), "-o", dir.file("o.cspz")}, "rank 9"},
      {{"pack", dir.file("inf_forbidden.h5"), "-o", dir.file("o.cspz"), "--block", "0"}, "--block"},
      {{"pack", dir.file("inf_forbidden.h5"), "-o", dir.file("o.cspz"), "--block", "1,2,3"}, "--block needs 1 or 2"},
      {{"pack", dir.file("inf_forbidden.h5"), "-o", dir.file("folder.h5")}, "is a directory"},
      {{"pack", dir.file("inf_forbidden.h5"), "-o", dir.file("nowhere/o.cspz")}, "nowhere"},
      {{"info", dir.file("absent.cspz")}, "No such file"},
      {{"info", dir.file("folder.h5")}, "is a directory"},
      {{"info", dir.file("nan.h5")}, "is an HDF5 file"},
      {{"verify", dir.file("absent.cspz")}, "No such file"},
      {{"decompress", dir.file("absent.cspz"), "-o", dir.file("o.h5")}, "No such file"},
      {{"decompress", dir.file("nan.h5"), "-o", dir.file("o.h5")}, "wrong magic"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.args[0] + " " + c.args[1]);
    expect_one_line_error(run_tool(c.args), 2, c.words);
    EXPECT_EQ(dir.entries(), before);  // no output, no temporary
  }
  // usage errors: a missing argument, an unknown flag
  EXPECT_EQ(run_tool({"pack", dir.file("nan.h5")}).exit_code, 2);
  EXPECT_EQ(run_tool({"info", "--frobnicate", dir.file("x")}).exit_code, 2);

  // the forbidden voxel's infinity is accepted, and decompressing onto a directory fails cleanly
  ASSERT_EQ(run_tool({"pack", dir.file("inf_forbidden.h5"), "-o", dir.file("ok.cspz")}).exit_code, 0);
  const auto after_pack = dir.entries();
  expect_one_line_error(run_tool({"decompress", dir.file("ok.cspz"), "-o", dir.file("folder.h5")}), 2,
                        "is a directory");
  expect_one_line_error(run_tool({"decompress", dir.file("ok.cspz"), "-o", dir.file("folder.h5/../nowhere/x.npy")}), 2,
                        "nowhere");
  EXPECT_EQ(dir.entries(), after_pack);
}

TEST(Cli, HelpOnEverySubcommand) {
  for (const char* sub : {"pack", "decompress", "info", "verify"}) {
    const auto run = run_tool({sub, "--help"});
    EXPECT_EQ(run.exit_code, 0) << sub;
    EXPECT_NE(run.out.find("Usage"), std::string::npos) << sub;
  }
  const auto version = run_tool({"--version"});
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_NE(version.out.find("cspz"), std::string::npos);
}

}  // namespace
}  // namespace cspz
