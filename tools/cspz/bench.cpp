// cspz bench: measurements printed as JSON, each against a peer run in the same process.
//   cspz bench query MAP.cspz [--json]   a planner's query (value and is_free) through the reader and
//                                        the C API, against the decoded field and mask as plain
//                                        arrays
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iostream>
#include <memory>
#include <memory_resource>
#include <nlohmann/json.hpp>
#include <numeric>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "command.h"
#include "cspz/box_decoder.h"
#include "cspz/codec.h"
#include "cspz/cspz.h"
#include "cspz/reader.h"

namespace cspz::tool {
namespace {

constexpr const char* kBenchQueryFooter =
    R"(Prints the figures below one per line ("name value", nested names joined by dots), or with
--json as one JSON object. Every figure is measured in this run. A query is the planner's: value
(nearest) plus is_free at the same angles, unless a key says value or is_free alone.
  cold_query_us         one query whose field block and mask block are both not cached (the
                        file's pages may be resident: this is the reader's own cost), mean over
                        cold_queries queries, each into a distinct block of the finer of the two
                        tilings (at most --cold-blocks); when a query's block of the other tiling
                        is already cached, the next queries go to a fresh reader (cold_readers
                        counts them), opened untimed as a controller's would be: on the file
                        mapped once, its caches in memory written once that each reader takes
                        over in turn
  open_us               Reader::open of those fresh readers (the file mapped, their memory
                        given), mean over cold_readers: what a controller pays once
  cold_value_us, cold_is_free_us  the same queries asking value alone and is_free alone, each on
                        fresh readers of its own
  cold_query_us_c_api   the same queries through the C API (cspz_open on the file in memory with
                        work memory of cspz_work_size bytes, written once; a fresh open where the
                        reader's was); cold_value_us_c_api asks value alone
  cold_loads            for each of query, value and is_free: queries, readers, blocks_decoded,
                        blocks_sparse and cache_hits from the reader's counters over the cold
                        queries; the bench fails unless no lookup hit the cache and the loads are
                        one field block per value and one mask block per is_free whose block is
                        mixed (cold_mask_blocks_uniform counts the queries whose mask block is
                        all free or all forbidden, answered without a load; an analytic mask
                        loads none: the robot model answers each voxel, and
                        mask_answered_per_voxel is true); a field of one block that the reader
                        loads when it opens (a tensor train: field_loaded_at_open is true) is
                        then cached for every query, whose lookups must all hit it
  cold_block_decode_us  the peer of cold_value_us: the distinct field blocks of the cold queries
                        read and decoded whole by the field's decoder (a cold value answered from
                        a block's sparse form skips the decode); cold_blocks_decoded_whole: how many
  random_queries_per_s  queries uniform over the whole grid at --cache-bytes, after one untimed
                        pass of the same queries (random_queries: how many ran)
  array_random_queries_per_s  the same queries on the decoded field and mask as plain arrays
                        (float32 and uint8 per voxel, in memory)
  random_slowdown_vs_array  array_random_queries_per_s / random_queries_per_s
  warm_queries_per_s    queries inside a working set that fits the cache (cells of at most as
                        many field blocks and mask blocks as the cache keeps:
                        working_set_field_blocks, working_set_mask_blocks), after one pass has
                        loaded it; warm_blocks_decoded counts the loads during the timed pass
  array_queries_per_s   the same queries on the plain arrays
  warm_slowdown_vs_array  array_queries_per_s / warm_queries_per_s
  answers_match_array   the warm and random values equal the array's bit for bit and every
                        is_free answer equals the array's (values answered from a block's sparse
                        form agree to float rounding: max_difference_vs_array)
  neighbourhood3_us, neighbourhood5_us  neighbourhood(q, 1) and (q, 2) (3^n and 5^n voxels) at
                        random q anywhere in the grid, continuing with the same cache
  work_bytes            what cspz_work_size asks for at --cache-bytes (the C API's work memory);
                        work_bytes_parts splits it as Reader::cache_memory does at the C API's
                        one decode scratch (field_cache, mask_cache, mask_state,
                        decode_scratch) and c_reader, the rest: the C reader's own state
  file_bytes            the whole file
  rss_bytes             resident memory after the reader's warm, random and neighbourhood runs,
                        before the arrays are decoded; rss_anon_bytes is what is not a mapped
                        file; reader_rss_anon_bytes and reader_rss_file_bytes are what opening
                        and querying that reader added (the queries are drawn before it opens)
  stats                 that reader's counters at the end (ReaderStats; mask_tiles_held: the tiles
                        of a mask held whole, which then answer without a decode)
  file, voxels, field_block_voxels, mask_block_voxels, cache_bytes (the reader's budget rounded
                        to whole blocks); checksum sums the answers so that no timed loop is
                        optimised away
cpu holds the timed figures from process CPU time. --budget-seconds bounds each timed run of the
reader (each cold run, the warm and random passes, each neighbourhood run): it stops early, and
the counts say how many queries ran (random_queries, queries, cold_loads, neighbourhoods); the
array peers run all --queries, and the answers compared are those the reader gave.)";

struct BenchQueryArgs {
  std::string input;
  int64_t queries = 200000;
  size_t cache_bytes = ReaderOptions{}.cache_bytes;
  int64_t cold_blocks = 1000;
  double budget_seconds = 10;
  uint64_t seed = 1;
  bool json = false;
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
  double wall = 0, cpu = 0;
  Timing& operator+=(const Timing& o) {
    wall += o.wall;
    cpu += o.cpu;
    return *this;
  }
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

using Queries = std::vector<std::vector<double>>;

// The planner's two answers at one place.
struct Answers {
  std::vector<float> value;
  std::vector<uint8_t> free;
  explicit Answers(size_t n) : value(n), free(n) {}
};

// Both questions at q to the reader.
Status ask_reader(const Reader& reader, const std::vector<double>& q, float* value, uint8_t* free) {
  bool f = false;
  CSPZ_RETURN_IF_ERROR(reader.value(q, Interpolation::kNearest, value));
  CSPZ_RETURN_IF_ERROR(reader.is_free(q, &f));
  *free = f;
  return Status::ok();
}

// Asks the reader queries[0..), stopping once `budget` seconds of wall time have passed (checked
// every 16 queries); *done is how many were asked.
Status time_reader(const Reader& reader, const Queries& queries, double budget, Answers* out, Timing* t, size_t* done) {
  Stopwatch w;
  size_t i = 0;
  for (; i < queries.size(); ++i) {
    if (i % 16 == 0 && i > 0 && w.wall() > budget) break;
    CSPZ_RETURN_IF_ERROR(ask_reader(reader, queries[i], &out->value[i], &out->free[i]));
  }
  *t = stop(w);
  *done = i;
  return Status::ok();
}

// The same questions on the decoded arrays.
Status time_array(const SampledSpace& full, const Queries& queries, Answers* out, Timing* t) {
  Stopwatch w;
  for (size_t i = 0; i < queries.size(); ++i) {
    CSPZ_ASSIGN_OR_RETURN(const Coord v, full.grid.nearest_voxel(queries[i]));
    const auto at = static_cast<size_t>(full.grid.flat_index(v));
    out->value[i] = full.field[at];
    out->free[i] = full.forbidden[at] == 0;
  }
  *t = stop(w);
  return Status::ok();
}

// How the reader's answers compare with the array's over the first n.
struct Agreement {
  bool bit_equal = true;
  bool free_equal = true;
  double max_difference = 0, max_abs_value = 0;
  void add(const Answers& reader, const Answers& array, size_t n) {
    for (size_t i = 0; i < n; ++i) {
      bit_equal = bit_equal && std::memcmp(&reader.value[i], &array.value[i], sizeof(float)) == 0;
      free_equal = free_equal && reader.free[i] == array.free[i];
      max_difference = std::max(max_difference, std::abs(static_cast<double>(reader.value[i]) - array.value[i]));
      max_abs_value = std::max(max_abs_value, std::abs(static_cast<double>(array.value[i])));
    }
  }
};

// The cold queries: each into a distinct block of the finer tiling; `starts` cuts them into the
// runs of one reader each, so that no query's field block or mask block is one an earlier
// query of its run loaded (the field's may be, when the reader loads it at open:
// `field_at_open`).
struct ColdPlan {
  Queries queries;
  std::vector<int64_t> field_block, mask_block;  // of each query
  std::vector<Coord> voxels;                     // of each query
  std::vector<size_t> starts;                    // of each reader's run, then queries.size()
};

ColdPlan plan_cold(const Grid& grid, const BlockTiling& field, const BlockTiling& mask, int64_t max_queries,
                   bool field_at_open, std::mt19937_64& rng) {
  const BlockTiling& finer = field.block_count() >= mask.block_count() ? field : mask;
  std::vector<int64_t> blocks(static_cast<size_t>(finer.block_count()));
  std::iota(blocks.begin(), blocks.end(), 0);
  std::shuffle(blocks.begin(), blocks.end(), rng);
  blocks.resize(static_cast<size_t>(std::min<int64_t>(max_queries, finer.block_count())));
  ColdPlan plan;
  std::set<int64_t> field_loaded, mask_loaded;  // by the current reader's run
  for (const int64_t b : blocks) {
    const Coord v = random_voxel_in(finer.block_box(b), grid.rank(), rng);
    const int64_t fb = field.block_of_voxel(v), mb = mask.block_of_voxel(v);
    if (plan.starts.empty() || (!field_at_open && field_loaded.count(fb)) || mask_loaded.count(mb)) {
      plan.starts.push_back(plan.queries.size());
      field_loaded.clear();
      mask_loaded.clear();
    }
    field_loaded.insert(fb);
    mask_loaded.insert(mb);
    plan.queries.push_back(angles_in(grid, v, rng));
    plan.field_block.push_back(fb);
    plan.mask_block.push_back(mb);
    plan.voxels.push_back(v);
  }
  plan.starts.push_back(plan.queries.size());
  return plan;
}

enum class Ask { kQuery, kValue, kIsFree };

// A cold run's time and the reader's counters over its queries.
struct ColdRun {
  Timing time;
  Timing open;  // the readers' Reader::open
  size_t queries = 0, readers = 0;
  uint64_t decoded = 0, sparse = 0, hits = 0;
  nlohmann::json counts() const {
    return {{"queries", queries},
            {"readers", readers},
            {"blocks_decoded", decoded},
            {"blocks_sparse", sparse},
            {"cache_hits", hits}};
  }
};

// Memory aligned to 64 bytes and written once, as a controller's static pool is, so that a
// fresh reader taking it over pays no page fault.
struct Pool {
  size_t bytes = 0;
  std::unique_ptr<void, decltype(&std::free)> memory{nullptr, &std::free};
};

Result<Pool> make_pool(size_t bytes) {
  Pool p;
  p.bytes = bytes;
  const size_t rounded = (bytes + 63) / 64 * 64;
  p.memory.reset(std::aligned_alloc(64, rounded));
  if (p.memory == nullptr) return Status::internal("cannot allocate " + std::to_string(bytes) + " bytes for a reader");
  std::memset(p.memory.get(), 0, rounded);
  return p;
}

// The plan's queries, each reader's run on a reader opened for it, until `budget` seconds of
// timed queries. The readers share the file, mapped once, and take their caches from `pool` in
// turn, as a controller's readers would.
Status run_cold(const std::shared_ptr<RandomAccessFile>& file, const ReaderOptions& options, Pool& pool,
                const ColdPlan& plan, Ask ask, double budget, double* sink, ColdRun* run) {
  for (size_t r = 0; r + 1 < plan.starts.size() && run->time.wall < budget; ++r) {
    std::pmr::monotonic_buffer_resource memory(pool.memory.get(), pool.bytes, std::pmr::null_memory_resource());
    Stopwatch opening;
    CSPZ_ASSIGN_OR_RETURN(const auto reader, Reader::open(file, options, &memory));
    run->open += stop(opening);
    const ReaderStats before = reader->stats();
    Stopwatch w;
    size_t i = plan.starts[r];
    for (; i < plan.starts[r + 1] && run->time.wall + w.wall() < budget; ++i) {
      float value = 0;
      bool free = false;
      if (ask != Ask::kIsFree) CSPZ_RETURN_IF_ERROR(reader->value(plan.queries[i], Interpolation::kNearest, &value));
      if (ask != Ask::kValue) CSPZ_RETURN_IF_ERROR(reader->is_free(plan.queries[i], &free));
      *sink += value + free;
    }
    run->time += stop(w);
    const ReaderStats after = reader->stats();
    run->queries += i - plan.starts[r];
    run->readers += 1;
    run->decoded += after.blocks_decoded - before.blocks_decoded;
    run->sparse += after.blocks_sparse - before.blocks_sparse;
    run->hits += after.cache_hits - before.cache_hits;
  }
  return Status::ok();
}

// The mask as the reader caches it: the codec's tiles, bound to copies of the section's blocks,
// when it has them (MaskTileAccess), else the section's blocks.
struct MaskUnits {
  std::unique_ptr<MaskDecoder> decoder;
  std::vector<std::vector<uint8_t>> blocks;  // what a tiled decoder is bound to
  MaskTileAccess* tiles = nullptr;
  const BlockTiling* tiling = nullptr;
};

Result<MaskUnits> mask_units(const ContainerReader& container) {
  MaskUnits u;
  CSPZ_ASSIGN_OR_RETURN(u.decoder, make_mask_decoder(container));
  u.tiling = &container.tiling(Section::kMask);
  u.tiles = u.decoder->tile_access();
  if (u.tiles == nullptr) return u;
  const int64_t n = u.tiling->block_count();
  std::vector<std::span<const uint8_t>> spans;
  std::vector<uint8_t> scratch(container.max_block_bytes(Section::kMask));
  for (int64_t b = 0; b < n; ++b) {
    std::span<const uint8_t> bytes;
    CSPZ_RETURN_IF_ERROR(container.read_block(Section::kMask, b, scratch.data(), &bytes));
    u.blocks.emplace_back(bytes.begin(), bytes.end());
  }
  for (const auto& b : u.blocks) spans.emplace_back(b);
  CSPZ_RETURN_IF_ERROR(u.tiles->bind(spans, std::pmr::get_default_resource()));
  u.tiling = &u.tiles->tiles();
  return u;
}

// Whether each cold query's is_free loads its mask unit: not when the mask codec tells that it
// is all free or all forbidden (from a block's bytes, or the class of the tile or cell that
// holds the voxel), nor when it answers
// voxels alone (the analytic scheme): the reader then answers from that.
Result<std::vector<uint8_t>> mask_loads(const ContainerReader& container, const MaskUnits& units,
                                        const ColdPlan& plan) {
  if (units.decoder->voxel_oracle() != nullptr) return std::vector<uint8_t>(plan.queries.size(), 0);
  std::vector<uint8_t> loads(plan.queries.size(), 1);
  if (units.tiles != nullptr) {
    for (size_t i = 0; i < loads.size(); ++i)
      loads[i] = units.tiles->voxel_class(plan.voxels[i]) == MaskBlockClass::kMixed;
    return loads;
  }
  const MaskBlockClassifier* classifier = units.decoder->classifier();
  if (classifier == nullptr) return loads;
  std::vector<uint8_t> scratch(container.max_block_bytes(Section::kMask));
  for (size_t i = 0; i < loads.size(); ++i) {
    std::span<const uint8_t> bytes;
    if (container.stores_blocks(Section::kMask)) {
      CSPZ_RETURN_IF_ERROR(container.read_block(Section::kMask, plan.mask_block[i], scratch.data(), &bytes));
    }
    CSPZ_ASSIGN_OR_RETURN(const MaskBlockClass c, classifier->block_class(plan.mask_block[i], bytes));
    loads[i] = c == MaskBlockClass::kMixed;
  }
  return loads;
}

// The reader's counters against what the cold queries must have loaded: each value its field
// block (or, when the reader loaded the field at open, a hit on it, and at most one decode of it
// in place per reader, where the budget holds it decoded: the cost rule), each is_free its mask
// unit when that is mixed.
Status check_cold(const char* what, const ColdRun& run, Ask ask, const std::vector<uint8_t>& mask_load,
                  bool field_at_open) {
  const uint64_t mask =
      std::accumulate(mask_load.begin(), mask_load.begin() + static_cast<ptrdiff_t>(run.queries), uint64_t{0});
  const uint64_t values = ask != Ask::kIsFree ? run.queries : 0;
  const uint64_t want = (field_at_open ? 0 : values) + (ask != Ask::kValue ? mask : 0);
  const uint64_t in_place = field_at_open && values > 0 ? run.readers : 0;
  const uint64_t want_hits = field_at_open ? values : 0;
  const uint64_t loads = run.decoded + run.sparse;
  if (run.queries == 0 || run.hits != want_hits || loads < want || loads > want + in_place) {
    return Status::internal(std::string("the cold ") + what +
                            " queries were not cold: " + std::to_string(run.decoded + run.sparse) + " blocks loaded (" +
                            std::to_string(want) + " expected), " + std::to_string(run.hits) + " cache hits (" +
                            std::to_string(want_hits) + " expected)");
  }
  return Status::ok();
}

// The sparse form's bytes of a one-block field (SparseFieldForm::sparse_bytes), 0 when unknown.
size_t resident_field_bytes(const ContainerReader& container, const FieldDecoder& field) {
  std::span<const uint8_t> bytes;
  if (field.sparse_form() == nullptr || !container.read_block(Section::kField, 0, nullptr, &bytes).is_ok()) return 0;
  const Result<size_t> n = field.sparse_form()->sparse_bytes(0, bytes);
  return n.is_ok() ? *n : 0;
}

// Whether a reader of the file loads its field at open (a one-block field held in sparse form).
Result<bool> field_loaded_at_open(const std::string& path, const ReaderOptions& options) {
  CSPZ_ASSIGN_OR_RETURN(const auto reader, Reader::open(path, options));
  const ReaderStats s = reader->stats();
  return s.blocks_decoded + s.blocks_sparse > 0;
}

// The file's bytes and work memory of cspz_work_size for the C API.
struct CApiMemory {
  std::vector<uint8_t> file;
  Pool work;
};

Result<CApiMemory> c_api_memory(const std::string& path, size_t cache_bytes) {
  CApiMemory m;
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  m.file.resize(in ? static_cast<size_t>(in.tellg()) : 0);
  if (!in.seekg(0) || !in.read(reinterpret_cast<char*>(m.file.data()), static_cast<std::streamsize>(m.file.size())))
    return Status::io_error(path + ": cannot read the file for the C API");
  cspz_error error{};
  size_t work_bytes = 0;
  if (cspz_work_size(m.file.data(), m.file.size(), cache_bytes, &work_bytes, &error) != CSPZ_OK) {
    return Status::internal(std::string("cspz_work_size: ") + error.message);
  }
  CSPZ_ASSIGN_OR_RETURN(m.work, make_pool(work_bytes));
  return m;
}

// The cold queries through the C API, one cspz_open per reader's run of the plan.
Status run_cold_c_api(CApiMemory& m, size_t cache_bytes, const ColdPlan& plan, Ask ask, double budget, double* sink,
                      ColdRun* run) {
  cspz_error error{};
  for (size_t r = 0; r + 1 < plan.starts.size() && run->time.wall < budget; ++r) {
    cspz_reader* reader = nullptr;
    if (cspz_open(m.file.data(), m.file.size(), cache_bytes, m.work.memory.get(), m.work.bytes, &reader, &error) !=
        CSPZ_OK)
      return Status::internal(std::string("cspz_open: ") + error.message);
    std::unique_ptr<cspz_reader, decltype(&cspz_close)> owned(reader, &cspz_close);
    Stopwatch w;
    size_t i = plan.starts[r];
    for (; i < plan.starts[r + 1] && run->time.wall + w.wall() < budget; ++i) {
      const std::vector<double>& q = plan.queries[i];
      float value = 0;
      int free = 0;
      if ((ask != Ask::kIsFree && cspz_value(reader, q.data(), q.size(), CSPZ_NEAREST, &value, &error) != CSPZ_OK) ||
          (ask != Ask::kValue && cspz_is_free(reader, q.data(), q.size(), &free, &error) != CSPZ_OK)) {
        return Status::internal(std::string("C API query: ") + error.message);
      }
      *sink += value + free;
    }
    run->time += stop(w);
    run->queries += i - plan.starts[r];
    run->readers += 1;
  }
  return Status::ok();
}

// Cells (a field block's box cut by a mask block's) of a working set that the cache holds at
// once: at most field_slots field blocks and mask_slots mask blocks among them.
std::vector<IndexBox> working_cells(const Grid& grid, const BlockTiling& field, const BlockTiling& mask,
                                    size_t field_slots, size_t mask_slots, std::mt19937_64& rng,
                                    std::pair<size_t, size_t>* blocks) {
  std::set<int64_t> f, m;
  std::set<std::pair<int64_t, int64_t>> seen;
  std::vector<IndexBox> cells;
  const size_t tries = 20 * std::max(field_slots, mask_slots) + 100;
  for (size_t t = 0; t < tries; ++t) {
    const Coord v = random_voxel_in(grid.whole(), grid.rank(), rng);
    const int64_t fb = field.block_of_voxel(v), mb = mask.block_of_voxel(v);
    if (!seen.insert({fb, mb}).second) continue;
    if (f.size() + (f.count(fb) == 0) > field_slots || m.size() + (m.count(mb) == 0) > mask_slots) continue;
    f.insert(fb);
    m.insert(mb);
    cells.push_back(intersection(grid.rank(), field.block_box(fb), mask.block_box(mb)));
  }
  *blocks = {f.size(), m.size()};
  return cells;
}

// How many blocks of each section the cache keeps, from the budget split of cspz/reader.h (the
// budget in proportion to the decoded block sizes; half of it for the field when a decoded field
// block exceeds it and the codec has a sparse form; all but the field's sparse form for the mask
// when the field is one block loaded at open, of `field_at_open_bytes`, and the budget does not
// hold it decoded), 90% of it to stay clear of rounding.
std::pair<size_t, size_t> cache_slots(const ContainerReader& container, const BlockTiling& mask_units,
                                      size_t cache_bytes, bool sparse_form, size_t field_at_open_bytes) {
  const auto f = static_cast<double>(container.tiling(Section::kField).max_block_voxels() * 4);
  const auto m = static_cast<double>(mask_units.max_block_voxels());
  const auto budget = 0.9 * static_cast<double>(cache_bytes);
  auto at_least_one = [](double slots) { return std::max<size_t>(1, static_cast<size_t>(slots)); };
  if (field_at_open_bytes > 0 && f + m > static_cast<double>(cache_bytes))
    return {1, at_least_one((budget - static_cast<double>(field_at_open_bytes)) / m)};
  if (sparse_form && cache_bytes > 0 && f > static_cast<double>(cache_bytes)) return {1, at_least_one(budget / 2 / m)};
  return {at_least_one(budget / (f + m)), at_least_one(budget / (f + m))};
}

double per_s(size_t n, double seconds) { return static_cast<double>(n) / seconds; }
double us_each(const Timing& t, size_t n, bool cpu) { return (cpu ? t.cpu : t.wall) * 1e6 / static_cast<double>(n); }

Status bench_query(const BenchQueryArgs& args, nlohmann::ordered_json* out) {
  if (args.queries < 1) return Status::invalid_argument("--queries must be at least 1");
  if (args.cold_blocks < 1) return Status::invalid_argument("--cold-blocks must be at least 1");
  if (!(args.budget_seconds > 0)) return Status::invalid_argument("--budget-seconds must be positive");
  // Every query is drawn before the reader opens, from a container of its own, so that the
  // resident memory the reader adds can be told from the benchmark's own arrays.
  const ReaderOptions options{.cache_bytes = args.cache_bytes};
  const double budget = args.budget_seconds;
  CSPZ_ASSIGN_OR_RETURN(auto probe, ContainerReader::open(args.input));
  const Grid& grid = probe->metadata().grid;
  const int rank = grid.rank();
  const BlockTiling& field_tiling = probe->tiling(Section::kField);
  CSPZ_ASSIGN_OR_RETURN(const MaskUnits units, mask_units(*probe));
  const BlockTiling& mask_tiling = *units.tiling;
  std::mt19937_64 rng(args.seed);
  const auto n = static_cast<size_t>(args.queries);

  CSPZ_ASSIGN_OR_RETURN(const bool field_at_open, field_loaded_at_open(args.input, options));
  const ColdPlan cold_plan = plan_cold(grid, field_tiling, mask_tiling, args.cold_blocks, field_at_open, rng);
  CSPZ_ASSIGN_OR_RETURN(const std::vector<uint8_t> mask_load, mask_loads(*probe, units, cold_plan));
  CSPZ_ASSIGN_OR_RETURN(const auto field_decoder, make_field_decoder(*probe));
  const auto [field_slots, mask_slots] =
      cache_slots(*probe, mask_tiling, args.cache_bytes, field_decoder->sparse_form() != nullptr,
                  field_at_open ? resident_field_bytes(*probe, *field_decoder) : 0);
  std::pair<size_t, size_t> working_blocks;
  const std::vector<IndexBox> cells =
      working_cells(grid, field_tiling, mask_tiling, field_slots, mask_slots, rng, &working_blocks);
  Queries warm_q, random_q;
  for (size_t i = 0; i < n; ++i) {
    warm_q.push_back(angles_in(grid, random_voxel_in(cells[rng() % cells.size()], rank, rng), rng));
    random_q.push_back(angles_in(grid, random_voxel_in(grid.whole(), rank, rng), rng));
  }
  // Neighbourhoods at random centres anywhere in the grid.
  constexpr int kCentres = 200;
  Queries centres;
  for (int i = 0; i < 2 * kCentres; ++i)
    centres.push_back(angles_in(grid, random_voxel_in(grid.whole(), rank, rng), rng));
  Answers warm_reader(n), warm_array(n), random_reader(n), random_array(n);
  Region region;
  double sink = 0;

  const Resident before_open = resident_memory();
  CSPZ_ASSIGN_OR_RETURN(auto reader, Reader::open(args.input, options));
  Timing warm, random, unused;
  size_t warm_n = 0, random_n = 0, unused_n = 0;
  CSPZ_RETURN_IF_ERROR(time_reader(*reader, warm_q, budget, &warm_reader, &unused, &unused_n));
  const ReaderStats before_warm = reader->stats();
  CSPZ_RETURN_IF_ERROR(time_reader(*reader, warm_q, budget, &warm_reader, &warm, &warm_n));
  const uint64_t warm_loads = reader->stats().blocks_decoded - before_warm.blocks_decoded;
  CSPZ_RETURN_IF_ERROR(time_reader(*reader, random_q, budget, &random_reader, &unused, &unused_n));
  CSPZ_RETURN_IF_ERROR(time_reader(*reader, random_q, budget, &random_reader, &random, &random_n));

  Timing neighbourhood[2] = {};
  size_t neighbourhood_n[2] = {};
  for (int r = 1; r <= 2; ++r) {
    Stopwatch w;
    size_t& done = neighbourhood_n[r - 1];
    for (; done < kCentres && w.wall() < budget; ++done) {
      CSPZ_RETURN_IF_ERROR(reader->neighbourhood(centres[static_cast<size_t>(r - 1) * kCentres + done], r, &region));
      sink += region.field[0];
    }
    neighbourhood[r - 1] = stop(w);
  }
  const Resident rss = resident_memory();
  const ReaderStats stats = reader->stats();

  // Cold: each kind of query on fresh readers of its own, then through the C API.
  ColdRun cold, cold_value, cold_is_free, cold_c_api, cold_value_c_api;
  CSPZ_ASSIGN_OR_RETURN(const std::shared_ptr<RandomAccessFile> file, PosixFile::open(args.input));
  CSPZ_ASSIGN_OR_RETURN(Pool pool, make_pool(Reader::cache_memory(*probe, options).total()));
  CSPZ_RETURN_IF_ERROR(run_cold(file, options, pool, cold_plan, Ask::kQuery, budget, &sink, &cold));
  CSPZ_RETURN_IF_ERROR(run_cold(file, options, pool, cold_plan, Ask::kValue, budget, &sink, &cold_value));
  CSPZ_RETURN_IF_ERROR(run_cold(file, options, pool, cold_plan, Ask::kIsFree, budget, &sink, &cold_is_free));
  CSPZ_RETURN_IF_ERROR(check_cold("value and is_free", cold, Ask::kQuery, mask_load, field_at_open));
  CSPZ_RETURN_IF_ERROR(check_cold("value", cold_value, Ask::kValue, mask_load, field_at_open));
  CSPZ_RETURN_IF_ERROR(check_cold("is_free", cold_is_free, Ask::kIsFree, mask_load, field_at_open));
  CSPZ_ASSIGN_OR_RETURN(CApiMemory c_api, c_api_memory(args.input, args.cache_bytes));
  CSPZ_RETURN_IF_ERROR(run_cold_c_api(c_api, args.cache_bytes, cold_plan, Ask::kQuery, budget, &sink, &cold_c_api));
  CSPZ_RETURN_IF_ERROR(
      run_cold_c_api(c_api, args.cache_bytes, cold_plan, Ask::kValue, budget, &sink, &cold_value_c_api));

  // The peers: the same queries on the field and the mask decoded into plain arrays.
  CSPZ_ASSIGN_OR_RETURN(const SampledSpace full, decode_space(reader->container()));
  Timing warm_on_array, random_on_array;
  CSPZ_RETURN_IF_ERROR(time_array(full, warm_q, &warm_array, &warm_on_array));
  CSPZ_RETURN_IF_ERROR(time_array(full, random_q, &random_array, &random_on_array));
  Agreement agree;
  agree.add(warm_reader, warm_array, warm_n);
  agree.add(random_reader, random_array, random_n);

  // And the cold value's: its distinct field blocks read and decoded whole by the field's
  // decoder, as a reader that always decodes would (read and checksum included).
  std::vector<int64_t> cold_fields(cold_plan.field_block.begin(),
                                   cold_plan.field_block.begin() + static_cast<ptrdiff_t>(cold_value.queries));
  std::sort(cold_fields.begin(), cold_fields.end());
  cold_fields.erase(std::unique(cold_fields.begin(), cold_fields.end()), cold_fields.end());
  std::vector<float> block_values(static_cast<size_t>(field_tiling.max_block_voxels()));
  Stopwatch watch;
  size_t decoded_n = 0;
  for (; decoded_n < cold_fields.size() && watch.wall() < budget; ++decoded_n) {
    const int64_t b = cold_fields[decoded_n];
    std::span<const uint8_t> bytes;
    CSPZ_RETURN_IF_ERROR(reader->container().read_block(Section::kField, b, nullptr, &bytes));
    const auto voxels = static_cast<size_t>(field_tiling.block_voxels(b));
    CSPZ_RETURN_IF_ERROR(field_decoder->decode_block(b, bytes, std::span<float>(block_values.data(), voxels)));
    sink += block_values[0];
  }
  const Timing cold_decode = stop(watch);

  const double centre_n[2] = {static_cast<double>(neighbourhood_n[0]), static_cast<double>(neighbourhood_n[1])};
  auto figures = [&](bool cpu) {
    auto secs = [cpu](const Timing& t) { return cpu ? t.cpu : t.wall; };
    const double random_per_s = per_s(random_n, secs(random)), array_random_per_s = per_s(n, secs(random_on_array));
    const double warm_per_s = per_s(warm_n, secs(warm)), array_warm_per_s = per_s(n, secs(warm_on_array));
    return nlohmann::ordered_json{
        {"open_us", us_each(cold.open, cold.readers, cpu)},
        {"cold_query_us", us_each(cold.time, cold.queries, cpu)},
        {"cold_value_us", us_each(cold_value.time, cold_value.queries, cpu)},
        {"cold_is_free_us", us_each(cold_is_free.time, cold_is_free.queries, cpu)},
        {"cold_query_us_c_api", us_each(cold_c_api.time, cold_c_api.queries, cpu)},
        {"cold_value_us_c_api", us_each(cold_value_c_api.time, cold_value_c_api.queries, cpu)},
        {"cold_block_decode_us", us_each(cold_decode, decoded_n, cpu)},
        {"random_queries_per_s", random_per_s},
        {"array_random_queries_per_s", array_random_per_s},
        {"random_slowdown_vs_array", array_random_per_s / random_per_s},
        {"warm_queries_per_s", warm_per_s},
        {"array_queries_per_s", array_warm_per_s},
        {"warm_slowdown_vs_array", array_warm_per_s / warm_per_s},
        {"neighbourhood3_us", secs(neighbourhood[0]) * 1e6 / centre_n[0]},
        {"neighbourhood5_us", secs(neighbourhood[1]) * 1e6 / centre_n[1]}};
  };
  auto& o = *out;
  o["file"] = args.input;
  o["file_bytes"] = reader->container().file().size();
  o["work_bytes"] = c_api.work.bytes;
  const ReaderMemory parts = Reader::cache_memory(*probe, {.cache_bytes = args.cache_bytes, .decode_scratches = 1});
  o["work_bytes_parts"] = {{"field_cache", parts.field_cache},
                           {"mask_cache", parts.mask_cache},
                           {"mask_state", parts.mask_state},
                           {"decode_scratch", parts.decode_scratch},
                           {"c_reader", c_api.work.bytes - parts.total()}};
  o["voxels"] = grid.size();
  o["field_block_voxels"] = field_tiling.max_block_voxels();
  o["mask_block_voxels"] = mask_tiling.max_block_voxels();
  o["cache_bytes"] = reader->cache_bytes();
  o.update(figures(false));
  // The same figures from CPU time (the process is single-threaded here).
  o["cpu"] = figures(true);
  o["cold_queries"] = cold.queries;
  o["cold_readers"] = cold.readers;
  o["field_loaded_at_open"] = field_at_open;
  const bool per_voxel = units.decoder->voxel_oracle() != nullptr;
  o["mask_answered_per_voxel"] = per_voxel;
  o["cold_mask_blocks_uniform"] =
      per_voxel ? 0
                : cold.queries - std::accumulate(mask_load.begin(),
                                                 mask_load.begin() + static_cast<ptrdiff_t>(cold.queries), size_t{0});
  o["cold_loads"] = {{"query", cold.counts()},
                     {"value", cold_value.counts()},
                     {"is_free", cold_is_free.counts()},
                     {"c_api", {{"queries", cold_c_api.queries}, {"readers", cold_c_api.readers}}},
                     {"c_api_value", {{"queries", cold_value_c_api.queries}, {"readers", cold_value_c_api.readers}}}};
  o["cold_blocks_decoded_whole"] = decoded_n;
  o["random_queries"] = random_n;
  o["queries"] = warm_n;
  o["working_set_field_blocks"] = working_blocks.first;
  o["working_set_mask_blocks"] = working_blocks.second;
  o["warm_blocks_decoded"] = warm_loads;
  o["neighbourhoods"] = {neighbourhood_n[0], neighbourhood_n[1]};
  o["answers_match_array"] = agree.bit_equal && agree.free_equal;
  o["max_difference_vs_array"] = agree.max_difference;
  o["rss_bytes"] = rss.total;
  o["rss_anon_bytes"] = rss.anon;
  o["reader_rss_anon_bytes"] = rss.anon - before_open.anon;
  o["reader_rss_file_bytes"] = rss.file - before_open.file;
  o["rss_file_bytes"] = rss.file;
  o["stats"] = {{"blocks_decoded", stats.blocks_decoded}, {"blocks_sparse", stats.blocks_sparse},
                {"cache_hits", stats.cache_hits},         {"evictions", stats.evictions},
                {"bytes_read", stats.bytes_read},         {"mask_tiles_held", stats.mask_tiles_held}};
  o["checksum"] = sink;  // keeps the timed loops from being optimised away
  if (!agree.free_equal) return Status::internal("the reader's is_free answers differ from the array's");
  // Float rounding is far below this; a difference beyond it is a wrong answer.
  if (agree.max_difference > 1e-5 * agree.max_abs_value) {
    return Status::internal("the reader's answers differ from the array's by " + std::to_string(agree.max_difference));
  }
  return Status::ok();
}

// The figures one per line, "name value", nested names joined by dots.
void print_text(const nlohmann::ordered_json& j, const std::string& prefix) {
  for (const auto& [key, value] : j.items()) {
    if (value.is_object()) {
      print_text(value, prefix + key + ".");
    } else {
      std::cout << prefix << key << " " << value.dump() << "\n";
    }
  }
}

CommandRegistration registration{
    "bench", 90, [](CLI::App& root, int& exit_code) {
      auto* bench = root.add_subcommand("bench", "Benchmarks against a peer in the same run, printed as JSON");
      bench->require_subcommand(1);
      auto args = std::make_shared<BenchQueryArgs>();
      auto* query = bench->add_subcommand(
          "query", "A planner's queries (value and is_free) through the reader and the C API against plain arrays");
      query->footer(kBenchQueryFooter);
      query->add_option("MAP", args->input, "the .cspz file")->required();
      query->add_option("--queries", args->queries, "warm and random queries to time")->capture_default_str();
      query->add_option("--cache-bytes", args->cache_bytes, "the reader's cache budget")->capture_default_str();
      query->add_option("--cold-blocks", args->cold_blocks, "cold queries, each into a distinct block, at most")
          ->capture_default_str();
      query
          ->add_option("--budget-seconds", args->budget_seconds,
                       "wall time after which a timed run of the reader stops")
          ->capture_default_str();
      query->add_option("--seed", args->seed, "seed of the random queries")->capture_default_str();
      query->add_flag("--json", args->json, "print one JSON object (default: one figure per line)");
      query->callback([args, &exit_code] {
        nlohmann::ordered_json out;
        const Status st = bench_query(*args, &out);
        if (!st.is_ok()) {
          exit_code = finish("bench query", st);
          return;
        }
        if (args->json) {
          std::cout << out.dump(2) << "\n";
        } else {
          print_text(out, "");
        }
        exit_code = 0;
      });
    }};

}  // namespace
}  // namespace cspz::tool
