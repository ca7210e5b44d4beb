// JsonFields in both wordings: each error's code and exact message (the ones the metadata
// reader, the .npy sidecar and the robot's scene and model readers promise), values read back
// as written, and the first-error-wins and unknown-key rules.
#include "container/json_fields.h"

#include <gtest/gtest.h>

#include <limits>
#include <optional>

namespace cspz::detail {
namespace {

using nlohmann::json;

template <typename T>
void expect_error(const Result<T>& r, StatusCode code, const std::string& message) {
  ASSERT_FALSE(r.is_ok()) << message;
  EXPECT_EQ(r.status().code(), code) << r.status().message();
  EXPECT_EQ(r.status().message(), message);
}

void expect_error(const Status& st, StatusCode code, const std::string& message) {
  EXPECT_EQ(st.code(), code) << st.message();
  EXPECT_EQ(st.message(), message);
}

TEST(JsonFieldsMetadata, ReadsEachTypeAsWritten) {
  const json j = json::parse(R"({"s": "dct", "n": -2.5, "i": 9223372036854775807, "o": {"k": 1},
                                 "a": [3, -4, 0], "null": null})");
  JsonFields f = JsonFields::metadata(j, "");
  EXPECT_EQ(f.string("s").value(), "dct");
  EXPECT_EQ(f.number("n").value(), -2.5);
  EXPECT_EQ(f.number("i").value(), 9223372036854775807.0);  // an integer is a number too
  EXPECT_EQ(f.int64("i").value(), std::numeric_limits<int64_t>::max());
  EXPECT_EQ(*f.object("o").value(), j["o"]);
  EXPECT_EQ(f.int64_array("a", 3).value(), (std::vector<int64_t>{3, -4, 0}));
  EXPECT_TRUE(f.member("null").value()->is_null());
  EXPECT_TRUE(f.finish().is_ok());  // metadata keys nobody read are not errors
}

TEST(JsonFieldsMetadata, ErrorsNameTheKeyPath) {
  const json j = json::parse(R"({"s": 1, "n": "x", "f": 1.5, "big": 9223372036854775808, "o": [],
                                 "a": [1, 2, 3], "b": [1, "2"], "c": 7})");
  const auto c = StatusCode::kCorruption;
  auto f = [&] { return JsonFields::metadata(j, "sections.mask"); };
  expect_error(f().string("codec"), c, "metadata has no key sections.mask.codec");
  expect_error(f().member("codec"), c, "metadata has no key sections.mask.codec");
  expect_error(f().string("s"), c, "metadata key sections.mask.s is not a string");
  expect_error(f().number("n"), c, "metadata key sections.mask.n is not a number");
  expect_error(f().int64("f"), c, "metadata key sections.mask.f is not a 64-bit integer");
  expect_error(f().int64("big"), c, "metadata key sections.mask.big is not a 64-bit integer");
  expect_error(f().object("o"), c, "metadata key sections.mask.o is not an object");
  expect_error(f().int64_array("a", 2), c, "metadata key sections.mask.a is not an array of at most 2 integers");
  expect_error(f().int64_array("c", 2), c, "metadata key sections.mask.c is not an array of at most 2 integers");
  expect_error(f().int64_array("b", 8), c, "metadata key sections.mask.b holds a non-integer");
  // At the top the path is the bare key.
  expect_error(JsonFields::metadata(j, "").string("tool_version"), c, "metadata has no key tool_version");
}

TEST(JsonFieldsMetadata, AxesRoundTripThroughAxesToJson) {
  const Grid grid = Grid::make({{-90, 90, 19}, {-45.5, 30, 4}, {0, 0, 1}}).value();
  const json j = {{"axes", axes_to_json(grid)}};
  EXPECT_EQ(j["axes"][1], json::parse(R"({"min_deg": -45.5, "max_deg": 30.0, "samples": 4})"));
  EXPECT_EQ(JsonFields::metadata(j, "grid").axes("axes").value(), grid.axes());
}

