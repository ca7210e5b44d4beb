// The HDF5 layout of doc/design.md: exact round trips, streaming by boxes, the attributes as an
// independent HDF5 read sees them, and the bad inputs a reader must reject.
#include <hdf5.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "../container/temp_dir.h"
#include "cspz/raw_io.h"
#include "h5_attribute.h"

namespace cspz {
namespace {

using testing::TempDir;

SampledSpace closed_form_space(std::vector<Axis> axes) {
  SampledSpace s;
  s.grid = Grid::make(std::move(axes)).value();
  s.info = {"effort", "N"};
  s.robot_json = R"({"joints":3,"name":"test"})";
  for (int64_t i = 0; i < s.grid.size(); ++i) {
    s.field.push_back(std::ldexp(static_cast<float>(i % 97) - 40.0f, -3));
    s.forbidden.push_back(static_cast<uint8_t>((i * 5) % 7 < 2));
  }
  return s;
}

// Writes an HDF5 file with the given datasets straight through the C API (no cspz code).
struct H5Dataset {
  const char* name;
  hid_t type;
  std::vector<hsize_t> dims;
  const void* data;
};
void write_h5(const std::string& path, const std::vector<H5Dataset>& sets) {
  const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  for (const auto& d : sets) {
    const hid_t sp = H5Screate_simple(static_cast<int>(d.dims.size()), d.dims.data(), nullptr);
    const hid_t ds = H5Dcreate2(f, d.name, d.type, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(ds, d.type, H5S_ALL, H5S_ALL, H5P_DEFAULT, d.data);
    H5Dclose(ds);
    H5Sclose(sp);
  }
  H5Fclose(f);
}

void expect_invalid(const std::string& path, const std::string& words, StatusCode code = StatusCode::kInvalidArgument) {
  const auto r = read_raw(path);
  ASSERT_FALSE(r.is_ok());
  EXPECT_EQ(r.status().code(), code) << r.status().to_string();
  EXPECT_NE(r.status().message().find(words), std::string::npos) << r.status().message();
}

TEST(RawHdf5, WholeRoundTripIsExact) {
  TempDir dir;
  const SampledSpace s = closed_form_space({{-90, 90, 7}, {-45, 45, 4}, {0, 0, 1}, {-30, 60, 5}});
  const std::string path = dir.file("s.h5");
  ASSERT_TRUE(write_raw(path, s).is_ok());
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"s.h5"});
  const SampledSpace back = read_raw(path).value();
  EXPECT_EQ(back.grid, s.grid);
  EXPECT_EQ(back.field, s.field);
  EXPECT_EQ(back.forbidden, s.forbidden);
  EXPECT_EQ(back.info.name, "effort");
  EXPECT_EQ(back.info.unit, "N");
  EXPECT_EQ(back.robot_json, s.robot_json);

