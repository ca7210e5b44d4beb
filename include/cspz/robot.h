// Robot models: for a configuration (joint angles in degrees) a weight and whether the
// configuration is forbidden (self-collision or collision with the scene).
//
// Two models: the built-in planar inchworm climber of doc/design.md, and any serial chain of
// revolute joints described in URDF (kinematics and gravity through KDL, collision through FCL).
// A model serialises to JSON (model + scene), which travels into raw and compressed files and
// rebuilds the same model through robot_from_json.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cspz/field.h"
#include "cspz/grid.h"
#include "cspz/scene.h"
#include "cspz/status.h"

namespace cspz {

// Which weight a model computes for a configuration.
enum class FieldKind {
  kTau1,       // the signed static torque at the torque joint (the inchworm's joint 1), N m
  kMaxTorque,  // max over joints of |tau_i|, N m
  kEffort,     // sum over joints of tau_i^2, N^2 m^2
};

const char* field_kind_name(FieldKind kind);  // "tau1", "max-torque", "effort"
Result<FieldKind> parse_field_kind(std::string_view name);
FieldInfo field_info_for(FieldKind kind);

// Evaluation state for one thread: models keep solver scratch here, so an evaluator must not be
// shared between threads (make one per thread; the model itself is immutable and shareable).
class ConfigEvaluator {
 public:
  virtual ~ConfigEvaluator() = default;
  // One configuration. REQUIRES: q_deg.size() == the model's dof().
  virtual Status evaluate(std::span<const double> q_deg, double* value, bool* forbidden) = 0;
  // Every voxel of `box`, in C order over the box, into field[] and forbidden[] (1 = forbidden).
  // Reuses work along the grid: links before a joint are placed once for all its samples.
  // The result at a voxel does not depend on the box it was evaluated in, nor on other
  // evaluators of the same model running on other threads (the analytic mask relies on both:
  // its decoder must reproduce the sampler's mask bit for bit).
  // REQUIRES: grid.rank() == dof(); box non-empty and inside the grid;
  //           field.size() == forbidden.size() == box.voxels(grid.rank()).
  // Binds the evaluator to the grid too (as bind_grid).
  virtual Status evaluate_box(const Grid& grid, const IndexBox& box, std::span<float> field,
                              std::span<uint8_t> forbidden) = 0;

  // Per-voxel collision checks on `grid`'s samples: builds the evaluator's per-sample tables
  // once, so that forbidden_voxel computes no trigonometry and allocates nothing.
  // REQUIRES: grid.rank() == dof().
  virtual void bind_grid(const Grid& grid) = 0;
  // Whether `voxel` of the bound grid is forbidden, bit for bit as evaluate_box answers it, with
  // no weight computed: the check stops at the first link found in collision. Allocates nothing.
  // REQUIRES: the grid bound last (by bind_grid or evaluate_box) holds `voxel`.
  virtual bool forbidden_voxel(const Coord& voxel) = 0;

  // Which of the model's part_pairs() touch at one configuration (touching[i] = 1 when pair i
  // does), whether the model checks the pair or not; the configuration is forbidden exactly when
  // a checked pair touches. Models that do not offer part pairs answer unsupported.
  // REQUIRES: q_deg.size() == dof(); touching.size() == part_pairs().size().
  virtual Status contacts(std::span<const double> q_deg, std::span<uint8_t> touching);
};

// Two parts a model's collision test can look at: two links, or a moving link and a scene object.
struct PartPair {
  std::string a, b;         // link names; b names a scene object ("truss", "box 0") when with_scene
  bool with_scene = false;  // b is a scene object
  bool adjacent = false;    // links one joint apart (they meet at it): never checked
  bool checked = true;      // the forbidden test looks at the pair (not adjacent, not an allowed pair)
  bool operator==(const PartPair&) const = default;
};

struct InchwormParams;

class RobotModel {
 public:
  virtual ~RobotModel() = default;
  virtual int dof() const = 0;
  // One axis per joint over the joint's range, `samples` samples each (REQUIRES: samples >= 2).
  virtual std::vector<Axis> default_axes(int64_t samples) const = 0;
  virtual std::unique_ptr<ConfigEvaluator> make_evaluator(FieldKind kind) const = 0;
  // The model and its scene as compact JSON text; robot_from_json(to_json()) rebuilds an equal
  // model.
  virtual std::string to_json() const = 0;
  // The obstacles the model is checked against.
  virtual const Scene& scene() const = 0;
  // The built-in inchworm's parameters (the default climbing task needs its kinematics), or
  // nullptr for any other model.
  virtual const InchwormParams* inchworm_params() const { return nullptr; }
  // Every pair of parts with collision shapes that the forbidden test could look at, checked or
  // not: links two by two, and each moving link with each scene object; the answers of
  // ConfigEvaluator::contacts come in this order. Empty when the model does not offer them.
  virtual std::vector<PartPair> part_pairs() const { return {}; }

