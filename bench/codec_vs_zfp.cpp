// cspz's field codec against zfp (fixed accuracy, folded to at most 4-D, at the largest
// tolerance that meets the same bound: bench/peers/zfp_peer) on the same arrays in one run, plus
// the range coder against zstd on the same quantised symbols and a table over block edges.
// A second table puts the tensor-train codec (tt) beside both on the same maps and bounds.
// Prints markdown tables for BENCHMARKS.md ("## Field codec").
//
//   cspz_codec_vs_zfp [--dofs 3,4,5,6] [--errors 1e-2,1e-3,1e-4] [--edges-dof 5] [--no-extra]
//                     [--fill mean|neighbour|harmonic|biharmonic]   (default: keep the sampled values)
//                     [--urdf FILE --base LINK --tip LINK [--srdf FILE] [--package-path DIR]
//                      [--samples 9]]   (one more map: the URDF arm's gravity torque, tau1)
#include <zstd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "codec/block_payload.h"
#include "codec/dct_field_decoder.h"
#include "codec/tt_compress.h"
#include "codec/tt_field_decoder.h"
#include "cspz/compressor.h"
#include "cspz/robot.h"
#include "cspz/sampler.h"
#include "cspz/urdf_files.h"
#include "peers/zfp_peer.h"

namespace cspz {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// --fill: the sampled inchworm's field is defined at forbidden voxels, so "keep" is the default.
std::optional<FillMethod> g_fill;

class KeepBlocks final : public BlockSink {
 public:
  Status put_block(int64_t, std::span<const uint8_t> bytes) override {
    blocks.emplace_back(bytes.begin(), bytes.end());
    return Status::ok();
  }
  std::vector<std::vector<uint8_t>> blocks;
  int64_t total() const {
    int64_t t = 0;
    for (const auto& b : blocks) t += static_cast<int64_t>(b.size());
    return t;
  }
};

double max_error_on_free(const SampledSpace& s, const std::vector<float>& out) {
  double m = 0.0;
  for (size_t i = 0; i < out.size(); ++i) {
    if (!s.forbidden[i]) m = std::max(m, std::abs(static_cast<double>(out[i]) - s.field[i]));
  }
  return m;
}

struct CspzRun {
  int64_t bytes = 0;
  int64_t zstd_bytes = 0;
  double compress_s = 0, decompress_s = 0, max_error = 0;
  KeepBlocks sink;
  CompressResult result;
};

// zstd -19 on the same symbols the range coder codes: per block the header fields as bytes and
// every quantised coefficient of the box as a zigzag LEB128 varint, C order.
int64_t zstd_on_symbols(const CompressResult& r, const KeepBlocks& k) {
  std::vector<uint8_t> symbols;
  detail::QuantizedBlock qb;
  for (int64_t b = 0; b < r.tiling.block_count(); ++b) {
    const auto& bytes = k.blocks[static_cast<size_t>(b)];
    if (!detail::read_block_payload(r.tiling.rank(), r.tiling.block_shape(b), bytes, &qb).is_ok()) return -1;
    if (qb.kind != detail::BlockKind::kCoefficients) {
      symbols.insert(symbols.end(), bytes.begin(), bytes.end());
      continue;
    }
    symbols.insert(symbols.end(), bytes.begin(), bytes.begin() + 9 + r.tiling.rank());
    const int rank = r.tiling.rank();
    int64_t box_voxels = 1;
    for (int a = 0; a < rank; ++a) box_voxels *= qb.box[a];
    std::vector<int32_t> dense(static_cast<size_t>(box_voxels), 0);
    qb.q.for_each_nonzero([&](const Coord& k, int32_t v) {
      int64_t flat = 0;
      for (int a = 0; a < rank; ++a) flat = flat * qb.box[a] + k[a];
      dense[static_cast<size_t>(flat)] = v;
    });
    for (int32_t q : dense) {
      uint32_t z = (static_cast<uint32_t>(q) << 1) ^ static_cast<uint32_t>(q >> 31);
      while (z >= 0x80) {
        symbols.push_back(static_cast<uint8_t>(z | 0x80));
        z >>= 7;
      }
      symbols.push_back(static_cast<uint8_t>(z));
    }
  }
  std::vector<uint8_t> out(ZSTD_compressBound(symbols.size()));
  const size_t n = ZSTD_compress(out.data(), out.size(), symbols.data(), symbols.size(), 19);
  return ZSTD_isError(n) ? -1 : static_cast<int64_t>(n);
}

// Decodes every block into the full grid (a buffer written before the clock starts, as zfp's
// output buffer is) and returns the best of two runs' seconds in *secs; the second run reuses
// the decoder's per-thread buffers. A tiling of one block decodes straight into the grid.
std::vector<float> decode_all(const SampledSpace& s, const CompressResult& r, const KeepBlocks& k, double* secs) {
  detail::DctFieldDecoder dec(r.params, r.tiling);
  std::vector<float> full(s.field.size()), block;
  const bool one_block = r.tiling.block_count() == 1;
  if (!one_block) block.resize(static_cast<size_t>(r.tiling.max_block_voxels()));
  *secs = 1e30;
  for (int run = 0; run < 2; ++run) {
    const auto t0 = Clock::now();
    for (int64_t b = 0; b < r.tiling.block_count(); ++b) {
      if (one_block) {
        if (!dec.decode_block(b, k.blocks[0], full).is_ok()) std::abort();
        continue;
      }
      block.resize(static_cast<size_t>(r.tiling.block_voxels(b)));
      if (!dec.decode_block(b, k.blocks[static_cast<size_t>(b)], block).is_ok()) std::abort();
      copy_box_in(s.grid, r.tiling.block_box(b), block.data(), full.data());
    }
    *secs = std::min(*secs, seconds_since(t0));
  }
  return full;
}

void run_cspz(const SampledSpace& s, double e, std::vector<int64_t> edge, CspzRun* run) {
  CompressOptions o;
  o.rate = {RateMode::kMaxError, e};
  o.block_edge = std::move(edge);
  o.fill = g_fill;
  o.threads = 1;
  const auto t0 = Clock::now();
  auto r = compress_field(s, o, run->sink);
  run->compress_s = seconds_since(t0);
  if (!r.is_ok()) {
    std::fprintf(stderr, "cspz: %s\n", r.status().to_string().c_str());
    std::exit(1);
  }
  run->result = *r;
  run->bytes = run->sink.total();
  const auto out = decode_all(s, run->result, run->sink, &run->decompress_s);
  run->max_error = max_error_on_free(s, out) / r->params.normalisation;
  run->zstd_bytes = zstd_on_symbols(run->result, run->sink);
}

struct TtRun {
  int64_t bytes = 0, corrections = 0;
  double compress_s = 0, decompress_s = 0, max_error = 0, point_us = 0;
  std::string ranks;
};

// tt at max error e: the whole grid decoded (best of two runs, as decode_all), and the point
// query as the reader answers it: the cores loaded once into a slot (sparse form), then 100,000
// values at random voxels, each evaluated from the cores.
TtRun run_tt(const SampledSpace& s, double e) {
  CompressOptions o;
  o.rate = {RateMode::kMaxError, e};
  o.fill = g_fill;
  o.threads = 1;
  KeepBlocks sink;
  TtRun run;
  const auto t0 = Clock::now();
  auto r = compress_field_tt(s, o, sink);
  run.compress_s = seconds_since(t0);
  if (!r.is_ok()) {
    std::fprintf(stderr, "tt: %s\n", r.status().to_string().c_str());
    std::exit(1);
  }
  run.bytes = sink.total();
  run.corrections = r->corrections;
  for (int k = 1; k < s.grid.rank(); ++k) run.ranks += (k > 1 ? "," : "") + std::to_string(r->bond[k]);
  const detail::TtFieldDecoder dec(r->params, r->tiling);
  std::vector<float> full(s.field.size());
  run.decompress_s = 1e30;
  for (int pass = 0; pass < 2; ++pass) {
    const auto t1 = Clock::now();
    if (!dec.decode_block(0, sink.blocks[0], full).is_ok()) std::abort();
    run.decompress_s = std::min(run.decompress_s, seconds_since(t1));
  }
  run.max_error = max_error_on_free(s, full) / r->params.normalisation;
  const size_t need = dec.sparse_bytes(0, sink.blocks[0]).value();
  std::vector<double> slot(need / sizeof(double) + 1);
  std::vector<uint8_t> scratch(dec.scratch_bytes());
  BlockForm form = BlockForm::kDecoded;
  const std::span<uint8_t> bytes(reinterpret_cast<uint8_t*>(slot.data()), need);
  if (!dec.load_block(0, sink.blocks[0], UINT64_MAX, bytes, scratch, &form).is_ok() || form != BlockForm::kSparse)
    std::abort();
  constexpr int kQueries = 100000;
  std::mt19937_64 rng(3);
  std::vector<Coord> voxels;
  for (int i = 0; i < kQueries; ++i) voxels.push_back(s.grid.voxel_of(static_cast<int64_t>(rng() % s.field.size())));
  double sum = 0;
  const auto t2 = Clock::now();
  for (const Coord& v : voxels) sum += dec.sparse_value(bytes.data(), v);
  run.point_us = seconds_since(t2) * 1e6 / kQueries;
  if (!std::isfinite(sum)) std::abort();
  return run;
}

// The rows of the tt table, printed after the main one.
std::vector<std::string> g_tt_rows;

SampledSpace inchworm(int dof, FieldKind kind) {
  InchwormParams p;
  p.links = dof;
  auto model = make_inchworm(p, Scene::default_scene());
  auto grid = Grid::make((*model)->default_axes(19));
  SampleOptions so;
  so.field = kind;
  auto s = sample_in_memory(**model, *grid, so);
  if (!s.is_ok()) {
    std::fprintf(stderr, "sample: %s\n", s.status().to_string().c_str());
    std::exit(1);
  }
  return std::move(*s);
}

// The URDF arm's tau1 (the gravity torque of its first joint that has one) over `samples` per
// joint within the URDF's limits, with the collisions its URDF (and SRDF) define.
SampledSpace urdf_arm(const UrdfFiles& files, const std::string& base, const std::string& tip, int samples) {
  UrdfRobotSpec spec;
  spec.base_link = base;
  spec.tip_link = tip;
  auto read = read_urdf_files(files, &spec);
  if (!read.is_ok()) {
    std::fprintf(stderr, "urdf: %s\n", read.status().to_string().c_str());
    std::exit(1);
  }
  auto model = make_urdf_robot(spec);
  if (!model.is_ok()) {
    std::fprintf(stderr, "urdf: %s\n", model.status().with_context(files.urdf).to_string().c_str());
    std::exit(1);
  }
  auto grid = Grid::make((*model)->default_axes(samples));
  auto s = sample_in_memory(**model, *grid, SampleOptions{});
  if (!s.is_ok()) {
    std::fprintf(stderr, "sample: %s\n", s.status().to_string().c_str());
    std::exit(1);
  }
  return std::move(*s);
}

std::vector<double> parse_list(const char* text) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) v.push_back(std::atof(item.c_str()));
  return v;
}

