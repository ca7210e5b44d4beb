#include <unistd.h>

#include <algorithm>
#include <array>

#include "cspz/raw_io.h"
#include "io/temp_file.h"
#include "rawio/hdf5_util.h"
#include "rawio/space_check.h"

namespace cspz {

using detail::H5Id;

namespace {

constexpr int64_t kChunkVoxels = int64_t{1} << 17;
constexpr size_t kChunkCacheBytes = size_t{64} << 20;

// Chunks of at most kChunkVoxels that waste little at the grid's upper edges (HDF5 stores an
// edge chunk whole): trailing axes whole while they fit, the next axis cut into equal parts,
// the leading axes 1. A 19^6 grid gets 1 x 1 x 19^4, which wastes nothing.
std::array<hsize_t, kMaxRank> chunk_shape(const Grid& grid) {
  std::array<hsize_t, kMaxRank> c{};
  c.fill(1);
  int64_t voxels = 1;
  for (int a = grid.rank() - 1; a >= 0; --a) {
    const int64_t n = grid.shape()[a];
    if (voxels * n <= kChunkVoxels) {
      c[a] = static_cast<hsize_t>(n);
      voxels *= n;
      continue;
    }
    const int64_t fit = kChunkVoxels / voxels;  // >= 1
    const int64_t parts = (n + fit - 1) / fit;
    c[a] = static_cast<hsize_t>((n + parts - 1) / parts);
    break;
  }
  return c;
}

Result<H5Id> create_dataset(hid_t file, const char* name, hid_t type, const Grid& grid) {
  std::array<hsize_t, kMaxRank> dims{};
  for (int a = 0; a < grid.rank(); ++a) dims[a] = static_cast<hsize_t>(grid.shape()[a]);
  H5Id space(H5Screate_simple(grid.rank(), dims.data(), nullptr), H5Sclose);
  H5Id dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  const auto chunk = chunk_shape(grid);
  H5Pset_chunk(dcpl.get(), grid.rank(), chunk.data());
  H5Id dapl(H5Pcreate(H5P_DATASET_ACCESS), H5Pclose);
  H5Pset_chunk_cache(dapl.get(), 12421, kChunkCacheBytes, 1.0);
  H5Id ds(H5Dcreate2(file, name, type, space.get(), H5P_DEFAULT, dcpl.get(), dapl.get()), H5Dclose);
  if (!ds.valid())
    return Status::io_error(std::string("cannot create dataset /") + name + ": " + detail::hdf5_error_text());
  return ds;
}

}  // namespace

struct RawWriter::Impl {
  std::string path;
  std::string temp_path;
  Grid grid;
  H5Id file;
  H5Id field;
  H5Id forbidden;
  bool committed = false;

  ~Impl() {
    forbidden.reset();
    field.reset();
    file.reset();
    if (!committed && !temp_path.empty()) ::unlink(temp_path.c_str());
  }
};

RawWriter::RawWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RawWriter::~RawWriter() = default;

Result<std::unique_ptr<RawWriter>> RawWriter::create(const std::string& path, const Grid& grid, const FieldInfo& info,
                                                     std::string robot_json) {
  detail::silence_hdf5_errors();
  if (grid.rank() < 1) return Status::invalid_argument("cannot write a space over an empty grid");
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->grid = grid;
  CSPZ_ASSIGN_OR_RETURN(impl->temp_path, detail::create_temp_beside(path, nullptr));
  impl->file = H5Id(H5Fcreate(impl->temp_path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
  if (!impl->file.valid())
    return Status::io_error("cannot create " + impl->temp_path + ": " + detail::hdf5_error_text());
  const hid_t f = impl->file.get();
  CSPZ_ASSIGN_OR_RETURN(impl->field, create_dataset(f, "field", H5T_IEEE_F32LE, grid));
  CSPZ_ASSIGN_OR_RETURN(impl->forbidden, create_dataset(f, "forbidden", H5T_STD_U8LE, grid));
  std::vector<double> lo, hi;
  std::vector<int64_t> samples;
  for (const Axis& a : grid.axes()) {
    lo.push_back(a.min_deg);
    hi.push_back(a.max_deg);
    samples.push_back(a.samples);
  }
  CSPZ_RETURN_IF_ERROR(detail::write_double_array_attribute(f, "axis_min_deg", lo));
  CSPZ_RETURN_IF_ERROR(detail::write_double_array_attribute(f, "axis_max_deg", hi));
  CSPZ_RETURN_IF_ERROR(detail::write_int_array_attribute(f, "axis_samples", samples));
  CSPZ_RETURN_IF_ERROR(detail::write_string_attribute(f, "field_name", info.name));
  CSPZ_RETURN_IF_ERROR(detail::write_string_attribute(f, "field_unit", info.unit));
  CSPZ_RETURN_IF_ERROR(
      detail::write_int_array_attribute(f, "field_defined_at_forbidden", {info.defined_at_forbidden ? 1 : 0}));
  if (!robot_json.empty()) CSPZ_RETURN_IF_ERROR(detail::write_string_attribute(f, "robot", robot_json));
  return std::unique_ptr<RawWriter>(new RawWriter(std::move(impl)));
}

Status RawWriter::write_box(const IndexBox& box, std::span<const float> field, std::span<const uint8_t> forbidden) {
  if (impl_->committed) return Status::internal("write_box after commit");
  CSPZ_RETURN_IF_ERROR(detail::check_box_arrays(impl_->grid, box, field.size(), forbidden.size()));
  const int rank = impl_->grid.rank();
  const Coord count = [&] {
    Coord c{};
    for (int a = 0; a < rank; ++a) c[a] = box.hi[a] - box.lo[a];
    return c;
  }();
  for (const auto& [ds, type, data] :
       {std::tuple{impl_->field.get(), H5T_NATIVE_FLOAT, static_cast<const void*>(field.data())},
        std::tuple{impl_->forbidden.get(), H5T_NATIVE_UINT8, static_cast<const void*>(forbidden.data())}}) {
    H5Id space(H5Dget_space(ds), H5Sclose);
    H5Id mem;
    CSPZ_RETURN_IF_ERROR(detail::select_box(space.get(), rank, box.lo.data(), count.data(), &mem));
    if (H5Dwrite(ds, type, mem.get(), space.get(), H5P_DEFAULT, data) < 0) {
      return Status::io_error(impl_->temp_path + ": cannot write a box: " + detail::hdf5_error_text());
    }
  }
  return Status::ok();
}

Status RawWriter::commit() {
  if (impl_->committed) return Status::internal("commit twice");
  const bool closed = impl_->forbidden.reset() >= 0 && impl_->field.reset() >= 0 && impl_->file.reset() >= 0;
  if (!closed) return Status::io_error("cannot close " + impl_->temp_path + ": " + detail::hdf5_error_text());
  CSPZ_RETURN_IF_ERROR(detail::publish_temp(impl_->temp_path, impl_->path));
  impl_->committed = true;
  return Status::ok();
}

}  // namespace cspz
