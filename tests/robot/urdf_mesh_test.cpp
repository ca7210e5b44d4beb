// Mesh collision shapes: an STL written here (a cube, scaled per axis by the URDF) on a planar
// arm against the distance from a sphere's centre to the box the scaled cube is; the meshes
// travel in the model's JSON and in the files the tool writes (the STL removed, the file still
// answers); package:// paths and missing files through the command line.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <string>

#include "../cli/run_tool.h"
#include "../container/container_patch.h"
#include "../container/temp_dir.h"
#include "cspz/raw_io.h"
#include "cspz/robot.h"
#include "cspz/urdf_meshes.h"
#include "test_scale.h"

namespace cspz {
namespace {

using testing::run_tool;
using testing::split_words;

// base (a sphere at kBall) -> j1 (z) -> l1 (no shape) -> j2 (z, 0.2 m out) -> l2: the cube
// [-1, 1]^3 scaled by kScale, centred 0.1 m out along l2's x.
constexpr double kBall[3] = {0.25, 0.05, 0.0}, kRadius = 0.06, kScale[3] = {0.05, 0.1, 0.05};

std::string arm_urdf(const std::string& mesh_filename) {
  return R"(<?xml version="1.0"?>
<robot name="mesh_arm">
  <link name="base">
    <collision><origin xyz="0.25 0.05 0"/><geometry><sphere radius="0.06"/></geometry></collision>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="-3.1" upper="3.1" effort="1" velocity="1"/>
  </joint>
  <link name="l1"/>
  <joint name="j2" type="revolute">
    <parent link="l1"/><child link="l2"/><origin xyz="0.2 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.1" upper="3.1" effort="1" velocity="1"/>
  </joint>
  <link name="l2">
    <inertial><origin xyz="0.1 0 0"/><mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision><origin xyz="0.1 0 0"/>
      <geometry><mesh filename=")" +
         mesh_filename + R"(" scale="0.05 0.1 0.05"/></geometry></collision>
  </link>
</robot>
)";
}

// The cube [-1, 1]^3 as ASCII STL, 12 triangles.
std::string cube_stl() {
  const int faces[6][4][3] = {
      {{-1, -1, -1}, {-1, 1, -1}, {1, 1, -1}, {1, -1, -1}}, {{-1, -1, 1}, {1, -1, 1}, {1, 1, 1}, {-1, 1, 1}},
      {{-1, -1, -1}, {1, -1, -1}, {1, -1, 1}, {-1, -1, 1}}, {{-1, 1, -1}, {-1, 1, 1}, {1, 1, 1}, {1, 1, -1}},
      {{-1, -1, -1}, {-1, -1, 1}, {-1, 1, 1}, {-1, 1, -1}}, {{1, -1, -1}, {1, 1, -1}, {1, 1, 1}, {1, -1, 1}}};
  std::string s = "solid cube\n";
  for (const auto& f : faces) {
    for (const auto& tri : {std::array<int, 3>{0, 1, 2}, std::array<int, 3>{0, 2, 3}}) {
      s += "facet normal 0 0 0\nouter loop\n";
      for (int k : tri) {
        s += "vertex " + std::to_string(f[k][0]) + " " + std::to_string(f[k][1]) + " " + std::to_string(f[k][2]) + "\n";
      }
      s += "endloop\nendfacet\n";
    }
  }
  return s + "endsolid cube\n";
}

// The distance from the ball's centre to the scaled cube at (q1, q2), minus the radius.
double clearance(double q1_deg, double q2_deg) {
  const double q1 = q1_deg * std::numbers::pi / 180, q2 = q2_deg * std::numbers::pi / 180;
  const double cx = 0.2 * std::cos(q1) + 0.1 * std::cos(q1 + q2), cy = 0.2 * std::sin(q1) + 0.1 * std::sin(q1 + q2);
  // The ball's centre in the cube's frame (turned by q1 + q2 about z).
  const double dx = kBall[0] - cx, dy = kBall[1] - cy;
  const double local[3] = {std::cos(q1 + q2) * dx + std::sin(q1 + q2) * dy,
                           -std::sin(q1 + q2) * dx + std::cos(q1 + q2) * dy, kBall[2]};
  double d2 = 0;
  for (int a = 0; a < 3; ++a) {
    const double out = std::max(std::abs(local[a]) - kScale[a], 0.0);
    d2 += out * out;
  }
  return std::sqrt(d2) - kRadius;
}

class UrdfMesh : public ::testing::Test {
 protected:
  void SetUp() override {
    std::filesystem::create_directories(dir.file("pkg/meshes"));
    std::ofstream(dir.file("pkg/meshes/cube.stl")) << cube_stl();
    std::ofstream(urdf) << arm_urdf("package://pkg/meshes/cube.stl");
  }
  UrdfRobotSpec spec() const {
    UrdfRobotSpec s;
    s.urdf_text = arm_urdf("package://pkg/meshes/cube.stl");
    s.base_link = "base";
    s.tip_link = "l2";
    return s;
  }