void compare(const std::string& name, const SampledSpace& s, const std::vector<double>& errors) {
  const double mb = static_cast<double>(s.field.size()) * 4.0 / 1e6;
  for (double e : errors) {
    CspzRun c;
    run_cspz(s, e, {}, &c);
    // The same search as `cspz experiment paper`: the largest tolerance that meets e; decoding
    // timed as cspz's is, the best of two runs.
    const Result<peers::ZfpResult> z = peers::zfp_to_max_error(s, e, /*decompress_runs=*/2);
    if (!z.is_ok()) {
      std::fprintf(stderr, "zfp: %s\n", z.status().to_string().c_str());
      std::exit(1);
    }
    std::printf("| %s | %.0e | %lld | %lld | %.1f | %lld | %.3g | %.3g | %.1f / %.1f | %.1f / %.1f | %.2f |\n",
                name.c_str(), e, static_cast<long long>(c.bytes), static_cast<long long>(c.zstd_bytes),
                static_cast<double>(c.zstd_bytes) / static_cast<double>(c.bytes), static_cast<long long>(z->bytes),
                static_cast<double>(z->bytes) / static_cast<double>(c.bytes), c.max_error, mb / c.compress_s,
                mb / z->compress_seconds, mb / c.decompress_s, mb / z->decompress_seconds,
                z->decompress_seconds / c.decompress_s);
    std::fflush(stdout);
    const TtRun t = run_tt(s, e);
    char row[512];
    std::snprintf(row, sizeof row,
                  "| %s | %.0e | %lld | %lld | %lld | %.2f | %.3g | %s | %lld | %.1f / %.1f | %.1f / %.1f | %.3f |",
                  name.c_str(), e, static_cast<long long>(t.bytes), static_cast<long long>(c.bytes),
                  static_cast<long long>(z->bytes), static_cast<double>(c.bytes) / static_cast<double>(t.bytes),
                  t.max_error, t.ranks.c_str(), static_cast<long long>(t.corrections), mb / t.compress_s,
                  mb / c.compress_s, mb / t.decompress_s, mb / c.decompress_s, t.point_us);
    g_tt_rows.emplace_back(row);
  }
}

