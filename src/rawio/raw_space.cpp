// Whole spaces in the HDF5 layout, and choosing the format by the path's name.
#include "cspz/raw_io.h"

namespace cspz {

Result<SampledSpace> read_raw(const std::string& path) {
  CSPZ_ASSIGN_OR_RETURN(auto reader, RawReader::open(path));
  SampledSpace s;
  s.grid = reader->grid();
  s.info = reader->info();
  s.robot_json = reader->robot_json();
  s.field.resize(static_cast<size_t>(s.grid.size()));
  s.forbidden.resize(static_cast<size_t>(s.grid.size()));
  CSPZ_RETURN_IF_ERROR(reader->read_box(s.grid.whole(), s.field, s.forbidden));
  return s;
}

Status write_raw(const std::string& path, const SampledSpace& space) {
  CSPZ_RETURN_IF_ERROR(space.validate());
  CSPZ_ASSIGN_OR_RETURN(auto writer, RawWriter::create(path, space.grid, space.info, space.robot_json));
  CSPZ_RETURN_IF_ERROR(writer->write_box(space.grid.whole(), space.field, space.forbidden));
  return writer->commit();
}

bool is_npy_path(const std::string& path) { return path.size() >= 4 && path.compare(path.size() - 4, 4, ".npy") == 0; }

Result<SampledSpace> read_space(const std::string& path) { return is_npy_path(path) ? read_npy(path) : read_raw(path); }

Status write_space(const std::string& path, const SampledSpace& space) {
  return is_npy_path(path) ? write_npy(path, space) : write_raw(path, space);
}

}  // namespace cspz
