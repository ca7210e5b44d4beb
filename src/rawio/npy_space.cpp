// A whole space as X.npy (field), X.mask.npy (mask) and X.meta.json (axes, names, robot).
#include <sys/stat.h>
#include <algorithm>
#include <nlohmann/json.hpp>

#include "container/json_fields.h"
#include "cspz/raw_io.h"
#include "io/little_endian.h"
#include "rawio/hdf5_util.h"
#include "rawio/npy_format.h"
#include "rawio/space_check.h"

namespace cspz {

namespace {

using nlohmann::json;

std::string stem(const std::string& npy_path) { return npy_path.substr(0, npy_path.size() - 4); }
std::string mask_path(const std::string& npy_path) { return stem(npy_path) + ".mask.npy"; }
std::string meta_path(const std::string& npy_path) { return stem(npy_path) + ".meta.json"; }

bool exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

Result<std::shared_ptr<PosixFile>> open_input(const std::string& path) {
  CSPZ_RETURN_IF_ERROR(detail::check_input_file(path));
  return PosixFile::open(path);
}

Status read_meta(const std::string& path, const std::vector<int64_t>& shape, SampledSpace* s) {
  std::vector<Axis> axes;
  if (!exists(path)) {
    CSPZ_ASSIGN_OR_RETURN(s->grid, Grid::make(detail::default_axes(shape)));
    return Status::ok();
  }
  CSPZ_ASSIGN_OR_RETURN(auto file, open_input(path));
  std::span<const uint8_t> text;
  CSPZ_RETURN_IF_ERROR(file->read(0, static_cast<size_t>(file->size()), &text, nullptr));
  const json j = json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) return Status::invalid_argument(path + ": not a JSON object");
  auto parse = [&]() -> Status {
    detail::JsonFields fields = detail::JsonFields::metadata(j, "");
    CSPZ_ASSIGN_OR_RETURN(axes, fields.axes("axes"));
    if (axes.size() != shape.size()) {
      return Status::corruption("axes holds " + std::to_string(axes.size()) + " axes, the array has rank " +
                                std::to_string(shape.size()));
    }
    for (size_t a = 0; a < shape.size(); ++a) {
      if (axes[a].samples != shape[a]) {
        return Status::corruption("axes[" + std::to_string(a) + "].samples is " + std::to_string(axes[a].samples) +
                                  ", the array has " + std::to_string(shape[a]));
      }
    }
    fields.optional_string("field_name", &s->info.name);
    fields.optional_string("field_unit", &s->info.unit);
    fields.optional_bool("field_defined_at_forbidden", &s->info.defined_at_forbidden);
    if (const json* robot = fields.optional_member("robot"); robot != nullptr && !robot->is_null()) {
      s->robot_json = robot->dump();
    }
    CSPZ_RETURN_IF_ERROR(fields.finish());
    CSPZ_ASSIGN_OR_RETURN(s->grid, Grid::make(std::move(axes)));
    return Status::ok();
  };
  const Status st = parse();
  return st.is_ok() ? st : Status::invalid_argument(path + ": " + st.message());
}

}  // namespace

Result<SampledSpace> read_npy(const std::string& path) {
  if (!is_npy_path(path)) return Status::invalid_argument(path + ": an .npy path must end in .npy");
  CSPZ_ASSIGN_OR_RETURN(auto field_file, open_input(path));
  CSPZ_ASSIGN_OR_RETURN(const detail::NpyArray field, detail::parse_npy(*field_file));
  if (field.descr != "<f4") {
    return Status::invalid_argument(path + ": the field is '" + field.descr +
                                    "'; cspz takes float32 ('<f4', arr.astype(np.float32))");
  }
  SampledSpace s;
  CSPZ_RETURN_IF_ERROR(read_meta(meta_path(path), field.shape, &s));
  const auto n = static_cast<size_t>(s.grid.size());
  s.field.resize(n);
  for (size_t i = 0; i < n; ++i) s.field[i] = detail::get_f32(&field.data[4 * i]);
  s.forbidden.assign(n, 0);
  const std::string mpath = mask_path(path);
  if (exists(mpath)) {
    CSPZ_ASSIGN_OR_RETURN(auto mask_file, open_input(mpath));
    CSPZ_ASSIGN_OR_RETURN(const detail::NpyArray mask, detail::parse_npy(*mask_file));
    if (mask.descr != "|u1" && mask.descr != "|b1") {
      return Status::invalid_argument(mpath + ": the mask is '" + mask.descr +
                                      "'; cspz takes uint8 ('|u1') or bool ('|b1')");
    }
    if (mask.shape != field.shape) {
      return Status::invalid_argument(mpath + ": the mask's shape differs from the field's (" + path + ")");
    }
    std::copy(mask.data.begin(), mask.data.end(), s.forbidden.begin());
  }
  CSPZ_RETURN_IF_ERROR(detail::check_box_values(path, s.grid, s.grid.whole(), s.field, s.forbidden));
  return s;
}

Status write_npy(const std::string& path, const SampledSpace& space) {
  if (!is_npy_path(path)) return Status::invalid_argument(path + ": an .npy path must end in .npy");
  CSPZ_RETURN_IF_ERROR(space.validate());
  std::vector<int64_t> shape(space.grid.shape().begin(), space.grid.shape().begin() + space.grid.rank());
  json robot = nullptr;
  if (!space.robot_json.empty()) {
    robot = json::parse(space.robot_json, nullptr, /*allow_exceptions=*/false);
    if (robot.is_discarded()) return Status::invalid_argument("the robot description is not valid JSON");
  }
  const std::string meta = json{{"axes", detail::axes_to_json(space.grid)},
                                {"field_name", space.info.name},
                                {"field_unit", space.info.unit},
                                {"field_defined_at_forbidden", space.info.defined_at_forbidden},
                                {"robot", robot}}
                               .dump(1) +
                           "\n";

  // All three are written before any is committed, so a failure leaves none behind.
  CSPZ_ASSIGN_OR_RETURN(auto field_out, AtomicFileWriter::create(path));
  CSPZ_ASSIGN_OR_RETURN(auto mask_out, AtomicFileWriter::create(mask_path(path)));
  CSPZ_ASSIGN_OR_RETURN(auto meta_out, AtomicFileWriter::create(meta_path(path)));
  CSPZ_RETURN_IF_ERROR(field_out->append(detail::npy_header("<f4", shape)));
  std::vector<uint8_t> bytes(space.field.size() * 4);
  for (size_t i = 0; i < space.field.size(); ++i) detail::put_f32(&bytes[4 * i], space.field[i]);
  CSPZ_RETURN_IF_ERROR(field_out->append(bytes));
  CSPZ_RETURN_IF_ERROR(mask_out->append(detail::npy_header("|u1", shape)));
  CSPZ_RETURN_IF_ERROR(mask_out->append(space.forbidden));
  CSPZ_RETURN_IF_ERROR(
      meta_out->append(std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(meta.data()), meta.size())));
  CSPZ_RETURN_IF_ERROR(field_out->commit());
  CSPZ_RETURN_IF_ERROR(mask_out->commit());
  return meta_out->commit();
}

}  // namespace cspz