void edge_table(const SampledSpace& s, double e) {
  const std::vector<int64_t> edges = {4, 5, 8, 10, 0};
  std::mt19937 rng(1);
  for (int64_t edge : edges) {
    CspzRun c;
    run_cspz(s, e, edge == 0 ? std::vector<int64_t>{} : std::vector<int64_t>{edge}, &c);
    const BlockTiling& t = c.result.tiling;
    detail::DctFieldDecoder dec(c.result.params, t);
    // One value: parse the block and evaluate the voxel sparsely; or decode the whole block.
    const int queries = 200;
    double sparse_s = 0.0, block_s = 0.0;
    std::vector<float> block;
    for (int i = 0; i < queries; ++i) {
      const int64_t flat = static_cast<int64_t>(rng() % static_cast<uint64_t>(s.grid.size()));
      const Coord v = s.grid.voxel_of(flat);
      const int64_t b = t.block_of_voxel(v);
      Coord local{};
      const Coord origin = t.block_origin(b);
      for (int a = 0; a < s.grid.rank(); ++a) local[a] = v[a] - origin[a];
      double value = 0.0;
      auto t0 = Clock::now();
      if (!dec.evaluate(b, c.sink.blocks[static_cast<size_t>(b)], std::span<const Coord>(&local, 1),
                        std::span<double>(&value, 1))
               .is_ok())
        std::abort();
      sparse_s += seconds_since(t0);
      if (i < 20) {
        block.resize(static_cast<size_t>(t.block_voxels(b)));
        t0 = Clock::now();
        if (!dec.decode_block(b, c.sink.blocks[static_cast<size_t>(b)], block).is_ok()) std::abort();
        block_s += seconds_since(t0);
      }
    }
    std::printf("| %s | %lld | %lld | %.1f | %.1f | %.2f |\n", edge == 0 ? "whole axis" : std::to_string(edge).c_str(),
                static_cast<long long>(t.block_count()), static_cast<long long>(c.bytes), 1e6 * sparse_s / queries,
                1e6 * block_s / 20, c.compress_s);
    std::fflush(stdout);
  }
}

}  // namespace
}  // namespace cspz

