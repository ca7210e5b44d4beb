#include "codec/tree_inverse.h"

#include <algorithm>
#include <array>

#include "codec/dct.h"

namespace cspz::detail {

namespace {

constexpr int64_t kTileWidth = 16;                 // positions of the deepest tiled stage per tile
constexpr int64_t kTileBudget = int64_t{1} << 16;  // floats of intermediate tile values (256 KiB)
constexpr int kRowBlock = 4;                       // output rows (n) per register block

// Eight floats (GCC vector extension): one AVX register, or two SSE ones in the default clone.
typedef float V8 __attribute__((vector_size(32)));
typedef float V8Unaligned __attribute__((vector_size(32), aligned(4)));

// kRowBlock-or-fewer output rows (n0 .. n0 + kNb) of 16 values held in registers.
template <int kNb>
__attribute__((always_inline)) inline void combine_16(int64_t terms, const float* const* coef, const float* const* src,
                                                      int64_t src_offset, int64_t n0, float init, float* const* dst) {
  V8 acc[kNb][2];
  for (int b = 0; b < kNb; ++b) acc[b][0] = acc[b][1] = V8{} + init;
  for (int64_t t = 0; t < terms; ++t) {
    const float* s = src[t] + src_offset;
    const V8 s0 = *reinterpret_cast<const V8Unaligned*>(s);
    const V8 s1 = *reinterpret_cast<const V8Unaligned*>(s + 8);
    const float* c = coef[t] + n0;
    for (int b = 0; b < kNb; ++b) {
      acc[b][0] += c[b] * s0;
      acc[b][1] += c[b] * s1;
    }
  }
  for (int b = 0; b < kNb; ++b) {
    *reinterpret_cast<V8Unaligned*>(dst[b]) = acc[b][0];
    *reinterpret_cast<V8Unaligned*>(dst[b] + 8) = acc[b][1];
  }
}

// dst(n, m)[i] = init + sum_t coef[t][n] * src[t][m * src_stride + i] for n < n_out, m < rows,
// i < width, where dst(n, m) = dst + n * dst_n_stride + m * dst_row_stride. Each value is the
// sum from init over t in order, one multiply and one add per term, in every path (vector or
// scalar tail), so the values do not depend on the clone or the blocking.
__attribute__((always_inline)) inline void combine_impl(int64_t n_out, int64_t terms, const float* const* coef,
                                                        const float* const* src, int64_t rows, int64_t width,
                                                        int64_t src_stride, float* dst, int64_t dst_n_stride,
                                                        int64_t dst_row_stride, float init) {
  constexpr int64_t kW = 16;
  for (int64_t m = 0; m < rows; ++m) {
    int64_t i0 = 0;
    for (; i0 + kW <= width; i0 += kW) {
      for (int64_t n0 = 0; n0 < n_out; n0 += kRowBlock) {
        float* d[kRowBlock];
        const int64_t nb = std::min<int64_t>(kRowBlock, n_out - n0);
        for (int64_t b = 0; b < nb; ++b) d[b] = dst + (n0 + b) * dst_n_stride + m * dst_row_stride + i0;
        const int64_t off = m * src_stride + i0;
        switch (nb) {
          case 4:
            combine_16<4>(terms, coef, src, off, n0, init, d);
            break;
          case 3:
            combine_16<3>(terms, coef, src, off, n0, init, d);
            break;
          case 2:
            combine_16<2>(terms, coef, src, off, n0, init, d);
            break;
          default:
            combine_16<1>(terms, coef, src, off, n0, init, d);
            break;
        }
      }
    }
    for (int64_t i = i0; i < width; ++i) {
      for (int64_t n = 0; n < n_out; ++n) {
        float acc = init;
        for (int64_t t = 0; t < terms; ++t) acc += coef[t][n] * src[t][m * src_stride + i];
        dst[n * dst_n_stride + m * dst_row_stride + i] = acc;
      }
    }
  }
}

__attribute__((target_clones("avx2", "default"))) void combine(int64_t n_out, int64_t terms, const float* const* coef,
                                                               const float* const* src, int64_t rows, int64_t width,
                                                               int64_t src_stride, float* dst, int64_t dst_n_stride,
                                                               int64_t dst_row_stride, float init) {
  combine_impl(n_out, terms, coef, src, rows, width, src_stride, dst, dst_n_stride, dst_row_stride, init);
}

// Floats of the tiled stages' intermediate values when tiling starts at depth s:
// sum over depths 1 <= j < s of nodes(j) * prod_{j <= b < s} N_b * kTileWidth.
int64_t tile_floats(const CoefficientTree& tree, const Coord& shape, int s) {
  int64_t total = 0;
  for (int j = 1; j < s; ++j) {
    int64_t block = kTileWidth;
    for (int b = j; b < s; ++b) block *= shape[b];
    total += tree.node_count(j) * block;
  }
  return total;
}

// Lists the children of `node` (depth j): coef[t] = row k_t of the cosine matrix `mat` (n
// columns), src[t] = base + child * stride. Returns the number of children.
int64_t gather_children(const CoefficientTree& tree, int j, int32_t node, const float* mat, int64_t n,
                        const float* base, int64_t stride, std::pmr::vector<const float*>& coef,
                        std::pmr::vector<const float*>& src) {
  int64_t terms = 0;
  for (int64_t k = 0; k < tree.box()[j]; ++k) {
    const int32_t c = tree.child(j, node, k);
    if (c < 0) continue;
    coef[static_cast<size_t>(terms)] = mat + k * n;
    src[static_cast<size_t>(terms)] = base + c * stride;
    ++terms;
  }
  return terms;
}

}  // namespace

size_t TreeInverseScratch::bytes_for(int rank, const Coord& shape) {
  // A stage of depth j holds nodes(j) <= prod_{a < j} N_a slabs of prod_{b >= j} N_b values:
  // at most the block's voxels; one buffer of them (the other stages live in the output).
  size_t voxels = 1, widest = 1;
  for (int a = 0; a < rank; ++a) {
    voxels *= static_cast<size_t>(shape[a]);
    widest = std::max(widest, static_cast<size_t>(shape[a]));
  }
  constexpr size_t kPadding = 64;
  return voxels * sizeof(float) + kPadding + static_cast<size_t>(kTileBudget) * sizeof(float) + kPadding +
         2 * (widest * sizeof(const float*) + kPadding);
}

void dct_inverse_tree(const Coord& shape, const CoefficientTree& tree, std::span<const float> line_values, float offset,
                      std::span<float> out, TreeInverseScratch* scratch) {
  const int rank = tree.rank();
  const int last = rank - 1;
  const Coord& box = tree.box();
  std::array<int64_t, kMaxRank + 1> slab{};  // prod_{b >= j} N_b: the values per node at depth j
  slab[rank] = 1;
  for (int j = last; j >= 0; --j) slab[j] = slab[j + 1] * shape[j];

  // Tiling starts at the deepest stage whose tiles are wide enough and whose intermediate
  // values fit the budget; s = 0: no tiling, every stage on whole slabs.
  int s = 0;
  for (int cand = last; cand >= 1 && s == 0; --cand) {
    if (slab[cand] >= 4 * kTileWidth && tile_floats(tree, shape, cand) <= kTileBudget) s = cand;
  }

  std::pmr::vector<const float*>& coef = scratch->rows;
  std::pmr::vector<const float*>& src = scratch->sources;
  coef.resize(static_cast<size_t>(*std::max_element(box.begin(), box.begin() + rank)));
  src.resize(coef.size());

  // The stages of depth j >= max(s, 1) alternate between two buffers (depth `last` in buffer
  // 0). The last of them (depth max(s, 1)) is read by the stages that write `out`; the other
  // buffer's stages are all read before those run, so `out` itself holds them (every stage has
  // at most the block's voxels). The remaining buffer is sized once, for its largest stage.
  float* stage[2];
  const int read_last = last == 0 ? 1 : (last - std::max(s, 1)) % 2;  // rank 1: no stage but the output
  stage[1 - read_last] = out.data();
  {
    std::pmr::vector<float>& v = scratch->stage[read_last];
    for (int j = last; j >= std::max(s, 1); --j) {
      const auto need = static_cast<size_t>(tree.node_count(j) * slab[j]);
      if ((last - j) % 2 == read_last && v.size() < need) v.resize(need);
    }
    stage[read_last] = v.data();
  }
  // The lines: slab(line)[n] = sum over nonzero k of value[k] * C[k][n].
  int cur = 0;
  auto stage_buffer = [&](int which, int depth) -> float* { return depth == 0 ? out.data() : stage[which]; };
  {
    const int64_t n = shape[last];
    const float* mat = dct_matrix_float(n).data();
    float* dst = stage_buffer(cur, last);
    const int32_t lines = tree.line_count();
    for (int32_t l = 0; l < lines; ++l) {
      const float* v = line_values.data() + l * box[last];
      int64_t terms = 0;
      for (int64_t k = 0; k < box[last]; ++k) {
        if (v[k] == 0.0f) continue;
        coef[static_cast<size_t>(terms)] = v + k;
        src[static_cast<size_t>(terms)] = mat + k * n;
        ++terms;
      }
      combine(1, terms, coef.data(), src.data(), 1, n, 0, dst + l * n, 0, 0, last == 0 ? offset : 0.0f);
    }
  }
  // Whole-slab stages down to depth s.
  for (int j = last - 1; j >= s; --j) {
    const float* prev = stage[cur];
    const int next = 1 - cur;
    float* dst = stage_buffer(next, j);
    const int64_t n = shape[j];
    const float* mat = dct_matrix_float(n).data();
    const int32_t nodes = tree.node_count(j);
    for (int32_t node = 0; node < nodes; ++node) {
      const int64_t terms = gather_children(tree, j, node, mat, n, prev, slab[j + 1], coef, src);
      combine(n, terms, coef.data(), src.data(), 1, slab[j + 1], 0, dst + node * slab[j], slab[j + 1], 0,
              j == 0 ? offset : 0.0f);
    }
    cur = next;
  }
  if (s == 0) return;

  // Tiled stages: depths s-1 .. 0 on positions [r0, r0 + w) of the depth-s slabs. A node of
  // depth j holds rows(j) = prod_{j < b < s} N_b rows of w values per digit n_j.
  const float* deep = stage[cur];
  Coord rows{};
  Coord tile_at{};  // where depth j's tile values start in scratch->tile
  int64_t tile_size = 0;
  for (int j = s - 1; j >= 0; --j) {
    rows[j] = j == s - 1 ? 1 : rows[j + 1] * shape[j + 1];
    if (j > 0) {
      tile_at[j] = tile_size;
      tile_size += tree.node_count(j) * shape[j] * rows[j] * kTileWidth;
    }
  }
  if (scratch->tile.size() < static_cast<size_t>(tile_size)) scratch->tile.resize(static_cast<size_t>(tile_size));
  float* tile = scratch->tile.data();
  for (int64_t r0 = 0; r0 < slab[s]; r0 += kTileWidth) {
    const int64_t w = std::min(kTileWidth, slab[s] - r0);
    for (int j = s - 1; j >= 0; --j) {
      const int64_t n = shape[j];
      const float* mat = dct_matrix_float(n).data();
      // A child's values: its depth-s slab at r0, or rows(j) rows of w (contiguous).
      const int64_t child_size = rows[j] * w;
      const float* base = j + 1 == s ? deep + r0 : tile + tile_at[j + 1];
      const int64_t stride = j + 1 == s ? slab[s] : child_size;
      const int32_t nodes = tree.node_count(j);
      for (int32_t node = 0; node < nodes; ++node) {
        const int64_t terms = gather_children(tree, j, node, mat, n, base, stride, coef, src);
        if (j > 0) {
          combine(n, terms, coef.data(), src.data(), 1, child_size, 0, tile + tile_at[j] + node * n * rows[j] * w,
                  rows[j] * w, 0, 0.0f);
        } else {
          combine(n, terms, coef.data(), src.data(), rows[0], w, w, out.data() + r0, rows[0] * slab[s], slab[s],
                  offset);
        }
      }
    }
  }
}

}  // namespace cspz::detail
