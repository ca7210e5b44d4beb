// The mask codec against peer compressors on the same mask in the same run.
//   cspz_mask_bench [--dof-min 3] [--dof-max 6] [--samples 19] [--hull 0|1] [--urdf DOF]
//                   [--approx 0|1|2]   (conservative rows: none, tolerance 0.01 only, all)
//                   [--mask-block B]   (one mask block edge for all axes; 0: the default)
// For each inchworm (and, with --urdf, the DOF-joint inchworm built through the URDF path: KDL
// kinematics, FCL collision checks):
// lossless bytes against zstd -19 and xz -9e on the bit-packed mask and CRoaring with run
// optimisation; mixed-block decode speed against zstd's decompression of the bit-packed mask;
// the conservative and hull rows (bytes, false-free, false-forbidden). Prints markdown tables.
#include <lzma.h>
#include <roaring/roaring.h>
#include <zstd.h>

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "cspz/mask.h"
#include "cspz/robot.h"
#include "cspz/sampler.h"
#include "mask/mask_section_decoder.h"

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// This thread's CPU time: the machines are shared, and a descheduled thread's wall time says
// nothing about the codec. Speeds below are per CPU second of the decoding thread.
double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::vector<uint8_t> bit_pack(const std::vector<uint8_t>& mask) {
  std::vector<uint8_t> out((mask.size() + 7) / 8, 0);
  for (size_t i = 0; i < mask.size(); ++i) out[i / 8] |= static_cast<uint8_t>(mask[i] << (i % 8));
  return out;
}

std::vector<uint8_t> zstd19(const std::vector<uint8_t>& in) {
  std::vector<uint8_t> out(ZSTD_compressBound(in.size()));
  out.resize(ZSTD_compress(out.data(), out.size(), in.data(), in.size(), 19));
  return out;
}

size_t xz9e(const std::vector<uint8_t>& in) {
  std::vector<uint8_t> out(lzma_stream_buffer_bound(in.size()));
  size_t pos = 0;
  if (lzma_easy_buffer_encode(9 | LZMA_PRESET_EXTREME, LZMA_CHECK_NONE, nullptr, in.data(), in.size(), out.data(), &pos,
                              out.size()) != LZMA_OK) {
    return 0;
  }
  return pos;
}

size_t roaring_run_optimised(const std::vector<uint8_t>& mask) {
  roaring_bitmap_t* r = roaring_bitmap_create();
  std::vector<uint32_t> ids;
  for (size_t i = 0; i < mask.size(); ++i) {
    if (mask[i]) ids.push_back(static_cast<uint32_t>(i));
  }
  roaring_bitmap_add_many(r, ids.size(), ids.data());
  roaring_bitmap_run_optimize(r);
  const size_t bytes = roaring_bitmap_portable_size_in_bytes(r);
  roaring_bitmap_free(r);
  return bytes;
}

struct DecodeSpeed {
  double mixed_mvox_per_s = 0;
  int64_t mixed_blocks = 0, uniform_blocks = 0;
  double class_ns_per_block = 0;  // answering a uniform block from its class byte
};

DecodeSpeed time_decode(const cspz::EncodedMask& enc, const cspz::SampledSpace& sp) {
  DecodeSpeed d;
  auto dec = cspz::detail::MaskSectionDecoder::from_text(enc.metadata, enc.tiling, sp.grid, sp.robot_json);
  if (!dec.is_ok()) return d;
  std::vector<uint8_t> out(static_cast<size_t>(enc.tiling.max_block_voxels()));
  int64_t voxels = 0;
  double secs = 0;
  int64_t classes = 0;
  // Analytic sections hold no blocks: every block is then decoded from no bytes.
  auto bytes_of = [&](int64_t b) {
    return enc.blocks.empty() ? std::span<const uint8_t>()
                              : std::span<const uint8_t>(enc.blocks[static_cast<size_t>(b)]);
  };
  const double t_class = thread_cpu_seconds();
  for (int rep = 0; rep < 100; ++rep) {
    for (int64_t b = 0; b < enc.tiling.block_count(); ++b) {
      auto c = (*dec)->block_class(b, bytes_of(b));
      classes += c.is_ok() && *c != cspz::MaskBlockClass::kMixed;
    }
  }
  d.class_ns_per_block =
      (thread_cpu_seconds() - t_class) * 1e9 / (100.0 * static_cast<double>(enc.tiling.block_count()));
  d.uniform_blocks = classes / 100;
  for (int64_t b = 0; b < enc.tiling.block_count(); ++b) {
    const auto bytes = bytes_of(b);
    auto c = (*dec)->block_class(b, bytes);
    if (!c.is_ok() || *c != cspz::MaskBlockClass::kMixed) continue;
    const double t0 = thread_cpu_seconds();
    if (!(*dec)->decode_block(b, bytes, out).is_ok()) return d;
    secs += thread_cpu_seconds() - t0;
    voxels += enc.tiling.block_voxels(b);
    ++d.mixed_blocks;
  }
  d.mixed_mvox_per_s = secs > 0 ? static_cast<double>(voxels) / secs / 1e6 : 0;
  return d;
}