  testing::TempDir dir;
  const std::string urdf = dir.file("arm.urdf");
};

TEST_F(UrdfMesh, ScaledStlCubeMatchesTheBoxDistance) {
  UrdfRobotSpec s = spec();
  const auto meshes = load_urdf_meshes(s, {dir.file(""), ""});
  ASSERT_TRUE(meshes.is_ok()) << meshes.status().to_string();
  ASSERT_EQ(meshes->size(), 1u);
  EXPECT_EQ(meshes->begin()->second.triangles.size(), 36u);
  s.meshes = *meshes;
  const auto robot = make_urdf_robot(s);
  ASSERT_TRUE(robot.is_ok()) << robot.status().to_string();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> angle(-177, 177);
  int touching = 0, checked = 0;
  for (int t = 0; t < test::scaled(4000, 800); ++t) {
    const std::vector<double> q{angle(rng), angle(rng)};
    const double c = clearance(q[0], q[1]);
    if (std::abs(c) < 1e-6) continue;
    ASSERT_EQ((*robot)->is_forbidden(q), c < 0) << q[0] << " " << q[1] << " clearance " << c;
    touching += c < 0;
    ++checked;
  }
  EXPECT_GT(touching, checked / 50);
  EXPECT_LT(touching, checked / 2);
  // The mesh travels in the JSON: rebuilt without the file.
  std::filesystem::remove(dir.file("pkg/meshes/cube.stl"));
  const auto back = robot_from_json((*robot)->to_json());
  ASSERT_TRUE(back.is_ok()) << back.status().to_string();
  EXPECT_EQ((*back)->to_json(), (*robot)->to_json());
}

TEST_F(UrdfMesh, MissingOrBadMeshesAreClearErrors) {
  UrdfRobotSpec s = spec();
  const auto none = make_urdf_robot(s);  // not loaded
  ASSERT_FALSE(none.is_ok());
  EXPECT_NE(none.status().message().find("UrdfRobotSpec::meshes lacks"), std::string::npos) << none.status().message();
  const auto no_package = load_urdf_meshes(s, {});
  ASSERT_FALSE(no_package.is_ok());
  EXPECT_NE(no_package.status().message().find("UrdfMeshOptions::package_path"), std::string::npos);
  std::ofstream(dir.file("pkg/meshes/cube.stl")) << "solid nothing\nendsolid nothing\n";
  const auto empty = load_urdf_meshes(s, {dir.file(""), ""});
  ASSERT_FALSE(empty.is_ok());
  EXPECT_NE(empty.status().message().find("cube.stl"), std::string::npos) << empty.status().message();
  s.meshes["package://pkg/meshes/cube.stl"] = TriangleMesh{{0, 0, 0, 1, 0, 0}, {0, 1, 2}};  // index 2 out of range
  const auto bad = make_urdf_robot(s);
  ASSERT_FALSE(bad.is_ok());
  EXPECT_NE(bad.status().message().find("not a triangle mesh"), std::string::npos) << bad.status().message();
}

TEST_F(UrdfMesh, TheToolCarriesTheMeshIntoItsFiles) {
  const std::string raw = dir.file("raw.h5"), map = dir.file("arm.cspz"), back = dir.file("back.h5");
  const std::string flags = "--urdf " + urdf + " --base base --tip l2 --package-path " + dir.file("") + " --samples 13";
  ASSERT_EQ(run_tool(split_words("sample " + flags + " -o " + raw)).exit_code, 0);
  ASSERT_EQ(run_tool(split_words("compress " + flags + " -o " + map)).exit_code, 0);
  const SampledSpace space = read_raw(raw).value();
  std::vector<double> q(2);
  for (int64_t i = 0; i < space.grid.size(); ++i) {
    space.grid.angles_of(space.grid.voxel_of(i), q);
    const double c = clearance(q[0], q[1]);
    if (std::abs(c) > 1e-6) {
      ASSERT_EQ(space.forbidden[static_cast<size_t>(i)], c < 0 ? 1 : 0) << i;
    }
  }
  // The analytic mask decodes from the file alone.
  std::filesystem::remove(dir.file("pkg/meshes/cube.stl"));
  ASSERT_EQ(run_tool({"decompress", map, "-o", back}).exit_code, 0);
  EXPECT_EQ(read_raw(back).value().forbidden, space.forbidden);

  const auto missing = run_tool(split_words("sample " + flags + " -o " + dir.file("x.h5")));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("cannot read mesh file"), std::string::npos) << missing.err;
  const auto no_path = run_tool(split_words("sample --urdf " + urdf + " --base base --tip l2 -o " + dir.file("x.h5")));
  EXPECT_EQ(no_path.exit_code, 2);
  EXPECT_NE(no_path.err.find("needs --package-path DIR"), std::string::npos) << no_path.err;
  EXPECT_EQ(std::count(no_path.err.begin(), no_path.err.end(), '\n'), 1) << no_path.err;
}