TEST(JsonFieldsMetadata, AxesErrorsNameTheAxis) {
  const auto c = StatusCode::kCorruption;
  auto axes = [](const char* text) {
    const json j = json::parse(text);
    return JsonFields::metadata(j, "grid").axes("axes");
  };
  expect_error(axes(R"({})"), c, "metadata has no key grid.axes");
  expect_error(axes(R"({"axes": []})"), c, "metadata key grid.axes is not an array of 1..8 axes");
  expect_error(axes(R"({"axes": {}})"), c, "metadata key grid.axes is not an array of 1..8 axes");
  expect_error(axes(R"({"axes": [{}, {}, {}, {}, {}, {}, {}, {}, {}]})"), c,
               "metadata key grid.axes is not an array of 1..8 axes");
  const char* one = R"({"min_deg": 0, "max_deg": 1, "samples": 2})";
  expect_error(axes((std::string(R"({"axes": [)") + one + ", 5]}").c_str()), c,
               "metadata key grid.axes[1] is not an object");
  expect_error(axes(R"({"axes": [{"min_deg": 0, "max_deg": 1}]})"), c, "metadata has no key grid.axes[0].samples");
  expect_error(axes(R"({"axes": [{"min_deg": "0", "max_deg": 1, "samples": 2}]})"), c,
               "metadata key grid.axes[0].min_deg is not a number");
  expect_error(axes(R"({"axes": [{"min_deg": 0, "max_deg": 1, "samples": 2.0}]})"), c,
               "metadata key grid.axes[0].samples is not a 64-bit integer");
}

TEST(JsonFieldsMetadata, TheFirstErrorIsKept) {
  const json j = json::parse(R"({"n": "x", "s": "ok"})");
  JsonFields f = JsonFields::metadata(j, "field");
  expect_error(f.number("n"), StatusCode::kCorruption, "metadata key field.n is not a number");
  EXPECT_EQ(f.string("s").value(), "ok");  // a good field still reads
  expect_error(f.string("absent"), StatusCode::kCorruption, "metadata key field.n is not a number");
  expect_error(f.finish(), StatusCode::kCorruption, "metadata key field.n is not a number");
}

TEST(JsonFieldsDocument, OptionalFieldsReadWhenPresent) {
  const json j = json::parse(R"({"x": 0.25, "links": -3, "urdf": "<robot/>", "model": "inchworm"})");
  JsonFields f = JsonFields::document(j, "inchworm model");
  double x = 7, absent_number = 7;
  int links = 7, absent_int = 7;
  std::string urdf = "before", absent_string = "before";
  f.optional_number("x", &x);
  f.optional_number("gravity", &absent_number);
  f.optional_int("links", &links);
  f.optional_int("count", &absent_int);
  f.optional_string("urdf", &urdf);
  f.optional_string("tip", &absent_string);
  f.ignore("model");
  EXPECT_TRUE(f.finish().is_ok()) << f.finish().message();
  EXPECT_EQ(x, 0.25);
  EXPECT_EQ(links, -3);
  EXPECT_EQ(urdf, "<robot/>");
  EXPECT_EQ(absent_number, 7);
  EXPECT_EQ(absent_int, 7);
  EXPECT_EQ(absent_string, "before");
}

TEST(JsonFieldsDocument, OptionalMembersBooleansAndNullableNumbers) {
  const json j = json::parse(R"({"boxes": [1], "meshes": {"m": 0}, "scene": null, "defined": true,
                                 "truss_x": null, "x": -1.5})");
  JsonFields f = JsonFields::document(j, "robot");
  ASSERT_NE(f.optional_array("boxes"), nullptr);
  EXPECT_EQ(*f.optional_array("boxes"), json::array({1}));
  EXPECT_EQ(*f.optional_object("meshes"), j["meshes"]);
  EXPECT_TRUE(f.optional_member("scene")->is_null());
  EXPECT_EQ(f.optional_member("tip"), nullptr);
  EXPECT_EQ(f.optional_array("pairs"), nullptr);
  bool defined = false, absent_bool = true;
  f.optional_bool("defined", &defined);
  f.optional_bool("flag", &absent_bool);
  std::optional<double> truss = 2.0, x, absent = 3.0;
  f.optional_number("truss_x", &truss);
  f.optional_number("x", &x);
  f.optional_number("y", &absent);
  EXPECT_TRUE(f.finish().is_ok()) << f.finish().message();
  EXPECT_TRUE(defined);
  EXPECT_TRUE(absent_bool);
  EXPECT_EQ(truss, std::nullopt);  // null clears
  EXPECT_EQ(x, -1.5);
  EXPECT_EQ(absent, 3.0);  // absent leaves it

  const auto bad = StatusCode::kInvalidArgument;
  auto first_error = [](const char* text, auto read) {
    const json doc = json::parse(text);
    JsonFields g = JsonFields::document(doc, "robot");
    read(g);
    return g.finish();
  };
  expect_error(first_error(R"({"boxes": {}})", [](JsonFields& g) { g.optional_array("boxes"); }), bad,
               "robot: \"boxes\" must be an array");
  expect_error(first_error(R"({"meshes": []})", [](JsonFields& g) { g.optional_object("meshes"); }), bad,
               "robot: \"meshes\" must be an object");
  expect_error(first_error(R"({"v": 1})", [](JsonFields& g) { (void)g.array("vertices"); }), bad,
               "robot: missing \"vertices\"");
  expect_error(first_error(R"({"defined": 1})",
                           [](JsonFields& g) {
                             bool b = false;
                             g.optional_bool("defined", &b);
                           }),
               bad, "robot: \"defined\" must be true or false");
  expect_error(first_error(R"({"truss_x": "left"})",
                           [](JsonFields& g) {
                             std::optional<double> t;
                             g.optional_number("truss_x", &t);
                           }),
               bad, "robot: \"truss_x\" must be a finite number");
  const json meta = json::parse(R"({"field_defined_at_forbidden": "yes"})");
  JsonFields m = JsonFields::metadata(meta, "");
  bool b = false;
  m.optional_bool("field_defined_at_forbidden", &b);
  expect_error(m.finish(), StatusCode::kCorruption, "metadata key field_defined_at_forbidden is not true or false");
}

