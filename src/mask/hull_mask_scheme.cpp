#include "mask/hull_mask_scheme.h"

#include <algorithm>
#include <random>
#include <string>

#include "mask/base64.h"
#include "mask/convex_hull.h"

namespace cspz::detail {

namespace {

constexpr int kCodecVersion = 1;
constexpr int64_t kFitnessVoxels = 4000;                 // random voxels the GA scores individuals on
constexpr int64_t kExactErrorVoxels = int64_t{1} << 21;  // larger grids: errors on a sample
constexpr int64_t kErrorSampleVoxels = 200000;

// A union of hulls, and the test every decoder and the encoder's scoring share.
struct HullSet {
  int rank = 0;
  std::vector<ConvexHull> hulls;
  std::vector<std::vector<uint16_t>> vertices;  // per hull: vertex coordinates, rank per vertex

  bool forbidden(const double* x) const {
    for (const ConvexHull& h : hulls) {
      if (h.contains(x)) return true;
    }
    return false;
  }
};

// Builds the hulls of `clusters` (lists of indices into points, rank coordinates each);
// clusters that give no hull (too few or flat points) are dropped.
HullSet build_hulls(int rank, const std::vector<double>& points, const std::vector<std::vector<int>>& clusters) {
  HullSet set;
  set.rank = rank;
  for (const auto& members : clusters) {
    std::vector<double> pts;
    for (int i : members)
      pts.insert(pts.end(), points.begin() + static_cast<long>(i) * rank,
                 points.begin() + static_cast<long>(i + 1) * rank);
    auto hull = ConvexHull::of(rank, pts);
    if (!hull) continue;
    std::vector<uint16_t> v;
    for (int k : hull->vertices()) {
      for (int a = 0; a < rank; ++a) v.push_back(static_cast<uint16_t>(pts[static_cast<size_t>(k * rank + a)]));
    }
    set.vertices.push_back(std::move(v));
    set.hulls.push_back(std::move(*hull));
  }
  return set;
}

// An individual of the genetic algorithm: cluster centres; each sample joins its nearest centre.
using Centres = std::vector<std::vector<double>>;

std::vector<std::vector<int>> assign(int rank, const std::vector<double>& points, const Centres& centres) {
  std::vector<std::vector<int>> clusters(centres.size());
  const int n = static_cast<int>(points.size()) / rank;
  for (int i = 0; i < n; ++i) {
    size_t best = 0;
    double best_d = 1e300;
    for (size_t c = 0; c < centres.size(); ++c) {
      double d = 0;
      for (int a = 0; a < rank; ++a)
        d += (points[static_cast<size_t>(i * rank + a)] - centres[c][static_cast<size_t>(a)]) *
             (points[static_cast<size_t>(i * rank + a)] - centres[c][static_cast<size_t>(a)]);
      if (d < best_d) {
        best_d = d;
        best = c;
      }
    }
    clusters[best].push_back(i);
  }
  return clusters;
}

// Lloyd's k-means steps from centres at K random samples.
Centres kmeans(int rank, const std::vector<double>& points, int k, int iterations, std::mt19937_64& rng) {
  const int n = static_cast<int>(points.size()) / rank;
  Centres centres;
  for (int c = 0; c < k; ++c) {
    const int i = static_cast<int>(rng() % static_cast<uint64_t>(n));
    centres.emplace_back(points.begin() + static_cast<long>(i) * rank,
                         points.begin() + static_cast<long>(i + 1) * rank);
  }
  for (int it = 0; it < iterations; ++it) {
    const auto clusters = assign(rank, points, centres);
    for (size_t c = 0; c < centres.size(); ++c) {
      if (clusters[c].empty()) continue;
      std::vector<double> mean(static_cast<size_t>(rank), 0.0);
      for (int i : clusters[c]) {
        for (int a = 0; a < rank; ++a) mean[static_cast<size_t>(a)] += points[static_cast<size_t>(i * rank + a)];
      }
      for (double& m : mean) m /= static_cast<double>(clusters[c].size());
      centres[c] = mean;
    }
  }
  return centres;
}

class HullMaskDecoder final : public MaskSectionDecoder {
 public:
  HullMaskDecoder(HullSet hulls, BlockTiling tiling) : hulls_(std::move(hulls)), tiling_(std::move(tiling)) {}

