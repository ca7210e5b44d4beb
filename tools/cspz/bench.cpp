// cspz bench: measurements printed as JSON, each against a peer run in the same process.
//   cspz bench query MAP.cspz   the region-of-interest reader against a plain array in memory
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "command.h"
#include "cspz/box_decoder.h"
#include "cspz/codec.h"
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
  cold_block_decode_us  the peer of cold_query_us: the same blocks read and decoded whole by the
                        field's decoder (a cold query answered from a block's sparse form skips
                        the decode; cold_blocks_sparse counts those)
  answers_match_array   the warm answers equal the array's bit for bit (blocks answered from
                        their sparse form agree to float rounding: max_difference_vs_array)
  neighbourhood3_us, neighbourhood5_us  neighbourhood(q, 1) and (q, 2) (3^n and 5^n voxels) at
                        random q anywhere in the grid, continuing with the same cache
  rss_bytes             resident memory after the reader's runs, before the array is decoded;
                        rss_anon_bytes is what is not a mapped file; reader_rss_anon_bytes and
                        reader_rss_file_bytes are what opening and querying the reader added
                        (the queries are drawn before it opens))";

struct BenchQueryArgs {
  std::string input;
  int64_t queries = 200000;
  size_t cache_bytes = ReaderOptions{}.cache_bytes;
  uint64_t seed = 1;
};

// Wall time and this process's CPU time since construction. The machines are shared, so both
// are printed: wall time includes waiting for a core, CPU time does not.
struct Stopwatch {
  using Clock = std::chrono::steady_clock;
  Clock::time_point wall0 = Clock::now();
  double cpu0 = cpu_seconds();
  static double cpu_seconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
  }
  double wall() const { return std::chrono::duration<double>(Clock::now() - wall0).count(); }
  double cpu() const { return cpu_seconds() - cpu0; }
};
struct Timing {
  double wall, cpu;
};
Timing stop(const Stopwatch& w) { return {w.wall(), w.cpu()}; }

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
  for (int a = 0; a < rank; ++a)
    v[a] = box.lo[a] + static_cast<int64_t>(rng() % static_cast<uint64_t>(box.hi[a] - box.lo[a]));
  return v;
}

