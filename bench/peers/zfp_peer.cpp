#include "peers/zfp_peer.h"

#include <zfp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

namespace cspz::peers {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct FieldDeleter {
  void operator()(zfp_field* f) const { zfp_field_free(f); }
};
struct StreamDeleter {
  void operator()(zfp_stream* s) const { zfp_stream_close(s); }
};
struct BitstreamDeleter {
  void operator()(bitstream* b) const { stream_close(b); }
};

// The grid folded to at most 4 axes (leading axes merged), as zfp's dimensions: nx fastest.
std::unique_ptr<zfp_field, FieldDeleter> folded_field(const Grid& g, float* data) {
  std::vector<size_t> dims(g.shape().begin(), g.shape().begin() + g.rank());
  while (dims.size() > 4) {
    dims[1] *= dims[0];
    dims.erase(dims.begin());
  }
  std::reverse(dims.begin(), dims.end());
  zfp_field* f = nullptr;
  switch (dims.size()) {
    case 1:
      f = zfp_field_1d(data, zfp_type_float, dims[0]);
      break;
    case 2:
      f = zfp_field_2d(data, zfp_type_float, dims[0], dims[1]);
      break;
    case 3:
      f = zfp_field_3d(data, zfp_type_float, dims[0], dims[1], dims[2]);
      break;
    default:
      f = zfp_field_4d(data, zfp_type_float, dims[0], dims[1], dims[2], dims[3]);
      break;
  }
  return std::unique_ptr<zfp_field, FieldDeleter>(f);
}

double max_error_on_free(const SampledSpace& s, const std::vector<float>& decoded) {
  double m = 0.0;
  for (size_t i = 0; i < decoded.size(); ++i) {
    if (!s.forbidden[i]) m = std::max(m, std::abs(static_cast<double>(decoded[i]) - s.field[i]));
  }
  return m;
}

}  // namespace

Result<ZfpResult> zfp_to_max_error(const SampledSpace& space, double max_error, int decompress_runs) {
  if (!(max_error > 0)) return Status::invalid_argument("zfp: the error bound must be positive");
  if (decompress_runs < 1) return Status::invalid_argument("zfp: at least one decompression per try");
  const double norm = space.max_abs_free();
  std::vector<float> in = space.field;  // zfp's field takes a mutable pointer
  std::vector<float> out(in.size());
  const auto fin = folded_field(space.grid, in.data());
  const auto fout = folded_field(space.grid, out.data());
  if (!fin || !fout) return Status::internal("zfp: cannot describe the array");
  // One zfp run at tolerance `tol`: its bytes, timings and measured error.
  auto run = [&](double tol, ZfpResult* r) -> Status {
    const std::unique_ptr<zfp_stream, StreamDeleter> zs(zfp_stream_open(nullptr));
    zfp_stream_set_accuracy(zs.get(), tol);
    std::vector<unsigned char> buf(zfp_stream_maximum_size(zs.get(), fin.get()));
    const std::unique_ptr<bitstream, BitstreamDeleter> bs(stream_open(buf.data(), buf.size()));
    zfp_stream_set_bit_stream(zs.get(), bs.get());
    zfp_stream_rewind(zs.get());
    auto t0 = Clock::now();
    const size_t n = zfp_compress(zs.get(), fin.get());
    r->compress_seconds = seconds_since(t0);
    if (n == 0) return Status::internal("zfp: compression failed");
    r->decompress_seconds = std::numeric_limits<double>::infinity();
    for (int d = 0; d < decompress_runs; ++d) {
      zfp_stream_rewind(zs.get());
      t0 = Clock::now();
      if (zfp_decompress(zs.get(), fout.get()) == 0) return Status::internal("zfp: decompression failed");
      r->decompress_seconds = std::min(r->decompress_seconds, seconds_since(t0));
    }
    r->bytes = static_cast<int64_t>(n);
    r->tolerance = tol;
    r->max_error = norm > 0 ? max_error_on_free(space, out) / norm : max_error_on_free(space, out);
    ++r->tries;
    return Status::ok();
  };
  // zfp usually errs well below its tolerance, so the search goes both ways from the bound: up
  // by doubling while the bound still holds (the largest such tolerance is kept), else down by
  // 0.8 a try until it holds.
  ZfpResult best, r;
  const double start = norm > 0 ? max_error * norm : max_error;
  CSPZ_RETURN_IF_ERROR(run(start, &r));
  if (r.max_error <= max_error) {
    best = r;
    for (double tol = 2 * start; r.tries < 40; tol *= 2) {
      CSPZ_RETURN_IF_ERROR(run(tol, &r));
      if (r.max_error > max_error) break;
      best = r;
    }
    best.tries = r.tries;
    return best;
  }
  for (double tol = 0.8 * start; r.tries < 40; tol *= 0.8) {
    CSPZ_RETURN_IF_ERROR(run(tol, &r));
    if (r.max_error <= max_error) return r;
  }
  return Status::internal("zfp: no tolerance met the error bound");
}

}  // namespace cspz::peers