  MaskScheme scheme() const override { return MaskScheme::kHull; }

  Result<MaskBlockClass> block_class(int64_t block, std::span<const uint8_t> bytes) const override {
    if (block < 0 || block >= tiling_.block_count())
      return Status::invalid_argument("mask block " + std::to_string(block) + " does not exist");
    if (bytes.size() != 1 || bytes[0] > 2)
      return Status::corruption("hull mask block " + std::to_string(block) + " is not one class byte");
    return static_cast<MaskBlockClass>(bytes[0]);
  }

  Status decode_block(int64_t block, std::span<const uint8_t> bytes, std::span<uint8_t> out) const override {
    CSPZ_ASSIGN_OR_RETURN(const MaskBlockClass cls, block_class(block, bytes));
    const IndexBox box = tiling_.block_box(block);
    const int rank = tiling_.rank();
    const auto n = static_cast<size_t>(box.voxels(rank));
    if (out.size() < n) return Status::invalid_argument("mask block output holds fewer voxels than the block");
    if (cls != MaskBlockClass::kMixed) {
      std::fill(out.begin(), out.begin() + static_cast<long>(n), cls == MaskBlockClass::kAllForbidden ? 1 : 0);
      return Status::ok();
    }
    Coord c = box.lo;
    double x[kMaxRank];
    for (size_t i = 0; i < n; ++i) {
      for (int a = 0; a < rank; ++a) x[a] = static_cast<double>(c[a]);
      out[i] = hulls_.forbidden(x) ? 1 : 0;
      next_coord(rank, box.lo, box.hi, c);
    }
    return Status::ok();
  }