Status bench_query(const BenchQueryArgs& args, nlohmann::ordered_json* out) {
  if (args.queries < 1) return Status::invalid_argument("--queries must be at least 1");
  // Every query is drawn before the reader opens, from a container of its own, so that the
  // resident memory the reader adds can be told from the benchmark's own arrays.
  const ReaderOptions options{.cache_bytes = args.cache_bytes};
  CSPZ_ASSIGN_OR_RETURN(auto probe, ContainerReader::open(args.input));
  const Grid& grid = probe->metadata().grid;
  const int rank = grid.rank();
  const BlockTiling& tiling = probe->tiling(Section::kField);
  std::mt19937_64 rng(args.seed);

  // Cold: one query into each of up to 1000 distinct blocks, in random order.
  std::vector<int64_t> blocks(static_cast<size_t>(tiling.block_count()));
  std::iota(blocks.begin(), blocks.end(), 0);
  std::shuffle(blocks.begin(), blocks.end(), rng);
  const size_t cold_n = std::min<size_t>(1000, blocks.size());
  std::vector<std::vector<double>> cold_q;
  for (size_t i = 0; i < cold_n; ++i)
    cold_q.push_back(angles_in(grid, random_voxel_in(tiling.block_box(blocks[i]), rank, rng), rng));
  // Warm: a working set of 90% of the blocks the field's share of the cache holds (the budget is
  // split in proportion to the decoded block sizes of the field and the mask).
  const auto field_block_bytes = static_cast<double>(tiling.max_block_voxels() * 4);
  const auto mask_block_bytes = static_cast<double>(probe->tiling(Section::kMask).max_block_voxels());
  const auto budget =
      static_cast<double>(std::max(args.cache_bytes, static_cast<size_t>(field_block_bytes + mask_block_bytes)));
  const auto field_slots = static_cast<size_t>(0.9 * budget / (field_block_bytes + mask_block_bytes));
  const size_t working = std::clamp<size_t>(field_slots, 1, blocks.size());
  std::vector<std::vector<double>> warm_q;
  for (int64_t i = 0; i < args.queries; ++i) {
    const int64_t b = blocks[static_cast<size_t>(rng() % working)];
    warm_q.push_back(angles_in(grid, random_voxel_in(tiling.block_box(b), rank, rng), rng));
  }
  // Neighbourhoods at random centres anywhere in the grid.
  constexpr int kCentres = 200;
  std::vector<std::vector<double>> centres;
  for (int i = 0; i < 2 * kCentres; ++i)
    centres.push_back(angles_in(grid, random_voxel_in(grid.whole(), rank, rng), rng));
  std::vector<float> reader_values(warm_q.size()), array_values(warm_q.size());
  Region region;
  float value = 0;
  double sink = 0;

  const Resident before_open = resident_memory();
  CSPZ_ASSIGN_OR_RETURN(auto reader, Reader::open(args.input, options));
  Stopwatch watch;
  for (const auto& q : cold_q) {
    CSPZ_RETURN_IF_ERROR(reader->value(q, Interpolation::kNearest, &value));
    sink += value;
  }
  const Timing cold = stop(watch);
  const ReaderStats after_cold = reader->stats();

  for (const auto& q : warm_q) CSPZ_RETURN_IF_ERROR(reader->value(q, Interpolation::kNearest, &value));
  const ReaderStats before_warm = reader->stats();
  watch = Stopwatch();
  for (size_t i = 0; i < warm_q.size(); ++i)
    CSPZ_RETURN_IF_ERROR(reader->value(warm_q[i], Interpolation::kNearest, &reader_values[i]));
  const Timing warm = stop(watch);
  const uint64_t warm_loads = reader->stats().blocks_decoded - before_warm.blocks_decoded;

  Timing neighbourhood[2] = {};
  for (int r = 1; r <= 2; ++r) {
    watch = Stopwatch();
    for (int i = 0; i < kCentres; ++i) {
      CSPZ_RETURN_IF_ERROR(reader->neighbourhood(centres[static_cast<size_t>((r - 1) * kCentres + i)], r, &region));
      sink += region.field[0];
    }
    neighbourhood[r - 1] = stop(watch);
  }
  const Resident rss = resident_memory();
  const ReaderStats stats = reader->stats();

  // The peer: the same warm queries on the field decoded into a plain array.
  CSPZ_ASSIGN_OR_RETURN(const SampledSpace full, decode_space(reader->container()));
  watch = Stopwatch();
  for (size_t i = 0; i < warm_q.size(); ++i) {
    CSPZ_ASSIGN_OR_RETURN(const Coord v, grid.nearest_voxel(warm_q[i]));
    array_values[i] = full.field[static_cast<size_t>(grid.flat_index(v))];
  }
  const Timing array = stop(watch);
  const bool same = std::memcmp(reader_values.data(), array_values.data(), array_values.size() * sizeof(float)) == 0;
  // Blocks answered from their sparse form agree with the decode to float rounding only.
  double max_difference = 0.0, max_abs_value = 0.0;
  for (size_t i = 0; i < warm_q.size(); ++i) {
    max_difference = std::max(max_difference, std::abs(static_cast<double>(reader_values[i]) - array_values[i]));
    max_abs_value = std::max(max_abs_value, std::abs(static_cast<double>(array_values[i])));
  }

  // A second peer: the cold blocks decoded whole by the field's decoder, as a reader that
  // always decodes would (read and checksum included).
  CSPZ_ASSIGN_OR_RETURN(const auto decoder, make_field_decoder(reader->container()));
  std::vector<float> block_values(static_cast<size_t>(tiling.max_block_voxels()));
  watch = Stopwatch();
  for (size_t i = 0; i < cold_n; ++i) {
    std::span<const uint8_t> bytes;
    CSPZ_RETURN_IF_ERROR(reader->container().read_block(Section::kField, blocks[i], nullptr, &bytes));
    const auto n = static_cast<size_t>(tiling.block_voxels(blocks[i]));
    CSPZ_RETURN_IF_ERROR(decoder->decode_block(blocks[i], bytes, std::span<float>(block_values.data(), n)));
    sink += block_values[0];
  }
  const Timing cold_decode = stop(watch);

  const double n = static_cast<double>(warm_q.size());
  auto& o = *out;
  o["file"] = args.input;
  o["file_bytes"] = reader->container().file().size();
  o["voxels"] = grid.size();
  o["field_block_voxels"] = tiling.max_block_voxels();
  o["cache_bytes"] = reader->cache_bytes();
  o["queries"] = warm_q.size();
  o["working_set_blocks"] = working;
  const double cold_n_d = static_cast<double>(cold_n), centre_n = kCentres;
  o["warm_queries_per_s"] = n / warm.wall;
  o["cold_query_us"] = cold.wall * 1e6 / cold_n_d;
  o["cold_block_decode_us"] = cold_decode.wall * 1e6 / cold_n_d;
  o["array_queries_per_s"] = n / array.wall;
  o["warm_slowdown_vs_array"] = warm.wall / array.wall;
  o["neighbourhood3_us"] = neighbourhood[0].wall * 1e6 / centre_n;
  o["neighbourhood5_us"] = neighbourhood[1].wall * 1e6 / centre_n;
  // The same figures from CPU time (the process is single-threaded here).
  o["cpu"] = {{"warm_queries_per_s", n / warm.cpu},
              {"cold_query_us", cold.cpu * 1e6 / cold_n_d},
              {"cold_block_decode_us", cold_decode.cpu * 1e6 / cold_n_d},
              {"array_queries_per_s", n / array.cpu},
              {"warm_slowdown_vs_array", warm.cpu / array.cpu},
              {"neighbourhood3_us", neighbourhood[0].cpu * 1e6 / centre_n},
              {"neighbourhood5_us", neighbourhood[1].cpu * 1e6 / centre_n}};
  o["cold_blocks_decoded"] = after_cold.blocks_decoded;
  o["cold_blocks_sparse"] = after_cold.blocks_sparse;
  o["warm_blocks_decoded"] = warm_loads;
  o["answers_match_array"] = same;
  o["max_difference_vs_array"] = max_difference;
  o["rss_bytes"] = rss.total;
  o["rss_anon_bytes"] = rss.anon;
  o["reader_rss_anon_bytes"] = rss.anon - before_open.anon;
  o["reader_rss_file_bytes"] = rss.file - before_open.file;
  o["rss_file_bytes"] = rss.file;
  o["stats"] = {{"blocks_decoded", stats.blocks_decoded},
                {"blocks_sparse", stats.blocks_sparse},
                {"cache_hits", stats.cache_hits},
                {"evictions", stats.evictions},
                {"bytes_read", stats.bytes_read}};
  o["checksum"] = sink;  // keeps the timed loops from being optimised away
  // Float rounding is far below this; a difference beyond it is a wrong answer.
  if (max_difference > 1e-5 * max_abs_value) {
    return Status::internal("the reader's answers differ from the array's by " + std::to_string(max_difference));
  }
  return Status::ok();
}

CommandRegistration registration{
    "bench", 90, [](CLI::App& root, int& exit_code) {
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
