// Sampling throughput: the streaming sampler over a whole inchworm grid, against the same
// model evaluated one configuration at a time (no reuse along the grid) on a subset of it.
//   cspz_sample_bench [--dof N] [--samples K] [--threads T] [--peer-configs M]
// Prints configurations per second of wall time (and per thread), configurations per second of
// CPU time (robust on a shared machine, where a thread may not get its core), the exact
// forbidden fraction, and the ratio to the per-configuration peer measured in the same run.
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "cspz/robot.h"
#include "cspz/sampler.h"

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// User + system CPU seconds of the whole process so far.
double process_cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// Counts forbidden voxels and keeps nothing.
class CountingConsumer final : public cspz::BlockConsumer {
 public:
  cspz::Status consume(int64_t, const cspz::IndexBox&, std::span<const float> field,
                       std::span<const uint8_t> forbidden) override {
    for (uint8_t f : forbidden) forbidden_ += f;
    for (float v : field) checksum_ += v;
    return cspz::Status::ok();
  }
  int64_t forbidden_ = 0;
  double checksum_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  int dof = 6, threads = 0;
  int64_t samples = 19, peer_configs = 2000000;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    const long long v = std::atoll(argv[i + 1]);
    if (flag == "--dof")
      dof = static_cast<int>(v);
    else if (flag == "--samples")
      samples = v;
    else if (flag == "--threads")
      threads = static_cast<int>(v);
    else if (flag == "--peer-configs")
      peer_configs = v;
    else {
      std::fprintf(stderr, "unknown flag %s\n", flag.c_str());
      return 2;
    }
  }
  if (threads == 0) threads = static_cast<int>(std::thread::hardware_concurrency());
  cspz::InchwormParams params;
  params.links = dof;
  auto model = cspz::make_inchworm(params, cspz::Scene::default_scene());
  if (!model.is_ok()) {
    std::fprintf(stderr, "%s\n", model.status().to_string().c_str());
    return 2;
  }
  const auto grid = cspz::Grid::make((*model)->default_axes(samples));
  if (!grid.is_ok()) {
    std::fprintf(stderr, "%s\n", grid.status().to_string().c_str());
    return 2;
  }
  const int64_t total = grid->size();

  CountingConsumer consumer;
  cspz::SampleOptions options;
  options.threads = threads;
  const auto t0 = Clock::now();
  const double cpu0 = process_cpu_seconds();
  const cspz::Status st = cspz::sample_space(**model, *grid, cspz::sampling_tiling(*grid), options, consumer);
  const double wall = seconds_since(t0);
  const double cpu = process_cpu_seconds() - cpu0;
  if (!st.is_ok()) {
    std::fprintf(stderr, "%s\n", st.to_string().c_str());
    return 1;
  }

  // The peer: one configuration at a time through ConfigEvaluator::evaluate, one thread, on
  // voxels spread evenly over the grid.
  auto evaluator = (*model)->make_evaluator(cspz::FieldKind::kTau1);
  const int64_t peer_n = std::min(peer_configs, total);
  const int64_t stride = std::max<int64_t>(1, total / peer_n);
  std::vector<double> q(static_cast<size_t>(dof));
  int64_t peer_forbidden = 0;
  const auto t1 = Clock::now();
  const double peer_cpu0 = process_cpu_seconds();
  for (int64_t k = 0; k < peer_n; ++k) {
    grid->angles_of(grid->voxel_of(k * stride), q);
    double v;
    bool f;
    (void)evaluator->evaluate(q, &v, &f);
    peer_forbidden += f;
  }
  const double peer_wall = seconds_since(t1);
  const double peer_cpu = process_cpu_seconds() - peer_cpu0;

  const double rate = static_cast<double>(total) / wall;
  const double peer_rate = static_cast<double>(peer_n) / peer_wall;
  std::printf("inchworm dof=%d samples=%lld configs=%lld threads=%d\n", dof, static_cast<long long>(samples),
              static_cast<long long>(total), threads);
  std::printf(
      "sampler: %.3f s wall, %.3g configs/s, %.3g configs/s per thread; %.3f s CPU, %.3g configs per CPU second\n",
      wall, rate, rate / threads, cpu, static_cast<double>(total) / cpu);
  std::printf("forbidden: %lld of %lld = %.6f%%\n", static_cast<long long>(consumer.forbidden_),
              static_cast<long long>(total),
              100.0 * static_cast<double>(consumer.forbidden_) / static_cast<double>(total));
  std::printf("peer (one config at a time, 1 thread, %lld configs): %.3g configs/s, %.3g per CPU second\n",
              static_cast<long long>(peer_n), peer_rate, static_cast<double>(peer_n) / peer_cpu);
  std::printf("sampler / peer: %.2f per thread (wall), %.2f per CPU second\n", rate / threads / peer_rate,
              (static_cast<double>(total) / cpu) / (static_cast<double>(peer_n) / peer_cpu));
  std::printf("checksum %.6g (peer forbidden %lld)\n", consumer.checksum_, static_cast<long long>(peer_forbidden));
  return 0;
}
