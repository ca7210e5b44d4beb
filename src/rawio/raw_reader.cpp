#include "cspz/raw_io.h"
#include "rawio/reader_process.h"
#include "rawio/space_check.h"

namespace cspz {

namespace {
constexpr double kMaxStepSeconds = 1e6;  // RawReadOptions::step_seconds' largest (11.6 days)
}  // namespace

struct RawReader::Impl {
  std::string path;
  Grid grid;
  std::unique_ptr<detail::Hdf5ReaderProcess> process;  // its header holds the info and the robot
};

RawReader::RawReader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RawReader::~RawReader() = default;
const Grid& RawReader::grid() const { return impl_->grid; }
const FieldInfo& RawReader::info() const { return impl_->process->header().info; }
const std::string& RawReader::robot_json() const { return impl_->process->header().robot_json; }

Result<std::unique_ptr<RawReader::Impl>> RawReader::open_impl(const std::string& path, const RawReadOptions& options) {
  CSPZ_RETURN_IF_ERROR(detail::check_input_file(path));
  if (!(options.step_seconds > 0 && options.step_seconds <= kMaxStepSeconds)) {
    return Status::invalid_argument("RawReadOptions::step_seconds must be in (0, 1e6]");
  }
  auto impl = std::make_unique<RawReader::Impl>();
  impl->path = path;
  CSPZ_ASSIGN_OR_RETURN(impl->process, detail::Hdf5ReaderProcess::start(path, options.step_seconds));
  CSPZ_ASSIGN_OR_RETURN(impl->grid, Grid::make(impl->process->header().axes));
  return impl;
}

Result<std::unique_ptr<RawReader>> RawReader::open(const std::string& path, const RawReadOptions& options) {
  auto impl = open_impl(path, options);
  if (!impl.is_ok()) {
    const Status& st = impl.status();
    // messages from check_input_file already start with the path
    return st.message().rfind(path, 0) == 0 ? st : st.with_context(path);
  }
  return std::unique_ptr<RawReader>(new RawReader(std::move(impl).value()));
}

Status RawReader::read_box(const IndexBox& box, std::span<float> field, std::span<uint8_t> forbidden) {
  const Grid& g = impl_->grid;
  CSPZ_RETURN_IF_ERROR(detail::check_box_arrays(g, box, field.size(), forbidden.size()));
  if (!impl_->process->header().has_mask) std::fill(forbidden.begin(), forbidden.end(), uint8_t{0});
  CSPZ_RETURN_IF_ERROR(impl_->process->read_box(box, field.data(), forbidden.data()).with_context(impl_->path));
  return detail::check_box_values(impl_->path, g, box, field, forbidden);
}

}  // namespace cspz
