#include "cspz/scene.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "container/json_fields.h"
#include "robot/scene_json.h"

namespace cspz {

Scene Scene::default_scene() {
  Scene s;
  s.truss_x = 0.0;
  s.boxes.push_back({0.0, 0.08, 0.20, 0.24});
  return s;
}

namespace {

// Reads [lo, hi] with lo < hi, both finite.
Status read_range(const nlohmann::json& j, const std::string& where, double* lo, double* hi) {
  if (!j.is_array() || j.size() != 2 || !j[0].is_number() || !j[1].is_number()) {
    return Status::invalid_argument(where + " must be [min, max]");
  }
  *lo = j[0].get<double>();
  *hi = j[1].get<double>();
  if (!std::isfinite(*lo) || !std::isfinite(*hi) || !(*lo < *hi)) {
    return Status::invalid_argument(where + " needs finite min < max");
  }
  return Status::ok();
}

}  // namespace

namespace detail {

Result<Scene> scene_from_json(const nlohmann::json& j) {
  Scene s;
  detail::JsonFields f = detail::JsonFields::document(j, "scene");
  f.optional_number("truss_x", &s.truss_x);
  if (const nlohmann::json* boxes = f.optional_array("boxes")) {
    for (size_t i = 0; i < boxes->size(); ++i) {
      const std::string where = "scene: box " + std::to_string(i);
      detail::JsonFields bf = detail::JsonFields::document((*boxes)[i], where);
      CSPZ_ASSIGN_OR_RETURN(const nlohmann::json* x, bf.member("x"));
      CSPZ_ASSIGN_OR_RETURN(const nlohmann::json* y, bf.member("y"));
      CSPZ_RETURN_IF_ERROR(bf.finish());
      SceneBox b;
      CSPZ_RETURN_IF_ERROR(read_range(*x, where + " \"x\"", &b.x_min, &b.x_max));
      CSPZ_RETURN_IF_ERROR(read_range(*y, where + " \"y\"", &b.y_min, &b.y_max));
      s.boxes.push_back(b);
    }
  }
  CSPZ_RETURN_IF_ERROR(f.finish());
  return s;
}

nlohmann::json scene_to_json(const Scene& scene) {
  nlohmann::json boxes = nlohmann::json::array();
  for (const SceneBox& b : scene.boxes) boxes.push_back({{"x", {b.x_min, b.x_max}}, {"y", {b.y_min, b.y_max}}});
  nlohmann::json j{{"boxes", boxes}};
  j["truss_x"] = scene.truss_x ? nlohmann::json(*scene.truss_x) : nlohmann::json(nullptr);
  return j;
}

}  // namespace detail

Result<Scene> Scene::from_json(std::string_view json_text) {
  const nlohmann::json j = nlohmann::json::parse(json_text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return Status::invalid_argument("scene is not valid JSON");
  return detail::scene_from_json(j);
}

std::string Scene::to_json() const { return detail::scene_to_json(*this).dump(); }

std::string Scene::describe() const {
  std::ostringstream s;
  if (truss_x) s << "truss x < " << *truss_x << " m";
  if (truss_x && !boxes.empty()) s << " and ";
  if (!boxes.empty()) s << boxes.size() << (boxes.size() == 1 ? " box" : " boxes");
  return truss_x || !boxes.empty() ? s.str() : "no obstacles";
}

Result<Scene> load_scene_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Status::not_found("cannot read scene file " + path);
  std::stringstream text;
  text << in.rdbuf();
  const nlohmann::json j = nlohmann::json::parse(text.str(), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return Status::invalid_argument("scene file " + path + " is not valid JSON");
  Result<Scene> s = detail::scene_from_json(j);
  if (!s.is_ok()) return s.status().with_context(path);
  return s;
}

}  // namespace cspz
