#include "cspz/reader.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "reader/block_locator.h"
#include "reader/section_caches.h"

namespace cspz {

using detail::BlockCache;
using detail::locate_voxel;

struct Reader::Caches {
  std::unique_ptr<detail::SectionCaches> sections;
};

Reader::Reader(std::unique_ptr<ContainerReader> container, ReaderOptions options, std::unique_ptr<Caches> caches)
    : container_(std::move(container)), options_(options), caches_(std::move(caches)) {}

Reader::~Reader() = default;

Result<std::unique_ptr<Reader>> Reader::open(const std::string& path, const ReaderOptions& options) {
  CSPZ_ASSIGN_OR_RETURN(auto file, PosixFile::open(path));
  return open(std::move(file), options);
}

Result<std::unique_ptr<Reader>> Reader::open_memory(std::span<const uint8_t> bytes, const ReaderOptions& options,
                                                    std::string name) {
  return open(MemoryFile::borrowing(bytes, std::move(name)), options);
}

Result<std::unique_ptr<Reader>> Reader::open(std::shared_ptr<RandomAccessFile> file, const ReaderOptions& options,
                                             std::pmr::memory_resource* memory) {
  if (!file->reads_in_place()) {
    return Status::unsupported(file->name() + ": the reader needs a file that reads in place (mapped or in memory)");
  }
  CSPZ_ASSIGN_OR_RETURN(auto container, ContainerReader::open(std::move(file)));
  CSPZ_ASSIGN_OR_RETURN(auto caches,
                        detail::SectionCaches::make(*container, options.cache_bytes, options.sparse_evaluation,
                                                    options.decode_scratches, memory));
  return std::unique_ptr<Reader>(
      new Reader(std::move(container), options, std::make_unique<Caches>(Caches{std::move(caches)})));
}

ReaderMemory Reader::cache_memory(const ContainerReader& container, const ReaderOptions& options) {
  return detail::SectionCaches::memory(container, options.cache_bytes, options.sparse_evaluation,
                                       options.decode_scratches);
}

const Grid& Reader::grid() const { return container_->metadata().grid; }

Status Reader::value_at(const Coord& voxel, float* value) const {
  const auto spot = locate_voxel(caches_->sections->field_tiling(), voxel);
  detail::FieldPin pin;
  CSPZ_RETURN_IF_ERROR(caches_->sections->pin_field(spot.block, 1, &pin));
  *value = pin.value(spot, voxel);
  return Status::ok();
}

Status Reader::is_free_at(const Coord& voxel, bool* free) const {
  BlockCache::Pin pin;
  bool forbidden = false;
  CSPZ_RETURN_IF_ERROR(caches_->sections->forbidden_voxel(voxel, &pin, &forbidden));
  *free = !forbidden;
  return Status::ok();
}

Status Reader::voxel(std::span<const double> deg, Coord* voxel) const {
  CSPZ_ASSIGN_OR_RETURN(*voxel, grid().nearest_voxel(deg, options_.clamp));
  return Status::ok();
}

Status Reader::is_free(std::span<const double> deg, bool* free) const {
  Coord v;
  CSPZ_RETURN_IF_ERROR(voxel(deg, &v));
  return is_free_at(v, free);
}

namespace {

// The grid cell holding a point: its lowest corner and, for each axis where the point lies
// strictly between two samples, that axis and the fraction of the way to the upper sample.
// Axes where the point sits on a sample contribute one corner, so a cell has 2^active corners.
struct Cell {
  Coord base{};
  int active = 0;
  int axis[kMaxRank] = {};
  double fraction[kMaxRank] = {};