  // Conveniences that build an evaluator per call (planners that query often keep one).
  // REQUIRES: q_deg.size() == dof().
  Status evaluate(std::span<const double> q_deg, FieldKind kind, double* value, bool* forbidden) const;
  // A configuration whose evaluation fails counts as forbidden.
  bool is_forbidden(std::span<const double> q_deg) const;
};

// Rebuilds a model from its to_json() form ("model": "inchworm" or "urdf"). kInvalidArgument
// when the text is not JSON or does not describe a model.
Result<std::unique_ptr<RobotModel>> robot_from_json(std::string_view json_text);

// Installs the robot models' ForbiddenOracle (cspz/forbidden_oracle.h), so that files whose mask
// is analytic can be read and written. Idempotent and thread-safe; a program that links
// cspz_robotics and reads such files calls it once (the robot factories below call it too).
void install_robot_models();

// ---- The inchworm climber (doc/design.md) ----

inline constexpr int kInchwormMaxLinks = kMaxRank;

struct InchwormParams {
  int links = 6;               // n: links = joints; 1..kInchwormMaxLinks (the paper: 3..7)
  double link_length = 0.10;   // m
  double radius = 0.015;       // capsule radius, m
  double joint1_x = 0.10;      // joint 1 sits at (joint1_x, 0) on the fixed foot
  double link_mass = 0.05;     // kg, at each link's midpoint
  double servo_mass = 0.066;   // kg, at each of joints 2..n
  double foot_mass = 0.04;     // kg, the free foot at the tip
  double gravity = 9.81;       // m/s^2, along -y
  double joint_min_deg = -90;  // every joint's range
  double joint_max_deg = 90;

  // Positive lengths and radius, non-negative masses, min < max, finite everything.
  Status validate() const;
  bool operator==(const InchwormParams&) const = default;
};

Result<std::unique_ptr<RobotModel>> make_inchworm(const InchwormParams& params, const Scene& scene);

struct PlanarPoint {
  double x = 0, y = 0;
};

// Forward kinematics for planners and plots: the n + 1 joint positions P_0 (joint 1) .. P_n
// (the free foot's tip) of a configuration. REQUIRES: q_deg.size() == params.links.
std::vector<PlanarPoint> inchworm_joint_positions(const InchwormParams& params, std::span<const double> q_deg);

// The inchworm as URDF, in the base frame's x–z plane (z up, joint axes along -y so that a
// positive angle turns towards +z): base link "foot", links "link_1".."link_n" each with its
// capsule as a cylinder plus two end spheres, tip link "free_foot" carrying the foot's mass.
std::string inchworm_urdf(const InchwormParams& params);

// ---- URDF robots ----

// A triangle mesh of a URDF mesh collision shape, in its file's units (the URDF's scale is applied
// when the model is built).
struct TriangleMesh {
  std::vector<double> vertices;     // x, y, z of each vertex
  std::vector<uint32_t> triangles;  // three vertex indices per triangle
  bool operator==(const TriangleMesh&) const = default;
};

struct UrdfRobotSpec {
  std::string urdf_text;  // the URDF document itself (it travels inside the model's JSON)
  std::string base_link;
  std::string tip_link;
  // The joint whose torque is tau1; empty: the first joint whose gravity torque is not
  // identically zero.
  std::string torque_joint;
  // Link pairs never checked against each other (as SRDF's disable_collisions; cspz/srdf.h reads
  // them from an SRDF).
  std::vector<std::pair<std::string, std::string>> allowed_pairs;
  // No obstacles by default (the inchworm's truss and box are the built-in robot's scene).
  Scene scene;
  // The chain's mesh collision shapes, by the URDF's filename attribute as written
  // (cspz/urdf_meshes.h loads them). They travel in the model's JSON: a model read from a file
  // never opens a path the file names.
  std::map<std::string, TriangleMesh> meshes;
};

// Parses the URDF and builds the base-to-tip chain. Errors (exit 2 at the CLI): unparsable URDF,
// unknown link or joint, tip not below base, a joint other than revolute, continuous or fixed,
// a mesh collision shape that `meshes` lacks, or a mesh with no triangle or an index out of range.
Result<std::unique_ptr<RobotModel>> make_urdf_robot(const UrdfRobotSpec& spec);

}  // namespace cspz
