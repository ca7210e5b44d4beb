// cspz.sample and cspz.sample_urdf: a robot's configuration space sampled in memory
// (sample_in_memory, cspz/sampler.h) and handed over as numpy arrays without a copy.
#include <pybind11/stl.h>

#include <fstream>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "arrays.h"
#include "bindings.h"
#include "cspz/robot.h"
#include "cspz/sampler.h"
#include "cspz/urdf_files.h"
#include "errors.h"

namespace cspz::python {
namespace {

py::tuple sample_model(const RobotModel& model, int64_t samples, const std::string& field, int threads) {
  if (samples < 2) throw py::value_error("samples must be at least 2 (both ends of every joint's range)");
  if (threads < 0) throw py::value_error("threads must not be negative");
  const Grid grid = unwrap(Grid::make(model.default_axes(samples)));
  SampleOptions options;
  options.field = unwrap(parse_field_kind(field));
  options.threads = threads;
  Result<SampledSpace> space = Status::internal("not sampled");
  {
    py::gil_scoped_release release;
    space = sample_in_memory(model, grid, options);
  }
  return space_to_python(unwrap(std::move(space)));
}

py::tuple sample(const std::string& robot, int dof, int64_t samples, const std::string& field, int threads) {
  if (robot != "inchworm") throw py::value_error("robot: the built-in robot is 'inchworm', not '" + robot + "'");
  InchwormParams params;
  params.links = dof;
  const auto model = unwrap(make_inchworm(params, Scene::default_scene()));
  return sample_model(*model, samples, field, threads);
}

py::tuple sample_urdf(const std::string& path, const std::string& base, const std::string& tip, int64_t samples,
                      const std::string& torque_joint, const std::string& field,
                      const std::vector<std::pair<std::string, std::string>>& allowed_pairs, const std::string& srdf,
                      const std::string& package_path, int threads) {
  UrdfRobotSpec spec;
  spec.base_link = base;
  spec.tip_link = tip;
  spec.torque_joint = torque_joint;
  spec.allowed_pairs = allowed_pairs;
  spec.scene = Scene::default_scene();  // the module's documented scene (the CLI's URDF default has no obstacles)
  // A URDF or SRDF file that cannot be read raises FileNotFoundError; once they are read, what is
  // not found (a link or joint the caller named, a mesh file the URDF names) is a bad argument.
  for (const std::string& file : {path, srdf}) {
    if (!file.empty() && !std::ifstream(file)) raise(Status::not_found("cannot read the file " + file));
  }
  const auto fail = [](const Status& st) {
    raise(st.code() == StatusCode::kNotFound ? Status::invalid_argument(st.message()) : st);
  };
  if (Result<std::optional<SrdfPairs>> read = read_urdf_files({path, package_path, srdf}, &spec); !read.is_ok())
    fail(read.status());
  Result<std::unique_ptr<RobotModel>> model = make_urdf_robot(spec);
  if (!model.is_ok()) fail(model.status().with_context(path));
  return sample_model(**model, samples, field, threads);
}

}  // namespace

void bind_sample(py::module_& m) {
  m.def("sample", &sample, py::arg("robot") = "inchworm", py::arg("dof") = 6, py::arg("samples") = 19,
        py::arg("field") = "tau1", py::arg("threads") = 0,
        "Samples the built-in inchworm climber (doc/design.md) with `dof` joints, `samples` samples per joint over "
        "-90..90 degrees: (field float32, forbidden bool, axes). field: tau1, max-torque or effort. The field is "
        "defined at forbidden voxels too.");
  m.def("sample_urdf", &sample_urdf, py::arg("path"), py::arg("base"), py::arg("tip"), py::arg("samples") = 19,
        py::arg("torque_joint") = "", py::arg("field") = "tau1",
        py::arg("allowed_pairs") = std::vector<std::pair<std::string, std::string>>{}, py::arg("srdf") = "",
        py::arg("package_path") = "", py::arg("threads") = 0,
        "Samples the serial chain from link `base` to link `tip` of a URDF file in the default scene, `samples` "
        "samples per joint over its limits: (field float32, forbidden bool, axes). torque_joint: the joint whose "
        "torque is tau1 (default: the first with a gravity torque); allowed_pairs: link pairs never checked for "
        "collision; srdf: an SRDF file whose disabled pairs on the chain are added to them; package_path: where "
        "package:// mesh paths are read (other relative mesh paths are read beside the URDF).");
}

}  // namespace cspz::python