TEST(JsonFieldsDocument, ErrorsNameTheDocumentAndTheKey) {
  const auto bad = StatusCode::kInvalidArgument;
  auto optional_number = [](const json& j) {
    JsonFields f = JsonFields::document(j, "scene");
    double out = 0;
    f.optional_number("truss_x", &out);
    return f.finish();
  };
  expect_error(optional_number(json::parse(R"({"truss_x": "left"})")), bad,
               "scene: \"truss_x\" must be a finite number");
  // (JSON text cannot hold an infinity; a built document can.)
  expect_error(optional_number(json{{"truss_x", std::numeric_limits<double>::infinity()}}), bad,
               "scene: \"truss_x\" must be a finite number");
  expect_error(optional_number(json::parse(R"({"truss": 0})")), bad, "scene: unknown key \"truss\"");
  expect_error(optional_number(json::parse("[1, 2]")), bad, "scene: must be a JSON object");

  auto optional_int = [](const char* text) {
    const json j = json::parse(text);
    JsonFields f = JsonFields::document(j, "inchworm model");
    int out = 0;
    f.optional_int("links", &out);
    return f.finish();
  };
  expect_error(optional_int(R"({"links": 2.5})"), bad, "inchworm model: \"links\" must be an integer");
  expect_error(optional_int(R"({"links": "3"})"), bad, "inchworm model: \"links\" must be an integer");
  // 2^32 + 3 would wrap to 3 in an int; it is refused instead.
  expect_error(optional_int(R"({"links": 4294967299})"), bad, "inchworm model: \"links\" must be an integer");
  EXPECT_TRUE(optional_int(R"({"links": 2147483647})").is_ok());

  const json urdf = json::parse(R"({"base": 3})");
  JsonFields f = JsonFields::document(urdf, "urdf model");
  std::string base;
  f.optional_string("base", &base);
  expect_error(f.finish(), bad, "urdf model: \"base\" must be a string");
  EXPECT_EQ(base, "");

  const json box = json::parse(R"({"y": [0, 1]})"), three = 3;
  expect_error(JsonFields::document(box, "scene: box 0").member("x"), bad, "scene: box 0: missing \"x\"");
  expect_error(JsonFields::document(three, "scene: box 1").member("x"), bad, "scene: box 1: must be a JSON object");
}

TEST(JsonFieldsDocument, TheFirstErrorWinsOverLaterOnesAndUnknownKeys) {
  const json j = json::parse(R"({"a": "x", "b": "y", "typo": 1})");
  JsonFields f = JsonFields::document(j, "model");
  double a = 0, b = 0;
  f.optional_number("a", &a);
  f.optional_number("b", &b);
  expect_error(f.finish(), StatusCode::kInvalidArgument, "model: \"a\" must be a finite number");
  // Ignored keys are read; the rest are unknown.
  JsonFields g = JsonFields::document(j, "model");
  g.ignore("a");
  g.ignore("typo");
  expect_error(g.finish(), StatusCode::kInvalidArgument, "model: unknown key \"b\"");
}

}  // namespace
}  // namespace cspz::detail