  Coord corner(unsigned c) const {
    Coord v = base;
    for (int k = 0; k < active; ++k) v[axis[k]] += (c >> k) & 1;
    return v;
  }
  double weight(unsigned c) const {
    double w = 1.0;
    for (int k = 0; k < active; ++k) w *= ((c >> k) & 1) ? fraction[k] : 1.0 - fraction[k];
    return w;
  }
};

// REQUIRES: deg holds grid.rank() angles, none NaN, each within its axis (or to be clamped).
Cell cell_of(const Grid& grid, std::span<const double> deg) {
  Cell cell;
  for (int a = 0; a < grid.rank(); ++a) {
    const Axis& ax = grid.axis(a);
    if (ax.samples == 1) continue;
    const double t = (std::clamp(deg[a], ax.min_deg, ax.max_deg) - ax.min_deg) / ax.step_deg();
    const double lower = std::floor(t);
    const auto i = static_cast<int64_t>(lower);
    if (i >= ax.samples - 1) {
      cell.base[a] = ax.samples - 1;
      continue;
    }
    cell.base[a] = i;
    const double f = t - lower;
    if (f > 0.0) {
      cell.axis[cell.active] = a;
      cell.fraction[cell.active] = f;
      ++cell.active;
    }
  }
  return cell;
}

}  // namespace

Status Reader::value(std::span<const double> deg, Interpolation interpolation, float* value) const {
  Coord nearest;
  CSPZ_RETURN_IF_ERROR(voxel(deg, &nearest));
  if (interpolation == Interpolation::kNearest) return value_at(nearest, value);

  const Cell cell = cell_of(grid(), deg);
  const unsigned corners = 1u << cell.active;
  uint64_t free_corner[(1u << kMaxRank) / 64] = {};
  {
    // One pass over the mask, then one over the field: a thread holds one pin at a time.
    BlockCache::Pin pin;
    for (unsigned c = 0; c < corners; ++c) {
      bool forbidden = false;
      CSPZ_RETURN_IF_ERROR(caches_->sections->forbidden_voxel(cell.corner(c), &pin, &forbidden));
      if (!forbidden) free_corner[c / 64] |= uint64_t{1} << (c % 64);
    }
  }
  double sum = 0.0, weights = 0.0;
  {
    // Each corner asks one voxel of its block (the cost rule of section_caches.h).
    detail::FieldPin pin;
    for (unsigned c = 0; c < corners; ++c) {
      if (((free_corner[c / 64] >> (c % 64)) & 1) == 0) continue;
      const Coord corner = cell.corner(c);
      const auto spot = locate_voxel(caches_->sections->field_tiling(), corner);
      CSPZ_RETURN_IF_ERROR(caches_->sections->pin_field(spot.block, 1, &pin));
      const double w = cell.weight(c);
      sum += w * static_cast<double>(pin.value(spot, corner));
      weights += w;
    }
  }
  if (weights == 0.0) return value_at(nearest, value);
  *value = static_cast<float>(sum / weights);
  return Status::ok();
}

namespace {

Status check_box_in_grid(const Grid& grid, const IndexBox& box) {
  for (int a = 0; a < grid.rank(); ++a) {
    if (box.lo[a] < 0 || box.hi[a] > grid.shape()[a] || box.lo[a] >= box.hi[a]) {
      return Status::invalid_argument("box axis " + std::to_string(a + 1) + " [" + std::to_string(box.lo[a]) + ", " +
                                      std::to_string(box.hi[a]) + ") is empty or leaves the grid [0, " +
                                      std::to_string(grid.shape()[a]) + ")");
    }
  }
  return Status::ok();
}

Status check_box(const Grid& grid, const IndexBox& box, size_t field_size, size_t forbidden_size) {
  CSPZ_RETURN_IF_ERROR(check_box_in_grid(grid, box));
  const auto n = static_cast<size_t>(box.voxels(grid.rank()));
  if (field_size != n || forbidden_size != n) {
    return Status::invalid_argument("box of " + std::to_string(n) + " voxels needs arrays of that size");
  }
  return Status::ok();
}

}  // namespace

Status Reader::read_box(const IndexBox& box, std::span<float> field, std::span<uint8_t> forbidden) const {
  CSPZ_RETURN_IF_ERROR(check_box(grid(), box, field.size(), forbidden.size()));
  const int rank = grid().rank();
  {
    detail::FieldPin pin;
    CSPZ_RETURN_IF_ERROR(detail::for_each_block_in_box(caches_->sections->field_tiling(), box, [&](int64_t b) {
      const IndexBox block_box = caches_->sections->field_tiling().block_box(b);
      return caches_->sections->copy_field_part(b, intersection(rank, box, block_box), block_box, box, field.data(),
                                                &pin);
    }));
  }
  BlockCache::Pin pin;
  return detail::for_each_block_in_box(caches_->sections->mask_tiling(), box, [&](int64_t b) {
    const IndexBox block_box = caches_->sections->mask_tiling().block_box(b);
    const IndexBox part = intersection(rank, box, block_box);
    int uniform = -1;
    CSPZ_RETURN_IF_ERROR(caches_->sections->mask_uniform(b, &uniform));
    if (uniform >= 0) {
      detail::fill_block_part(rank, part, box, static_cast<uint8_t>(uniform), forbidden.data());
      return Status::ok();
    }
    CSPZ_RETURN_IF_ERROR(caches_->sections->pin_mask(b, &pin));
    copy_box_part(rank, part, block_box, pin.data(), box, forbidden.data());
    return Status::ok();
  });
}

Status Reader::region(const IndexBox& box, Region* out) const {
  // Before the arrays are sized from the box.
  CSPZ_RETURN_IF_ERROR(check_box_in_grid(grid(), box));
  const int rank = grid().rank();
  out->box = box;
  out->shape.fill(1);
  for (int a = 0; a < rank; ++a) out->shape[a] = std::max<int64_t>(0, box.hi[a] - box.lo[a]);
  const auto n = static_cast<size_t>(box.voxels(rank));
  out->field.resize(n);
  out->forbidden.resize(n);
  return read_box(box, out->field, out->forbidden);
}

Status Reader::region(std::span<const double> lo_deg, std::span<const double> hi_deg, Region* out) const {
  CSPZ_ASSIGN_OR_RETURN(const IndexBox box, grid().box_from_degrees(lo_deg, hi_deg));
  if (box.empty(grid().rank())) return Status::invalid_argument("no sample lies inside the box of angles");
  return region(box, out);
}

Status Reader::neighbourhood(std::span<const double> deg, int64_t radius, Region* out) const {
  if (radius < 0) return Status::invalid_argument("neighbourhood radius " + std::to_string(radius) + " is negative");
  Coord centre;
  CSPZ_RETURN_IF_ERROR(voxel(deg, &centre));
  IndexBox box;
  for (int a = 0; a < grid().rank(); ++a) {
    box.lo[a] = std::max<int64_t>(0, centre[a] - radius);
    box.hi[a] = std::min<int64_t>(grid().shape()[a], centre[a] + radius + 1);
  }
  return region(box, out);
}

ReaderStats Reader::stats() const {
  const auto f = caches_->sections->field_stats(), m = caches_->sections->mask_stats();
  const uint64_t sparse = caches_->sections->sparse_loads();
  return {f.loads + m.loads - sparse,
          sparse,
          f.hits + m.hits,
          f.evictions + m.evictions,
          caches_->sections->bytes_read(),
          static_cast<uint64_t>(caches_->sections->mask_tiles_held())};
}

size_t Reader::cache_bytes() const { return caches_->sections->cache_bytes(); }

}  // namespace cspz