void print_approximation(const char* name, const cspz::Result<cspz::EncodedMask>& enc) {
  if (!enc.is_ok()) {
    std::printf("| %s | failed: %s | | |\n", name, enc.status().to_string().c_str());
    return;
  }
  std::printf("| %s | %lld | %.6f | %.6f |\n", name, static_cast<long long>(enc->total_bytes()),
              enc->errors.false_free_fraction(), enc->errors.false_forbidden_fraction());
}

int run(const cspz::RobotModel& model, const std::string& label, int64_t samples, bool hull, int approx,
        int64_t mask_block) {
  auto grid = cspz::Grid::make(model.default_axes(samples));
  if (!grid.is_ok()) return 2;
  auto t0 = Clock::now();
  auto sp = cspz::sample_in_memory(model, *grid, cspz::SampleOptions{});
  if (!sp.is_ok()) {
    std::fprintf(stderr, "%s\n", sp.status().to_string().c_str());
    return 1;
  }
  sp->robot_json = model.to_json();
  std::fprintf(stderr, "%s: sampled %lld voxels in %.1f s\n", label.c_str(), static_cast<long long>(grid->size()),
               seconds_since(t0));

  const std::vector<uint8_t> packed = bit_pack(sp->forbidden);
  const std::vector<uint8_t> z = zstd19(packed);
  const size_t xz = xz9e(packed);
  const size_t roaring = roaring_run_optimised(sp->forbidden);
  const size_t best_peer = std::min({z.size(), xz, roaring});

  // Encoded on one thread, then on one per core (the default): the same bytes.
  t0 = Clock::now();
  cspz::MaskOptions lossless_options;
  if (mask_block > 0) lossless_options.block_edge = {mask_block};
  lossless_options.threads = 1;
  auto lossless = cspz::encode_mask(*sp, lossless_options);
  const double enc_s = seconds_since(t0);
  if (!lossless.is_ok()) {
    std::fprintf(stderr, "%s\n", lossless.status().to_string().c_str());
    return 1;
  }
  lossless_options.threads = 0;
  t0 = Clock::now();
  const auto parallel = cspz::encode_mask(*sp, lossless_options);
  const double enc_parallel_s = seconds_since(t0);
  if (!parallel.is_ok() || parallel->blocks != lossless->blocks) {
    std::fprintf(stderr, "the encoder's threads changed its bytes\n");
    return 1;
  }
  const DecodeSpeed speed = time_decode(*lossless, *sp);
  // The peer for speed: zstd decompressing the bit-packed mask, in voxels per second.
  std::vector<uint8_t> back(packed.size());
  const double tz = thread_cpu_seconds();
  int reps = 0;
  do {
    ZSTD_decompress(back.data(), back.size(), z.data(), z.size());
    ++reps;
  } while (thread_cpu_seconds() - tz < 0.2);
  const double zstd_mvox = static_cast<double>(sp->forbidden.size()) * reps / (thread_cpu_seconds() - tz) / 1e6;

  std::printf("\n### %s: %lld voxels, %.2f%% forbidden\n\n", label.c_str(), static_cast<long long>(grid->size()),
              100.0 * sp->forbidden_fraction());
  std::printf("| coder | bytes | vs best peer |\n|---|---:|---:|\n");
  std::printf("| zstd -19 (bit-packed) | %zu | %.3f |\n", z.size(), static_cast<double>(z.size()) / best_peer);
  std::printf("| xz -9e (bit-packed) | %zu | %.3f |\n", xz, static_cast<double>(xz) / best_peer);
  std::printf("| CRoaring, run-optimised | %zu | %.3f |\n", roaring, static_cast<double>(roaring) / best_peer);
  std::printf("| cspz lossless (blocks + metadata) | %lld | **%.3f** |\n",
              static_cast<long long>(lossless->total_bytes()),
              static_cast<double>(lossless->total_bytes()) / best_peer);
  std::string edges;
  for (int a = 0; a < grid->rank(); ++a) edges += (a ? "x" : "") + std::to_string(lossless->tiling.edge()[a]);
  std::printf(
      "\nlossless: %lld blocks of edges %s (%lld mixed, %lld uniform), metadata %lld bytes, encode %.1f s on one "
      "thread, %.1f s on %u; "
      "mixed-block decode %.1f Mvoxel/s, zstd decompress %.1f Mvoxel/s (ratio %.2f); class of a block %.1f ns\n",
      static_cast<long long>(lossless->tiling.block_count()), edges.c_str(), static_cast<long long>(speed.mixed_blocks),
      static_cast<long long>(speed.uniform_blocks), static_cast<long long>(lossless->metadata.size()), enc_s,
      enc_parallel_s, std::max(1u, std::thread::hardware_concurrency()), speed.mixed_mvox_per_s, zstd_mvox,
      speed.mixed_mvox_per_s / zstd_mvox, speed.class_ns_per_block);

  std::printf("\n| approximation | bytes | false-free | false-forbidden |\n|---|---:|---:|---:|\n");
  const std::vector<double> tolerances = approx >= 2
                                             ? std::vector<double>{0.001, 0.01, 0.05}
                                             : (approx == 1 ? std::vector<double>{0.01} : std::vector<double>{});
  for (double tol : tolerances) {
    cspz::MaskOptions o;
    o.scheme = cspz::MaskScheme::kConservative;
    o.max_free_loss = tol;
    const std::string name = "conservative, tolerance " + std::to_string(tol).substr(0, 5);
    print_approximation(name.c_str(), cspz::encode_mask(*sp, o));
  }
  if (approx >= 2) {
    cspz::MaskOptions o;
    o.scheme = cspz::MaskScheme::kConservative;
    o.budget_bytes = lossless->block_bytes() / 4;
    const std::string name = "conservative, budget " + std::to_string(o.budget_bytes) + " block bytes";
    print_approximation(name.c_str(), cspz::encode_mask(*sp, o));
  }
  if (hull) {
    cspz::MaskOptions o;
    o.scheme = cspz::MaskScheme::kHull;
    t0 = Clock::now();
    auto h = cspz::encode_mask(*sp, o);
    print_approximation("hull (500 samples, GA 5 x 10)", h);
    std::fprintf(stderr, "%s: hull encode %.1f s\n", label.c_str(), seconds_since(t0));
  }
  {
    cspz::MaskOptions o;
    o.scheme = cspz::MaskScheme::kAnalytic;
    auto a = cspz::encode_mask(*sp, o);
    print_approximation("analytic (robot model recomputed)", a);
    if (a.is_ok()) {
      const DecodeSpeed as = time_decode(*a, *sp);
      std::printf("\nanalytic: every block mixed, decode %.2f Mvoxel/s (%.3f of lossless)\n", as.mixed_mvox_per_s,
                  as.mixed_mvox_per_s / speed.mixed_mvox_per_s);
    }
  }
  std::fflush(stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  int dof_min = 3, dof_max = 6, hull = 1, urdf_dof = 0, approx = 2;
  int64_t samples = 19, mask_block = 0;
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--help") {
      std::printf(
          "usage: cspz_mask_bench [--dof-min 3] [--dof-max 6] [--samples 19] [--hull 0|1] [--urdf DOF]\n"
          "                       [--approx 0|1|2] [--mask-block B]\n"
          "The mask codec against zstd -19, xz -9e and CRoaring on the inchworm masks (markdown on stdout).\n"
          "--approx: conservative rows none, tolerance 0.01 only, or all; --mask-block: one lossless block edge\n"
          "for all axes (0: the default tiling).\n");
      return 0;
    }
  }
  if (argc % 2 == 0) {
    std::fprintf(stderr, "cspz_mask_bench: every flag needs a value (--help)\n");
    return 2;
  }
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    const long long v = std::atoll(argv[i + 1]);
    if (flag == "--dof-min")
      dof_min = static_cast<int>(v);
    else if (flag == "--dof-max")
      dof_max = static_cast<int>(v);
    else if (flag == "--samples")
      samples = v;
    else if (flag == "--hull")
      hull = static_cast<int>(v);
    else if (flag == "--urdf")
      urdf_dof = static_cast<int>(v);
    else if (flag == "--approx")
      approx = static_cast<int>(v);
    else if (flag == "--mask-block")
      mask_block = v;
    else {
      std::fprintf(stderr, "unknown flag %s\n", flag.c_str());
      return 2;
    }
  }
  for (int dof = dof_min; dof <= dof_max; ++dof) {
    cspz::InchwormParams params;
    params.links = dof;
    auto model = cspz::make_inchworm(params, cspz::Scene::default_scene());
    if (!model.is_ok()) return 2;
    if (int rc = run(**model, "inchworm, " + std::to_string(dof) + " joints", samples, hull != 0, approx, mask_block))
      return rc;
  }
  if (urdf_dof > 0) {
    cspz::InchwormParams params;
    params.links = urdf_dof;
    cspz::UrdfRobotSpec spec;
    spec.urdf_text = cspz::inchworm_urdf(params);
    spec.base_link = "foot";
    spec.tip_link = "free_foot";
    spec.scene = cspz::Scene::default_scene();  // the built-in inchworm's
    auto model = cspz::make_urdf_robot(spec);
    if (!model.is_ok()) {
      std::fprintf(stderr, "%s\n", model.status().to_string().c_str());
      return 2;
    }
    if (int rc = run(**model, "inchworm as URDF (KDL + FCL), " + std::to_string(urdf_dof) + " joints", samples,
                     hull != 0, approx, mask_block))
      return rc;
  }
  return 0;
}
