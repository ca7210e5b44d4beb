// cspz bench: measurements printed as JSON, each against a peer run in the same process.
//   cspz bench query MAP.cspz   the region-of-interest reader against a plain array in memory
#include <algorithm>
#include <chrono>
#include <cstring>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "command.h"
#include "container/box_decoder.h"
#include "cspz/reader.h"

namespace cspz::tool {
namespace {

constexpr const char* kBenchQueryFooter = R"(Prints one JSON object. Every figure is measured in this run:
  cold_query_us         one nearest-value query into a block not yet cached (the file's pages
                        may be resident: this is the reader's own cost), mean over distinct blocks
  warm_queries_per_s    random nearest-value queries inside a working set of blocks that fits the
                        cache, after one pass has loaded it
  array_queries_per_s   the same queries on the whole field decoded into a plain array in memory
  warm_slowdown_vs_array  array_queries_per_s / warm_queries_per_s
  neighbourhood3_us, neighbourhood5_us  neighbourhood(q, 1) and (q, 2) (3^n and 5^n voxels) at
                        random q anywhere in the grid, continuing with the same cache
  rss_bytes             resident memory after the reader's runs, before the array is decoded;
                        rss_anon_bytes is what is not the mapped file)";

struct BenchQueryArgs {
  std::string input;
  int64_t queries = 200000;
  size_t cache_bytes = ReaderOptions{}.cache_bytes;
  uint64_t seed = 1;
};

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// VmRSS, RssAnon and RssFile of this process, in bytes.
struct Resident {
  int64_t total = 0, anon = 0, file = 0;
};
Resident resident_memory() {
  Resident r;
  std::ifstream status("/proc/self/status");
  std::string key;
  int64_t kb = 0;
  while (status >> key) {
    if (key == "VmRSS:" && status >> kb) r.total = kb * 1024;
    if (key == "RssAnon:" && status >> kb) r.anon = kb * 1024;
    if (key == "RssFile:" && status >> kb) r.file = kb * 1024;
  }
  return r;
}

// Angles that fall in `voxel`: its sample plus a jitter of under half a step on each axis.
std::vector<double> angles_in(const Grid& grid, const Coord& voxel, std::mt19937_64& rng) {
  std::vector<double> q(static_cast<size_t>(grid.rank()));
  grid.angles_of(voxel, q);
  std::uniform_real_distribution<double> jitter(-0.45, 0.45);
  for (int a = 0; a < grid.rank(); ++a) {
    const Axis& ax = grid.axis(a);
    q[a] = std::clamp(q[a] + jitter(rng) * ax.step_deg(), ax.min_deg, ax.max_deg);
  }
  return q;
}

Coord random_voxel_in(const IndexBox& box, int rank, std::mt19937_64& rng) {
  Coord v{};
  for (int a = 0; a < rank; ++a) v[a] = box.lo[a] + static_cast<int64_t>(rng() % static_cast<uint64_t>(box.hi[a] - box.lo[a]));
  return v;
}

Status bench_query(const BenchQueryArgs& args, nlohmann::ordered_json* out) {
  if (args.queries < 1) return Status::invalid_argument("--queries must be at least 1");
  CSPZ_ASSIGN_OR_RETURN(auto reader, Reader::open(args.input, {.cache_bytes = args.cache_bytes}));
  const Grid& grid = reader->grid();
  const int rank = grid.rank();
  const BlockTiling& tiling = reader->container().tiling(Section::kField);
  std::mt19937_64 rng(args.seed);
  float value = 0;
  double sink = 0;

  // Cold: one query into each of up to 1000 distinct blocks, in random order.
  std::vector<int64_t> blocks(static_cast<size_t>(tiling.block_count()));
  std::iota(blocks.begin(), blocks.end(), 0);
  std::shuffle(blocks.begin(), blocks.end(), rng);
  const size_t cold_n = std::min<size_t>(1000, blocks.size());
  std::vector<std::vector<double>> cold_q;
  for (size_t i = 0; i < cold_n; ++i) cold_q.push_back(angles_in(grid, random_voxel_in(tiling.block_box(blocks[i]), rank, rng), rng));
  auto t0 = Clock::now();
  for (const auto& q : cold_q) {
    CSPZ_RETURN_IF_ERROR(reader->value(q, Interpolation::kNearest, &value));
    sink += value;
  }
  const double cold_us = seconds_since(t0) * 1e6 / static_cast<double>(cold_n);
  const ReaderStats after_cold = reader->stats();

  // Warm: a working set of 90% of the blocks the field's share of the cache holds (the budget is
  // split in proportion to the decoded block sizes of the field and the mask).
  const auto field_block_bytes = static_cast<double>(tiling.max_block_voxels() * 4);
  const auto mask_block_bytes = static_cast<double>(reader->container().tiling(Section::kMask).max_block_voxels());
  const auto field_slots = static_cast<size_t>(0.9 * static_cast<double>(reader->cache_bytes()) / (field_block_bytes + mask_block_bytes));
  const size_t working = std::clamp<size_t>(field_slots, 1, blocks.size());
  std::vector<std::vector<double>> warm_q;
  for (int64_t i = 0; i < args.queries; ++i) {
    const int64_t b = blocks[static_cast<size_t>(rng() % working)];
    warm_q.push_back(angles_in(grid, random_voxel_in(tiling.block_box(b), rank, rng), rng));
  }
  for (const auto& q : warm_q) CSPZ_RETURN_IF_ERROR(reader->value(q, Interpolation::kNearest, &value));
  const ReaderStats before_warm = reader->stats();
  std::vector<float> reader_values(warm_q.size());
  t0 = Clock::now();
  for (size_t i = 0; i < warm_q.size(); ++i) CSPZ_RETURN_IF_ERROR(reader->value(warm_q[i], Interpolation::kNearest, &reader_values[i]));
  const double warm_s = seconds_since(t0);
  const uint64_t warm_loads = reader->stats().blocks_decoded - before_warm.blocks_decoded;

  // Neighbourhoods at random centres anywhere in the grid.
  Region region;
  double neighbourhood_us[2] = {0, 0};
  for (int r = 1; r <= 2; ++r) {
    constexpr int kCentres = 200;
    std::vector<std::vector<double>> centres;
    for (int i = 0; i < kCentres; ++i) centres.push_back(angles_in(grid, random_voxel_in(grid.whole(), rank, rng), rng));
    t0 = Clock::now();
    for (const auto& q : centres) {
      CSPZ_RETURN_IF_ERROR(reader->neighbourhood(q, r, &region));
      sink += region.field[0];
    }
    neighbourhood_us[r - 1] = seconds_since(t0) * 1e6 / kCentres;
  }
  const Resident rss = resident_memory();
  const ReaderStats stats = reader->stats();

  // The peer: the same warm queries on the field decoded into a plain array.
  CSPZ_ASSIGN_OR_RETURN(const SampledSpace full, detail::decode_space(reader->container()));
  std::vector<float> array_values(warm_q.size());
  t0 = Clock::now();
  for (size_t i = 0; i < warm_q.size(); ++i) {
    CSPZ_ASSIGN_OR_RETURN(const Coord v, grid.nearest_voxel(warm_q[i]));
    array_values[i] = full.field[static_cast<size_t>(grid.flat_index(v))];
  }
  const double array_s = seconds_since(t0);
  const bool same = std::memcmp(reader_values.data(), array_values.data(), array_values.size() * sizeof(float)) == 0;

  const double n = static_cast<double>(warm_q.size());
  auto& o = *out;
  o["file"] = args.input;
  o["file_bytes"] = reader->container().file().size();
  o["voxels"] = grid.size();
  o["field_block_voxels"] = tiling.max_block_voxels();
  o["cache_bytes"] = reader->cache_bytes();
  o["queries"] = warm_q.size();
  o["working_set_blocks"] = working;
  o["warm_queries_per_s"] = n / warm_s;
  o["cold_query_us"] = cold_us;
  o["cold_blocks_decoded"] = after_cold.blocks_decoded;
  o["array_queries_per_s"] = n / array_s;
  o["warm_slowdown_vs_array"] = warm_s / array_s;
  o["warm_blocks_decoded"] = warm_loads;
  o["answers_match_array"] = same;
  o["neighbourhood3_us"] = neighbourhood_us[0];
  o["neighbourhood5_us"] = neighbourhood_us[1];
  o["rss_bytes"] = rss.total;
  o["rss_anon_bytes"] = rss.anon;
  o["rss_file_bytes"] = rss.file;
  o["stats"] = {{"blocks_decoded", stats.blocks_decoded}, {"cache_hits", stats.cache_hits},
                {"evictions", stats.evictions}, {"bytes_read", stats.bytes_read}};
  o["checksum"] = sink;  // keeps the timed loops from being optimised away
  if (!same) return Status::internal("the reader's answers differ from the array's");
  return Status::ok();
}

CommandRegistration registration{"bench", 90, [](CLI::App& root, int& exit_code) {
  auto* bench = root.add_subcommand("bench", "Benchmarks against a peer in the same run, printed as JSON");
  bench->require_subcommand(1);
  auto args = std::make_shared<BenchQueryArgs>();
  auto* query = bench->add_subcommand("query", "The region-of-interest reader against a plain array in memory");
  query->footer(kBenchQueryFooter);
  query->add_option("MAP", args->input, "the .cspz file")->required();
  query->add_option("--queries", args->queries, "warm queries to time")->capture_default_str();
  query->add_option("--cache-bytes", args->cache_bytes, "the reader's cache budget")->capture_default_str();
  query->add_option("--seed", args->seed, "seed of the random queries")->capture_default_str();
  query->callback([args, &exit_code] {
    nlohmann::ordered_json out;
    const Status st = bench_query(*args, &out);
    if (!st.is_ok()) {
      print_error("bench query", st.to_string());
      exit_code = exit_code_for(st);
      return;
    }
    std::cout << out.dump(2) << "\n";
    exit_code = 0;
  });
}};

}  // namespace
}  // namespace cspz::tool
