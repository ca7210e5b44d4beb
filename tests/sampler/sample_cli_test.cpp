// cspz sample and cspz robot from the outside: good runs read back through the raw HDF5 reader
// and compared with the library, with what compress makes of the file; bad input exits 2 with a
// clear message and writes nothing.
#include <hdf5.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "../cli/run_tool.h"
#include "../container/temp_dir.h"
#include "../rawio/h5_attribute.h"
#include "cspz/raw_io.h"
#include "cspz/robot.h"
#include "cspz/sampler.h"

namespace cspz {
namespace {

using testing::run_tool;
using testing::split_words;
using testing::ToolRun;

bool exists(const std::string& path) { return std::ifstream(path).good(); }

TEST(SampleCli, InchwormFileMatchesTheLibrary) {
  const testing::TempDir dir;
  const std::string out = dir.file("inchworm4.h5");
  const ToolRun r =
      run_tool(split_words("sample --robot inchworm --dof 4 --samples 7 --field max-torque --threads 2 -o " + out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto file = read_raw(out);
  ASSERT_TRUE(file.is_ok()) << file.status().to_string();
  InchwormParams p;
  p.links = 4;
  const auto model = make_inchworm(p, Scene::default_scene()).value();
  SampleOptions o;
  o.field = FieldKind::kMaxTorque;
  const SampledSpace expected = sample_in_memory(*model, Grid::make(model->default_axes(7)).value(), o).value();
  EXPECT_EQ(file->grid, expected.grid);
  EXPECT_EQ(file->field, expected.field);
  EXPECT_EQ(file->forbidden, expected.forbidden);
  EXPECT_EQ(file->info.name, "max-torque");
  EXPECT_EQ(robot_from_json(file->robot_json).value()->to_json(), model->to_json());
}

// The sampled torque is defined at forbidden voxels, and the raw file says so: compress then
// codes those values as they are (--fill keep) by default. A file without the attribute keeps
// the biharmonic default, and an explicit --fill wins.
TEST(SampleCli, RawFileSaysTheFieldIsDefinedAtForbiddenVoxels) {
  const testing::TempDir dir;
  const std::string raw = dir.file("raw.h5"), bare = dir.file("bare.h5");
  ASSERT_EQ(run_tool(split_words("sample --robot inchworm --dof 3 --samples 9 -o " + raw)).exit_code, 0);
  EXPECT_EQ(testing::read_h5_int_attribute(raw, "field_defined_at_forbidden"), 1);

  // The same file without the attribute.
  testing::write_file_bytes(bare, testing::read_file_bytes(raw));
  const hid_t g = H5Fopen(bare.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(H5Adelete(g, "field_defined_at_forbidden"), 0);
  H5Fclose(g);
  ASSERT_FALSE(read_raw(bare).value().info.defined_at_forbidden);

  // DCT blocks of edge 4: mixed blocks, where the fill changes the bytes.
  auto compress = [&](const std::string& in, const std::string& name, const std::string& fill) {
    const std::string out = dir.file(name);
    const ToolRun r = run_tool(
        split_words("compress " + in + " --max-error 1e-3 --field-codec dct --block 4 -o " + out + " " + fill));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return testing::read_file_bytes(out);
  };
  const std::vector<uint8_t> by_default = compress(raw, "default.cspz", "");
  EXPECT_EQ(by_default, compress(raw, "keep.cspz", "--fill keep"));
  const std::vector<uint8_t> biharmonic = compress(raw, "biharmonic.cspz", "--fill biharmonic");
  EXPECT_NE(by_default, biharmonic);
  EXPECT_EQ(compress(bare, "bare.cspz", ""), biharmonic);
  EXPECT_EQ(compress(bare, "bare_keep.cspz", "--fill keep"), by_default);
}

TEST(SampleCli, StepKeepsBothEnds) {
  const testing::TempDir dir;
  const std::string out = dir.file("step.h5");
  const ToolRun r = run_tool(split_words("sample --robot inchworm --dof 3 --step 40 -o " + out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto file = read_raw(out);
  ASSERT_TRUE(file.is_ok()) << file.status().to_string();
  EXPECT_EQ(file->grid.axis(0).samples, 6);  // ceil(180 / 40) + 1
  EXPECT_EQ(file->grid.axis(0).max_deg, 90);
}

TEST(SampleCli, InchwormUrdfThroughTheCliMatchesTheBuiltIn) {
  const testing::TempDir dir;
  const std::string urdf = dir.file("inchworm3.urdf"), a = dir.file("builtin.h5"), b = dir.file("urdf.h5");
  // A URDF robot has no obstacles unless --scene gives them: here the inchworm's.
  const std::string scene = dir.file("truss.json");
  std::ofstream(scene) << Scene::default_scene().to_json();
  ASSERT_EQ(run_tool(split_words("robot inchworm --dof 3 --urdf " + urdf)).exit_code, 0);
  ASSERT_EQ(run_tool(split_words("sample --robot inchworm --dof 3 --samples 9 -o " + a)).exit_code, 0);
  const ToolRun r = run_tool(
      split_words("sample --urdf " + urdf + " --base foot --tip free_foot --samples 9 --scene " + scene + " -o " + b));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto fa = read_raw(a), fb = read_raw(b);
  ASSERT_TRUE(fa.is_ok() && fb.is_ok());
  EXPECT_EQ(fa->grid, fb->grid);
  EXPECT_EQ(fa->forbidden, fb->forbidden);
  for (size_t i = 0; i < fa->field.size(); ++i) ASSERT_NEAR(fa->field[i], fb->field[i], 1e-6) << i;
}

TEST(SampleCli, BadInputExitsTwoAndWritesNothing) {
  const testing::TempDir dir;
  const std::string out = dir.file("bad.h5");
  const std::string urdf = dir.file("bad_inchworm.urdf");
  ASSERT_EQ(run_tool(split_words("robot inchworm --dof 3 --urdf " + urdf)).exit_code, 0);
  std::string text;
  {
    std::stringstream s;
    s << std::ifstream(urdf).rdbuf();
    text = s.str();
  }
  auto variant = [&](const std::string& name, const std::string& from, const std::string& to) {
    std::string t = text;
    t.replace(t.find(from), from.size(), to);
    const std::string path = dir.file(name);
    std::ofstream(path) << t;
    return path;
  };
  const std::string prismatic =
      variant("prismatic.urdf", "name=\"joint_2\" type=\"revolute\"", "name=\"joint_2\" type=\"prismatic\"");
  const std::string mesh = variant("mesh.urdf", "<sphere radius=\"0.015\"/>", "<mesh filename=\"link.stl\"/>");
  const std::string bad_scene = dir.file("bad_scene.json");
  std::ofstream(bad_scene) << R"({"boxes": [{"x": [0, 1]}]})";
  const std::pair<std::string, std::string> cases[] = {
      {"sample --robot inchworm --dof 9", "--dof 9"},
      {"sample --robot inchworm --dof 3 --samples 1", "--samples 1"},
      {"sample --robot inchworm --dof 3 --scene /nonexistent/scene.json", "/nonexistent/scene.json"},
      {"sample --robot inchworm --dof 3 --scene " + bad_scene, "\"y\""},
      {"sample --robot inchworm --dof 3 --field torque", "torque"},
      {"sample --robot snake", "inchworm"},
      {"sample --robot inchworm --urdf " + urdf, "exactly one"},
      {"sample --urdf " + urdf + " --base foot --tip hand", "hand"},
      {"sample --urdf " + urdf + " --base foot", "--tip"},
      {"sample --urdf " + prismatic + " --base foot --tip free_foot", "prismatic"},
      {"sample --urdf " + mesh + " --base foot --tip free_foot", "mesh"},
      {"sample --urdf " + urdf + " --base foot --tip free_foot --torque-joint elbow", "elbow"},
      {"sample --urdf /nonexistent/robot.urdf --base a --tip b", "/nonexistent/robot.urdf"},
      {"sample --robot inchworm --samples 5 --step 10", "not both"},
  };
  for (const auto& [args, words] : cases) {
    std::remove(out.c_str());
    const ToolRun r = run_tool(split_words(args + " -o " + out));
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(words), std::string::npos) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
    EXPECT_FALSE(exists(out)) << args;
  }
  EXPECT_EQ(run_tool(split_words("sample --robot inchworm --dof 3")).exit_code, 2);  // no -o
  EXPECT_EQ(run_tool(split_words("robot inchworm --dof 9 --urdf " + out)).exit_code, 2);
  EXPECT_FALSE(exists(out));
}

TEST(SampleCli, HelpDocumentsTheGrid) {
  const ToolRun r = run_tool({"sample", "--help"});
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("--samples"), std::string::npos);
  EXPECT_NE(r.out.find("ceil(range / DEG) + 1"), std::string::npos);
}

}  // namespace
}  // namespace cspz