 private:
  HullSet hulls_;
  BlockTiling tiling_;
};

MaskBlockClass classify_block(const HullSet& set, const IndexBox& box, int rank) {
  double lo[kMaxRank], hi[kMaxRank];
  for (int a = 0; a < rank; ++a) {
    lo[a] = static_cast<double>(box.lo[a]);
    hi[a] = static_cast<double>(box.hi[a] - 1);
  }
  bool all_outside = true;
  for (const ConvexHull& h : set.hulls) {
    if (h.box_inside(lo, hi)) return MaskBlockClass::kAllForbidden;
    all_outside = all_outside && h.box_outside(lo, hi);
  }
  return all_outside ? MaskBlockClass::kAllFree : MaskBlockClass::kMixed;
}

}  // namespace

Result<EncodedMask> encode_hull_mask(const SampledSpace& space, const BlockTiling& tiling,
                                     const MaskHullOptions& options) {
  if (options.samples < 1 || options.population < 1 || options.generations < 0 || options.max_hulls < 1) {
    return Status::invalid_argument("hull options need samples, population and hulls >= 1 and generations >= 0");
  }
  const Grid& grid = space.grid;
  const int rank = grid.rank();
  for (int a = 0; a < rank; ++a) {
    if (grid.axis(a).samples > 65535)
      return Status::invalid_argument("the hull scheme stores coordinates in 16 bits: an axis has too many samples");
  }
  std::mt19937_64 rng(options.seed);
  std::vector<int64_t> forbidden_ids;
  for (int64_t f = 0; f < grid.size(); ++f) {
    if (space.forbidden[static_cast<size_t>(f)]) forbidden_ids.push_back(f);
  }
  auto coords_of = [&](int64_t f, double* x) {
    const Coord v = grid.voxel_of(f);
    for (int a = 0; a < rank; ++a) x[a] = static_cast<double>(v[a]);
  };
  std::vector<double> points;
  for (int s = 0; s < options.samples && !forbidden_ids.empty(); ++s) {
    double x[kMaxRank];
    coords_of(forbidden_ids[rng() % forbidden_ids.size()], x);
    points.insert(points.end(), x, x + rank);
  }
  // The voxels individuals are scored on: misclassified voxels, either way, count one each.
  std::vector<int64_t> scoring;
  const int64_t score_n = std::min(grid.size(), kFitnessVoxels);
  for (int64_t i = 0; i < score_n; ++i)
    scoring.push_back(score_n == grid.size() ? i : static_cast<int64_t>(rng() % static_cast<uint64_t>(grid.size())));
  auto fitness = [&](const HullSet& set) {
    int64_t wrong = 0;
    double x[kMaxRank];
    for (int64_t f : scoring) {
      coords_of(f, x);
      wrong += set.forbidden(x) != (space.forbidden[static_cast<size_t>(f)] == 1);
    }
    return wrong;
  };

  HullSet best;
  best.rank = rank;
  if (!points.empty()) {
    struct Individual {
      Centres centres;
      HullSet hulls;
      int64_t wrong = 0;
    };
    auto make_individual = [&](Centres centres) {
      Individual ind;
      ind.hulls = build_hulls(rank, points, assign(rank, points, centres));
      ind.wrong = fitness(ind.hulls);
      ind.centres = std::move(centres);
      return ind;
    };
    std::vector<Individual> population;
    for (int i = 0; i < options.population; ++i) {
      const int k = options.population == 1 ? 1 : 1 + i * (options.max_hulls - 1) / (options.population - 1);
      population.push_back(make_individual(kmeans(rank, points, k, 5, rng)));
    }
    auto by_fitness = [](const Individual& a, const Individual& b) { return a.wrong < b.wrong; };
    std::normal_distribution<double> jitter(0.0, 1.0);
    for (int g = 0; g < options.generations; ++g) {
      std::sort(population.begin(), population.end(), by_fitness);
      std::vector<Individual> next;
      for (int i = 0; i < std::min(2, options.population); ++i) next.push_back(population[static_cast<size_t>(i)]);
      while (static_cast<int>(next.size()) < options.population) {
        auto pick = [&]() -> const Individual& {  // tournament of two
          const Individual& a = population[rng() % population.size()];
          const Individual& b = population[rng() % population.size()];
          return a.wrong <= b.wrong ? a : b;
        };
        const Individual& pa = pick();
        const Individual& pb = pick();
        Centres child;  // crossover: each centre of either parent with probability 1/2
        for (const auto* parent : {&pa, &pb}) {
          for (const auto& c : parent->centres) {
            if (rng() % 2 == 0 && static_cast<int>(child.size()) < options.max_hulls) child.push_back(c);
          }
        }
        if (child.empty()) child.push_back(pa.centres[rng() % pa.centres.size()]);
        for (auto& c : child) {  // mutation: move every centre by about one voxel
          for (double& v : c) v += jitter(rng);
        }
        if (rng() % 3 == 0 && static_cast<int>(child.size()) < options.max_hulls) {  // or add one at a sample
          const auto i = static_cast<long>(rng() % (points.size() / static_cast<size_t>(rank)));
          child.emplace_back(points.begin() + i * rank, points.begin() + (i + 1) * rank);
        }
        next.push_back(make_individual(std::move(child)));
      }
      population = std::move(next);
    }
    std::sort(population.begin(), population.end(), by_fitness);
    best = std::move(population.front().hulls);
  }

  EncodedMask enc;
  enc.scheme = MaskScheme::kHull;
  enc.tiling = tiling;
  nlohmann::json hulls = nlohmann::json::array();
  for (const auto& v : best.vertices) {
    std::vector<uint8_t> bytes;
    for (uint16_t c : v) {
      bytes.push_back(static_cast<uint8_t>(c & 0xFF));
      bytes.push_back(static_cast<uint8_t>(c >> 8));
    }
    hulls.push_back(base64_encode(bytes));
  }
  const nlohmann::json metadata = {{"scheme", "hull"},
                                   {"codec_version", kCodecVersion},
                                   {"rank", rank},
                                   {"hulls", std::move(hulls)},
                                   {"samples", options.samples},
                                   {"population", options.population},
                                   {"generations", options.generations},
                                   {"seed", options.seed}};
  enc.metadata = metadata.dump();
  for (int64_t b = 0; b < tiling.block_count(); ++b)
    enc.blocks.push_back({static_cast<uint8_t>(classify_block(best, tiling.block_box(b), rank))});

  // Errors: exact on small grids, else on a random sample of voxels (the fractions then are
  // estimates; measured_voxels says which).
  MaskErrors& e = enc.errors;
  const bool exact = grid.size() <= kExactErrorVoxels;
  const int64_t n = exact ? grid.size() : kErrorSampleVoxels;
  auto dec = make_hull_mask_decoder(metadata, tiling);
  if (!dec) return dec.status();
  double x[kMaxRank];
  for (int64_t i = 0; i < n; ++i) {
    const int64_t f = exact ? i : static_cast<int64_t>(rng() % static_cast<uint64_t>(grid.size()));
    const Coord v = grid.voxel_of(f);
    const int64_t b = tiling.block_of_voxel(v);
    bool got;
    if (enc.blocks[static_cast<size_t>(b)][0] != static_cast<uint8_t>(MaskBlockClass::kMixed)) {
      got = enc.blocks[static_cast<size_t>(b)][0] == static_cast<uint8_t>(MaskBlockClass::kAllForbidden);
    } else {
      for (int a = 0; a < rank; ++a) x[a] = static_cast<double>(v[a]);
      got = best.forbidden(x);
    }
    const bool truth = space.forbidden[static_cast<size_t>(f)] == 1;
    (truth ? e.forbidden_voxels : e.free_voxels) += 1;
    e.false_free += truth && !got;
    e.false_forbidden += !truth && got;
  }
  e.measured_voxels = n;
  return enc;
}

Result<std::unique_ptr<MaskSectionDecoder>> make_hull_mask_decoder(const nlohmann::json& metadata,
                                                                   const BlockTiling& tiling) {
  JsonFields fields = JsonFields::metadata(metadata, kMaskParamsPath);
  CSPZ_RETURN_IF_ERROR(check_mask_codec_version(fields, "hull", kCodecVersion, "1"));
  CSPZ_RETURN_IF_ERROR(check_mask_rank(fields, tiling.rank()));
  CSPZ_ASSIGN_OR_RETURN(const nlohmann::json* hulls, fields.member("hulls"));
  if (!hulls->is_array()) return Status::corruption("hull mask metadata lacks its hulls");
  const int rank = tiling.rank();
  std::vector<double> all;
  std::vector<std::vector<int>> clusters;
  for (const auto& h : *hulls) {
    if (!h.is_string()) return Status::corruption("hull mask vertices are not a base64 string");
    CSPZ_ASSIGN_OR_RETURN(const std::vector<uint8_t> bytes, base64_decode(h.get<std::string>()));
    if (bytes.size() % (2 * static_cast<size_t>(rank)) != 0)
      return Status::corruption("hull mask vertices do not come in whole points");
    std::vector<int> members;
    for (size_t i = 0; i < bytes.size(); i += 2) {
      if (i % (2 * static_cast<size_t>(rank)) == 0) members.push_back(static_cast<int>(all.size()) / rank);
      all.push_back(static_cast<double>(bytes[i] | (bytes[i + 1] << 8)));
    }
    clusters.push_back(std::move(members));
  }
  HullSet set = build_hulls(rank, all, clusters);
  if (set.hulls.size() != clusters.size()) return Status::corruption("a hull mask's vertices do not make a hull");
  return std::unique_ptr<MaskSectionDecoder>(std::make_unique<HullMaskDecoder>(std::move(set), tiling));
}

}  // namespace cspz::detail
