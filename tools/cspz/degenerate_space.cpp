#include "degenerate_space.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <numeric>
#include <string>
#include <vector>

#include "cspz/collision_census.h"

namespace cspz::tool {
namespace {

constexpr int64_t kCensusSamples = 2000;
constexpr uint64_t kCensusSeed = 19;
constexpr size_t kMaxCauses = 3;

// The checked pairs by how many forbidden census configurations they touch in, most first.
nlohmann::json causes_of(const CollisionCensus& census) {
  const size_t width = census.pairs.size();
  std::vector<int64_t> hits(width, 0);
  int64_t forbidden = 0;
  for (int64_t c = 0; c < census.configurations; ++c) {
    const uint8_t* row = census.touching.data() + static_cast<size_t>(c) * width;
    bool any = false;
    for (size_t p = 0; p < width; ++p) {
      if (row[p] && census.pairs[p].checked) {
        ++hits[p];
        any = true;
      }
    }
    forbidden += any;
  }
  std::vector<size_t> order(width);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t x, size_t y) { return hits[x] > hits[y]; });
  nlohmann::json causes = nlohmann::json::array();
  for (size_t i = 0; i < std::min(kMaxCauses, width) && hits[order[i]] > 0; ++i) {
    const PartPair& p = census.pairs[order[i]];
    causes.push_back({{"a", p.a},
                      {"b", p.b},
                      {"scene", p.with_scene},
                      {"fraction", static_cast<double>(hits[order[i]]) / static_cast<double>(forbidden)}});
  }
  return causes;
}

}  // namespace

std::optional<nlohmann::json> degenerate_space_warning(const RobotModel& model, const Grid& grid, int64_t forbidden,
                                                       int threads) {
  const double fraction = static_cast<double>(forbidden) / static_cast<double>(grid.size());
  if (forbidden > 0 && fraction <= kDegenerateForbiddenFraction) return std::nullopt;
  nlohmann::json w{{"kind", forbidden == 0 ? "nothing_forbidden" : "mostly_forbidden"},
                   {"forbidden_fraction", fraction},
                   {"samples", 0},
                   {"causes", nlohmann::json::array()}};
  if (forbidden == 0) {
    w["message"] = "no configuration is forbidden: no checked pair of links and no scene object ever touch";
    return w;
  }
  const std::vector<double> poses = random_configurations(grid.axes(), kCensusSamples, kCensusSeed, true);
  std::string message = fmt::format("{:.2f}% of the configurations are forbidden", 100 * fraction);
  if (Result<CollisionCensus> census = collision_census(model, poses, threads); census.is_ok()) {
    w["samples"] = census->configurations;
    w["causes"] = causes_of(*census);
    std::vector<std::string> parts;
    for (const auto& c : w["causes"]) {
      parts.push_back(fmt::format("{} and {} touch in {:.1f}%", c["a"].get<std::string>(), c["b"].get<std::string>(),
                                  100 * c["fraction"].get<double>()));
    }
    if (!parts.empty()) {
      message += fmt::format(" (of {} forbidden random grid samples: {})", census->forbidden(), fmt::join(parts, ", "));
    }
  }
  w["message"] = message +
                 "; --scene, --srdf and --allow-pair change what is checked (cspz robot --check suggests "
                 "pairs to disable)";
  return w;
}

}  // namespace cspz::tool
