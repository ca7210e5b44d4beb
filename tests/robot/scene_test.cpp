#include "cspz/scene.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

namespace cspz {
namespace {

TEST(Scene, DefaultIsDesignsScene) {
  const Scene s = Scene::default_scene();
  ASSERT_TRUE(s.truss_x.has_value());
  EXPECT_EQ(*s.truss_x, 0.0);
  ASSERT_EQ(s.boxes.size(), 1u);
  EXPECT_EQ(s.boxes[0], (SceneBox{0.0, 0.08, 0.20, 0.24}));
}

TEST(Scene, JsonRoundTripAndSchema) {
  const auto s = Scene::from_json(R"({"truss_x": -0.5, "boxes": [{"x": [0, 1], "y": [2, 3.5]}]})");
  ASSERT_TRUE(s.is_ok()) << s.status().to_string();
  EXPECT_EQ(*s->truss_x, -0.5);
  EXPECT_EQ(s->boxes[0], (SceneBox{0, 1, 2, 3.5}));
  EXPECT_EQ(Scene::from_json(s->to_json()).value(), *s);
  // Omitted or null truss: none.
  EXPECT_FALSE(Scene::from_json("{}").value().truss_x.has_value());
  EXPECT_FALSE(Scene::from_json(R"({"truss_x": null})").value().truss_x.has_value());
}

TEST(Scene, BadDocumentsNameTheProblem) {
  const char* bad[] = {
      R"([1, 2])",
      R"({"truss": 0})",
      R"({"truss_x": "left"})",
      R"({"boxes": {"x": [0, 1]}})",
      R"({"boxes": [{"x": [0, 1]}]})",
      R"({"boxes": [{"x": [1, 0], "y": [0, 1]}]})",
      R"({"boxes": [{"x": [0, 1], "y": [0, 1], "z": [0, 1]}]})",
      R"({"truss_x": )",
  };
  for (const char* text : bad) {
    const auto s = Scene::from_json(text);
    EXPECT_EQ(s.status().code(), StatusCode::kInvalidArgument) << text;
  }
  EXPECT_NE(Scene::from_json(R"({"truss": 0})").status().message().find("truss"), std::string::npos);
}

TEST(Scene, FilesUnreadableOrMalformed) {
  EXPECT_EQ(load_scene_file("/nonexistent/scene.json").status().code(), StatusCode::kNotFound);
  const std::string path = ::testing::TempDir() + "cspz_scene_test.json";
  std::ofstream(path) << "{ not json";
  const auto r = load_scene_file(path);
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(r.status().message().find(path), std::string::npos);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace cspz
