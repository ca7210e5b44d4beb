// The robotics layer from an installed package: samples the 3-joint inchworm into a map
// (analytic mask), reads it back, and checks each voxel against the same robot built from its
// URDF text (urdfdom + KDL + FCL, a second implementation of the model). Usage: robot_map OUT.cspz
#include <cmath>
#include <cstdio>
#include <vector>

#include "cspz/reader.h"
#include "cspz/robot.h"
#include "cspz/sampler.h"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  cspz::InchwormParams params;
  params.links = 3;
  const auto builtin = cspz::make_inchworm(params, cspz::Scene::default_scene()).value();
  cspz::UrdfRobotSpec spec;
  spec.urdf_text = cspz::inchworm_urdf(params);
  spec.base_link = "foot";
  spec.tip_link = "free_foot";
  spec.scene = cspz::Scene::default_scene();
  const auto urdf = cspz::make_urdf_robot(spec);
  if (!urdf) return std::fprintf(stderr, "%s\n", urdf.status().message().c_str()), 1;

  const cspz::Grid grid = cspz::Grid::make(builtin->default_axes(9)).value();
  cspz::CompressOptions field;
  field.rate = {cspz::RateMode::kMaxAbsError, 1e-3};  // N m
  auto writer = cspz::ContainerWriter::create(argv[1]);
  if (!writer) return 1;
  const auto summary = cspz::write_sampled_map(*builtin, grid, cspz::SampleOptions{}, field, **writer);
  if (!summary) return std::fprintf(stderr, "%s\n", summary.status().message().c_str()), 1;

  const auto reader = cspz::Reader::open(argv[1]);
  if (!reader) return std::fprintf(stderr, "%s\n", reader.status().message().c_str()), 1;
  int bad = 0, forbidden = 0;
  std::vector<double> q(3);
  for (int64_t v = 0; v < grid.size(); ++v) {
    grid.angles_of(grid.voxel_of(v), q);
    double torque = 0;
    bool urdf_forbidden = false, free = false;
    float value = 0;
    if (!(*urdf)->evaluate(q, cspz::FieldKind::kTau1, &torque, &urdf_forbidden).is_ok() ||
        !(*reader)->is_free(q, &free).is_ok() || !(*reader)->value(q, cspz::Interpolation::kNearest, &value).is_ok())
      return 1;
    forbidden += free ? 0 : 1;
    if (free && std::fabs(value - torque) > 1e-3 * 1.0001) ++bad;
    if (free == urdf_forbidden) ++bad;
  }
  std::printf("robot_map: %lld voxels, %d forbidden, %d wrong\n", static_cast<long long>(grid.size()), forbidden, bad);
  return bad == 0 && forbidden > 0 ? 0 : 1;
}