  // the attributes as doc/design.md names them, read without cspz
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  int64_t samples[4] = {};
  const hid_t a = H5Aopen(f, "axis_samples", H5P_DEFAULT);
  ASSERT_GE(a, 0);
  H5Aread(a, H5T_NATIVE_INT64, samples);
  H5Aclose(a);
  EXPECT_EQ(samples[0], 7);
  EXPECT_EQ(samples[3], 5);
  double lo[4] = {};
  const hid_t b = H5Aopen(f, "axis_min_deg", H5P_DEFAULT);
  H5Aread(b, H5T_NATIVE_DOUBLE, lo);
  H5Aclose(b);
  EXPECT_EQ(lo[1], -45.0);
  const hid_t ds = H5Dopen2(f, "forbidden", H5P_DEFAULT);
  std::vector<uint8_t> mask(s.forbidden.size());
  H5Dread(ds, H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, mask.data());
  H5Dclose(ds);
  H5Fclose(f);
  EXPECT_EQ(mask, s.forbidden);
}

// field_defined_at_forbidden: written as the info says, read back, absent reads as false, and
// a value other than 0 or 1 is refused.
TEST(RawHdf5, FieldDefinedAtForbiddenAttribute) {
  TempDir dir;
  SampledSpace s = closed_form_space({{-90, 90, 3}, {-90, 90, 4}});
  for (const bool defined : {false, true}) {
    s.info.defined_at_forbidden = defined;
    const std::string path = dir.file(defined ? "defined.h5" : "undefined.h5");
    ASSERT_TRUE(write_raw(path, s).is_ok());
    EXPECT_EQ(read_raw(path).value().info.defined_at_forbidden, defined);
    EXPECT_EQ(testing::read_h5_int_attribute(path, "field_defined_at_forbidden"), defined ? 1 : 0);
  }
  write_h5(dir.file("absent.h5"), {{"field", H5T_NATIVE_FLOAT, {2, 3}, s.field.data()}});
  EXPECT_FALSE(read_raw(dir.file("absent.h5")).value().info.defined_at_forbidden);
  // A scalar attribute, as h5py writes f.attrs["field_defined_at_forbidden"] = 2.
  const hid_t f = H5Fopen(dir.file("absent.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  const hid_t sp = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(f, "field_defined_at_forbidden", H5T_STD_I64LE, sp, H5P_DEFAULT, H5P_DEFAULT);
  const int64_t two = 2;
  H5Awrite(a, H5T_NATIVE_INT64, &two);
  H5Aclose(a);
  H5Sclose(sp);
  H5Fclose(f);
  expect_invalid(dir.file("absent.h5"), "field_defined_at_forbidden must be one integer, 0 or 1");
}

TEST(RawHdf5, StreamedBoxesMatchTheWhole) {
  TempDir dir;
  const SampledSpace s = closed_form_space(
      {{-90, 90, 5}, {-90, 90, 4}, {-90, 90, 3}, {-90, 90, 3}, {-90, 90, 2}, {-90, 90, 3}, {-90, 90, 2}});
  const BlockTiling tiling = BlockTiling::make(s.grid, std::vector<int64_t>{2}).value();
  const std::string path = dir.file("seven.h5");
  {
    auto w = RawWriter::create(path, s.grid, s.info, s.robot_json).value();
    for (int64_t b = tiling.block_count() - 1; b >= 0; --b) {  // any order
      const IndexBox box = tiling.block_box(b);
      std::vector<float> f(static_cast<size_t>(box.voxels(7)));
      std::vector<uint8_t> m(f.size());
      copy_box_out(s.grid, box, s.field.data(), f.data());
      copy_box_out(s.grid, box, s.forbidden.data(), m.data());
      ASSERT_TRUE(w->write_box(box, f, m).is_ok());
    }
    EXPECT_EQ(dir.entries().size(), 1u);  // only the temporary
    EXPECT_NE(dir.entries()[0], "seven.h5");
    ASSERT_TRUE(w->commit().is_ok());
  }
  auto r = RawReader::open(path).value();
  EXPECT_EQ(r->grid(), s.grid);
  std::mt19937 rng(3);
  for (int trial = 0; trial < 30; ++trial) {
    IndexBox box;
    for (int a = 0; a < 7; ++a) {
      box.lo[a] = std::uniform_int_distribution<int64_t>(0, s.grid.shape()[a] - 1)(rng);
      box.hi[a] = std::uniform_int_distribution<int64_t>(box.lo[a] + 1, s.grid.shape()[a])(rng);
    }
    std::vector<float> f(static_cast<size_t>(box.voxels(7))), want_f(f.size());
    std::vector<uint8_t> m(f.size()), want_m(f.size());
    ASSERT_TRUE(r->read_box(box, f, m).is_ok());
    copy_box_out(s.grid, box, s.field.data(), want_f.data());
    copy_box_out(s.grid, box, s.forbidden.data(), want_m.data());
    EXPECT_EQ(f, want_f);
    EXPECT_EQ(m, want_m);
  }
  std::vector<float> f(2);
  std::vector<uint8_t> m(2);
  IndexBox outside = s.grid.whole();
  outside.hi[0] = 6;
  EXPECT_EQ(r->read_box(outside, f, m).code(), StatusCode::kInvalidArgument);
}

TEST(RawHdf5, UncommittedWriterLeavesNothing) {
  TempDir dir;
  const SampledSpace s = closed_form_space({{-90, 90, 3}});
  {
    auto w = RawWriter::create(dir.file("x.h5"), s.grid, s.info, "").value();
    ASSERT_TRUE(w->write_box(s.grid.whole(), s.field, s.forbidden).is_ok());
  }
  EXPECT_TRUE(dir.entries().empty());
}

TEST(RawHdf5, DefaultsForAMinimalFile) {
  TempDir dir;
  const std::vector<double> field{1.5, -2.25, 3, 4, 5, 6};  // float64: read as float32
  write_h5(dir.file("min.h5"), {{"field", H5T_NATIVE_DOUBLE, {2, 3}, field.data()}});
  const SampledSpace s = read_raw(dir.file("min.h5")).value();
  EXPECT_EQ(s.field, (std::vector<float>{1.5f, -2.25f, 3, 4, 5, 6}));
  EXPECT_EQ(s.forbidden, std::vector<uint8_t>(6, 0));
  EXPECT_EQ(s.grid.axis(1), (Axis{-90, 90, 3}));
  EXPECT_TRUE(s.robot_json.empty());
}

TEST(RawHdf5, BadInputs) {
  TempDir dir;
  expect_invalid(dir.file("absent.h5"), "absent.h5", StatusCode::kNotFound);
  expect_invalid(dir.file(""), "is a directory");
  testing::write_file_bytes(dir.file("text.h5"), {'h', 'i'});
  expect_invalid(dir.file("text.h5"), "not an HDF5 file");

  const std::vector<float> f6{0, 1, 2, 3, 4, 5};
  write_h5(dir.file("nofield.h5"), {{"other", H5T_NATIVE_FLOAT, {6}, f6.data()}});
  expect_invalid(dir.file("nofield.h5"), "no dataset /field");

  const std::vector<uint8_t> m6(6, 0);
  write_h5(dir.file("shape.h5"),
           {{"field", H5T_NATIVE_FLOAT, {2, 3}, f6.data()}, {"forbidden", H5T_NATIVE_UINT8, {3, 2}, m6.data()}});
  expect_invalid(dir.file("shape.h5"), "/forbidden has shape [3, 2], /field [2, 3]");

  const std::vector<int32_t> i6(6, 1);
  write_h5(dir.file("intfield.h5"), {{"field", H5T_NATIVE_INT32, {6}, i6.data()}});
  expect_invalid(dir.file("intfield.h5"), "not a float dataset");

  const std::vector<float> f512(512, 1.0f);
  write_h5(dir.file("rank9.h5"), {{"field", H5T_NATIVE_FLOAT, std::vector<hsize_t>(9, 2), f512.data()}});
  expect_invalid(dir.file("rank9.h5"), "rank 9");

  std::vector<float> nan_free = f6;
  nan_free[4] = NAN;
  std::vector<uint8_t> mask{0, 0, 0, 0, 0, 1};
  write_h5(dir.file("nan.h5"), {{"field", H5T_NATIVE_FLOAT, {2, 3}, nan_free.data()},
                                {"forbidden", H5T_NATIVE_UINT8, {2, 3}, mask.data()}});
  expect_invalid(dir.file("nan.h5"), "NaN at voxel [1, 1]");
  nan_free[4] = 0;
  nan_free[5] = INFINITY;  // forbidden: accepted
  write_h5(dir.file("inf.h5"), {{"field", H5T_NATIVE_FLOAT, {2, 3}, nan_free.data()},
                                {"forbidden", H5T_NATIVE_UINT8, {2, 3}, mask.data()}});
  EXPECT_TRUE(read_raw(dir.file("inf.h5")).is_ok());
  mask[5] = 0;
  write_h5(dir.file("inf2.h5"), {{"field", H5T_NATIVE_FLOAT, {2, 3}, nan_free.data()},
                                 {"forbidden", H5T_NATIVE_UINT8, {2, 3}, mask.data()}});
  expect_invalid(dir.file("inf2.h5"), "infinite at voxel [1, 2]");
  mask[5] = 2;
  write_h5(dir.file("mask2.h5"),
           {{"field", H5T_NATIVE_FLOAT, {2, 3}, f6.data()}, {"forbidden", H5T_NATIVE_UINT8, {2, 3}, mask.data()}});
  expect_invalid(dir.file("mask2.h5"), "mask value 2");
  // HDF5 would clip -1 to 0 (free) and 300 to 255 on the way to uint8: both are refused.
  for (const int16_t bad : {int16_t{-1}, int16_t{300}}) {
    const std::vector<int16_t> wide{0, 1, 0, bad, 1, 0};
    write_h5(dir.file("wide.h5"),
             {{"field", H5T_NATIVE_FLOAT, {2, 3}, f6.data()}, {"forbidden", H5T_NATIVE_INT16, {2, 3}, wide.data()}});
    expect_invalid(dir.file("wide.h5"), "/forbidden holds a value outside 0..255");
  }
  const std::vector<int16_t> wide_ok{0, 1, 0, 1, 1, 0};
  write_h5(dir.file("wide_ok.h5"),
           {{"field", H5T_NATIVE_FLOAT, {2, 3}, f6.data()}, {"forbidden", H5T_NATIVE_INT16, {2, 3}, wide_ok.data()}});
  const auto wide_space = read_raw(dir.file("wide_ok.h5"));
  ASSERT_TRUE(wide_space.is_ok()) << wide_space.status().to_string();
  EXPECT_EQ(wide_space->forbidden, (std::vector<uint8_t>{0, 1, 0, 1, 1, 0}));
  const std::vector<double> huge{0, 1, 1e300, 3, 4, 5};
  write_h5(dir.file("huge.h5"), {{"field", H5T_NATIVE_DOUBLE, {2, 3}, huge.data()}});
  expect_invalid(dir.file("huge.h5"), "/field holds a value outside float32's range");

  const SampledSpace s = closed_form_space({{-90, 90, 3}});
  EXPECT_EQ(RawWriter::create(dir.file("nowhere/x.h5"), s.grid, s.info, "").status().code(), StatusCode::kNotFound);
}

}  // namespace
}  // namespace cspz