int main(int argc, char** argv) {
  using namespace cspz;
  std::vector<double> dofs = {3, 4, 5, 6};
  std::vector<double> errors = {1e-2, 1e-3, 1e-4};
  int edges_dof = 5;
  bool extra = true;
  UrdfFiles urdf;
  std::string base, tip;
  int urdf_samples = 9;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--dofs") && i + 1 < argc)
      dofs = parse_list(argv[++i]);
    else if (!std::strcmp(argv[i], "--errors") && i + 1 < argc)
      errors = parse_list(argv[++i]);
    else if (!std::strcmp(argv[i], "--edges-dof") && i + 1 < argc)
      edges_dof = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--no-extra"))
      extra = false;
    else if (!std::strcmp(argv[i], "--fill") && i + 1 < argc) {
      auto f = parse_fill_method(argv[++i]);
      if (!f.is_ok()) return 2;
      g_fill = *f;
    } else if (!std::strcmp(argv[i], "--urdf") && i + 1 < argc)
      urdf.urdf = argv[++i];
    else if (!std::strcmp(argv[i], "--srdf") && i + 1 < argc)
      urdf.srdf = argv[++i];
    else if (!std::strcmp(argv[i], "--package-path") && i + 1 < argc)
      urdf.package_path = argv[++i];
    else if (!std::strcmp(argv[i], "--base") && i + 1 < argc)
      base = argv[++i];
    else if (!std::strcmp(argv[i], "--tip") && i + 1 < argc)
      tip = argv[++i];
    else if (!std::strcmp(argv[i], "--samples") && i + 1 < argc)
      urdf_samples = std::atoi(argv[++i]);
    else {
      std::fprintf(stderr,
                   "usage: %s [--dofs 3,4,5,6] [--errors 1e-2,1e-3,1e-4] [--edges-dof N] [--no-extra]\n"
                   "          [--urdf FILE --base LINK --tip LINK [--srdf FILE] [--package-path DIR] [--samples 9]]\n",
                   argv[0]);
      return 2;
    }
  }
  if (!urdf.urdf.empty() && (base.empty() || tip.empty() || urdf_samples < 2)) {
    std::fprintf(stderr, "--urdf needs --base LINK and --tip LINK, and --samples at least 2\n");
    return 2;
  }
  std::printf(
      "| map | max error | cspz bytes | zstd on cspz symbols | zstd/cspz | zfp bytes | zfp/cspz | cspz max err | "
      "compress MB/s cspz / zfp | decompress MB/s cspz / zfp | decompress speed cspz/zfp |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::fflush(stdout);
  for (double d : dofs)
    compare("tau1 " + std::to_string(static_cast<int>(d)) + " joints", inchworm(static_cast<int>(d), FieldKind::kTau1),
            errors);
  if (extra) {
    compare("max-torque 6 joints", inchworm(6, FieldKind::kMaxTorque), errors);
    compare("effort 6 joints", inchworm(6, FieldKind::kEffort), errors);
    SampledSpace noisy = inchworm(6, FieldKind::kTau1);
    float lo = 1e30f, hi = -1e30f;
    for (size_t i = 0; i < noisy.field.size(); ++i) {
      if (!noisy.forbidden[i]) {
        lo = std::min(lo, noisy.field[i]);
        hi = std::max(hi, noisy.field[i]);
      }
    }
    std::mt19937 rng(7);
    std::normal_distribution<float> noise(0.0f, 0.001f * (hi - lo));
    for (auto& v : noisy.field) v += noise(rng);
    compare("tau1 6 joints + 0.1% noise", noisy, errors);
  }
  if (!urdf.urdf.empty()) {
    const SampledSpace arm = urdf_arm(urdf, base, tip, urdf_samples);
    compare(urdf.urdf.substr(urdf.urdf.find_last_of('/') + 1) + " tau1 " + std::to_string(arm.grid.rank()) +
                " joints, " + std::to_string(urdf_samples) + " samples",
            arm, errors);
  }
  std::printf(
      "\nThe tensor-train codec beside them (dct and zfp bytes from the table above):\n\n"
      "| map | max error | tt bytes | dct bytes | zfp bytes | dct/tt | tt max err | bond ranks | corrections | "
      "compress MB/s tt / dct | decompress MB/s tt / dct | tt point query (us) |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& row : g_tt_rows) std::printf("%s\n", row.c_str());
  if (edges_dof > 0) {
    std::printf("\nBlock edges, tau1 %d joints, max error 1e-3:\n\n", edges_dof);
    std::printf(
        "| block edge | blocks | bytes | one value, sparse (us) | one block decode (us) | compress s "
        "|\n|---|---|---|---|---|---|\n");
    edge_table(inchworm(edges_dof, FieldKind::kTau1), 1e-3);
  }
  return 0;
}