// A file's content never makes the reader open another file: a model whose URDF names a mesh by
// an absolute path that exists, with the mesh left out of the model's meshes, is refused for the
// missing mesh; the path is not read.
TEST_F(UrdfMesh, AFileNamingAMeshPathIsRefusedNotFollowed) {
  const std::string map = dir.file("arm.cspz"), hostile = dir.file("hostile.cspz");
  const std::string flags = "--urdf " + urdf + " --base base --tip l2 --package-path " + dir.file("") + " --samples 7";
  ASSERT_EQ(run_tool(split_words("compress " + flags + " -o " + map)).exit_code, 0);
  const std::string on_disk = dir.file("pkg/meshes/cube.stl");
  testing::ContainerParts p = testing::split(testing::read_file_bytes(map)).value();
  nlohmann::json m = nlohmann::json::parse(p.metadata);
  ASSERT_EQ(m["robot"]["meshes"].size(), 1u);
  m["robot"]["meshes"] = nlohmann::json::object();
  m["robot"]["urdf"] = arm_urdf(on_disk);
  p.metadata = m.dump();
  testing::write_file_bytes(hostile, testing::join(p));
  for (const char* command : {"decompress", "query"}) {
    std::vector<std::string> args = {command, hostile};
    if (std::string(command) == "decompress") {
      args.insert(args.end(), {"-o", dir.file("back.h5")});
    } else {
      args.insert(args.end(), {"--at", "0,0"});
    }
    const auto run = run_tool(args);
    EXPECT_EQ(run.exit_code, 2) << command << ": " << run.err;  // a robot model that does not build
    EXPECT_NE(run.err.find("has the mesh collision shape '" + on_disk + "', which UrdfRobotSpec::meshes lacks"),
              std::string::npos)
        << command << ": " << run.err;
  }
}

}  // namespace
}  // namespace cspz
