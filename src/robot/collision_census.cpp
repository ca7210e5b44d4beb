#include "cspz/collision_census.h"

#include <algorithm>
#include <random>
#include <string>
#include <thread>

#include "core/thread_count.h"

namespace cspz {

int64_t CollisionCensus::touching_count(size_t pair) const {
  int64_t n = 0;
  for (int64_t c = 0; c < configurations; ++c) n += touching[static_cast<size_t>(c) * pairs.size() + pair];
  return n;
}

int64_t CollisionCensus::forbidden(std::span<const uint8_t> ignore) const {
  int64_t n = 0;
  for (int64_t c = 0; c < configurations; ++c) {
    const uint8_t* row = touching.data() + static_cast<size_t>(c) * pairs.size();
    for (size_t p = 0; p < pairs.size(); ++p) {
      if (row[p] && pairs[p].checked && (ignore.empty() || !ignore[p])) {
        ++n;
        break;
      }
    }
  }
  return n;
}

Result<CollisionCensus> collision_census(const RobotModel& model, std::span<const double> configurations_deg,
                                         int threads) {
  const auto dof = static_cast<size_t>(model.dof());
  if (configurations_deg.size() % dof != 0) {
    return Status::invalid_argument("collision_census: " + std::to_string(configurations_deg.size()) +
                                    " angles are not whole configurations of " + std::to_string(dof) + " joints");
  }
  CollisionCensus census;
  census.pairs = model.part_pairs();
  census.configurations = static_cast<int64_t>(configurations_deg.size() / dof);
  const size_t width = census.pairs.size();
  census.touching.assign(static_cast<size_t>(census.configurations) * width, 0);
  if (width == 0) return census;  // no shapes that could touch

  const int workers = static_cast<int>(
      std::clamp<int64_t>(detail::threads_to_use(threads), 1, std::max<int64_t>(1, census.configurations)));
  std::vector<Status> status(static_cast<size_t>(workers));
  auto run = [&](int w) {
    auto evaluator = model.make_evaluator(FieldKind::kTau1);
    for (int64_t c = w; c < census.configurations && status[static_cast<size_t>(w)].is_ok(); c += workers) {
      const auto at = static_cast<size_t>(c);
      status[static_cast<size_t>(w)] = evaluator->contacts(
          configurations_deg.subspan(at * dof, dof), std::span<uint8_t>(census.touching).subspan(at * width, width));
    }
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(run, w);
  run(0);
  for (std::thread& t : pool) t.join();
  for (const Status& s : status) CSPZ_RETURN_IF_ERROR(s);
  return census;
}

std::vector<double> random_configurations(std::span<const Axis> axes, int64_t count, uint64_t seed, bool on_samples) {
  std::mt19937_64 rng(seed);  // its output is fixed by the standard; a distribution's is not
  std::vector<double> out;
  out.reserve(static_cast<size_t>(count) * axes.size());
  for (int64_t c = 0; c < count; ++c) {
    for (const Axis& ax : axes) {
      const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;  // [0, 1)
      out.push_back(on_samples ? ax.angle_deg(std::min<int64_t>(
                                     static_cast<int64_t>(u * static_cast<double>(ax.samples)), ax.samples - 1))
                               : ax.min_deg + u * (ax.max_deg - ax.min_deg));
    }
  }
  return out;
}

}  // namespace cspz
