#include "robot/urdf_chain.h"

#include <console_bridge/console.h>

#include <urdf_parser/urdf_parser.h>
#include <algorithm>
#include <cmath>
#include <kdl/rigidbodyinertia.hpp>
#include <kdl/rotationalinertia.hpp>
#include <kdl/segment.hpp>
#include <numbers>

#include "robot/urdf_capsules.h"

namespace cspz::detail {
namespace {

// Collects urdfdom's console messages during a parse so that the error can quote them.
class CapturedLog final : public console_bridge::OutputHandler {
 public:
  CapturedLog() : previous_(console_bridge::getOutputHandler()) { console_bridge::useOutputHandler(this); }
  ~CapturedLog() override { console_bridge::useOutputHandler(previous_); }
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error_.empty()) first_error_ = text;
  }
  const std::string& first_error() const { return first_error_; }

 private:
  console_bridge::OutputHandler* previous_;
  std::string first_error_;
};

KDL::Vector to_kdl(const urdf::Vector3& v) { return {v.x, v.y, v.z}; }

KDL::Frame to_kdl(const urdf::Pose& p) {
  return {KDL::Rotation::Quaternion(p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w), to_kdl(p.position)};
}

// The link's inertia in its own frame: URDF gives the mass, the centre of mass and the
// rotational inertia about it in the inertial frame.
KDL::RigidBodyInertia link_inertia(const urdf::Link& link) {
  if (!link.inertial) return KDL::RigidBodyInertia::Zero();
  const urdf::Inertial& in = *link.inertial;
  const KDL::Frame origin = to_kdl(in.origin);
  const KDL::RigidBodyInertia at_com(in.mass, KDL::Vector::Zero(),
                                     KDL::RotationalInertia(in.ixx, in.iyy, in.izz, in.ixy, in.ixz, in.iyz));
  return origin * at_com;
}

// Rounds a limit converted to degrees to 1e-9 degrees, so that -pi/2 reads as -90.
double limit_deg(double rad) { return std::round(rad * (180.0 / std::numbers::pi) * 1e9) / 1e9; }

// The mesh `filename` of `link` from `meshes`, checked.
Result<std::shared_ptr<const TriangleMesh>> link_mesh(const urdf::Link& link, const std::string& filename,
                                                      const std::map<std::string, TriangleMesh>& meshes) {
  const auto it = meshes.find(filename);
  if (it == meshes.end()) {
    return Status::invalid_argument("link '" + link.name + "' has the mesh collision shape '" + filename +
                                    "', which UrdfRobotSpec::meshes lacks");
  }
  const TriangleMesh& m = it->second;
  const size_t vertices = m.vertices.size() / 3;
  bool valid = m.vertices.size() % 3 == 0 && m.triangles.size() % 3 == 0 && !m.triangles.empty();
  for (double v : m.vertices) valid = valid && std::isfinite(v);
  for (uint32_t t : m.triangles) valid = valid && t < vertices;
  if (!valid) {
    return Status::invalid_argument("mesh '" + filename + "' of link '" + link.name +
                                    "' is not a triangle mesh (finite x, y, z per vertex, three vertex indices in "
                                    "range per triangle, at least one triangle)");
  }
  return std::make_shared<const TriangleMesh>(m);
}

Result<std::vector<CollisionShape>> link_shapes(const urdf::Link& link,
                                                const std::map<std::string, TriangleMesh>& meshes) {
  std::vector<CollisionShape> shapes;
  for (const auto& c : link.collision_array) {
    if (!c || !c->geometry) continue;
    CollisionShape s;
    s.origin = to_kdl(c->origin);
    switch (c->geometry->type) {
      case urdf::Geometry::SPHERE:
        s.kind = CollisionShape::Kind::kSphere;
        s.size[0] = static_cast<const urdf::Sphere&>(*c->geometry).radius;
        break;
      case urdf::Geometry::BOX: {
        const auto& b = static_cast<const urdf::Box&>(*c->geometry);
        s.kind = CollisionShape::Kind::kBox;
        s.size[0] = b.dim.x;
        s.size[1] = b.dim.y;
        s.size[2] = b.dim.z;
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& y = static_cast<const urdf::Cylinder&>(*c->geometry);
        s.kind = CollisionShape::Kind::kCylinder;
        s.size[0] = y.radius;
        s.size[1] = y.length;
        break;
      }
      case urdf::Geometry::MESH: {
        const auto& m = static_cast<const urdf::Mesh&>(*c->geometry);
        s.kind = CollisionShape::Kind::kMesh;
        s.size[0] = m.scale.x;
        s.size[1] = m.scale.y;
        s.size[2] = m.scale.z;
        CSPZ_ASSIGN_OR_RETURN(s.mesh, link_mesh(link, m.filename, meshes));
        break;
      }
    }
    shapes.push_back(s);
  }
  return shapes;
}

}  // namespace

Result<std::shared_ptr<urdf::ModelInterface>> parse_urdf(const std::string& urdf_text,
                                                         std::map<std::string, std::vector<CollisionShape>>* capsules) {
  CSPZ_ASSIGN_OR_RETURN(UrdfWithoutCapsules taken, take_urdf_capsules(urdf_text));
  if (capsules != nullptr) *capsules = std::move(taken.shapes);
  CapturedLog log;
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(taken.urdf_text);
  if (!model) {
    return Status::invalid_argument("cannot parse the URDF" +
                                    (log.first_error().empty() ? "" : ": " + log.first_error()));
  }
  // urdfdom logs some errors and goes on without what it could not read (a collision element of
  // a geometry type it does not know is dropped): the space would then be computed without it, a
  // silent wrong answer.
  if (!log.first_error().empty()) {
    return Status::invalid_argument("the URDF has an element its parser (urdfdom) skips: " + log.first_error());
  }
  return model;
}

Result<std::vector<urdf::LinkConstSharedPtr>> chain_path(const urdf::ModelInterface& model, const std::string& base,
                                                         const std::string& tip) {
  if (!model.getLink(base)) return Status::not_found("the URDF has no link named '" + base + "' (base)");
  if (!model.getLink(tip)) return Status::not_found("the URDF has no link named '" + tip + "' (tip)");
  // The links from tip up to base. urdfdom accepts links whose parents form a cycle: a walk
  // longer than the document's links went round one.
  std::vector<urdf::LinkConstSharedPtr> path;
  for (urdf::LinkConstSharedPtr l = model.getLink(tip); l; l = l->getParent()) {
    if (path.size() == model.links_.size()) {
      return Status::invalid_argument("the URDF's links above '" + tip + "' form a cycle");
    }
    path.push_back(l);
    if (l->name == base) break;
  }
  if (path.back()->name != base)
    return Status::invalid_argument("link '" + tip + "' is not below base link '" + base + "'");
  std::reverse(path.begin(), path.end());
  return path;
}

Result<UrdfChain> build_urdf_chain(const std::string& urdf_text, const std::string& base, const std::string& tip,
                                   const std::map<std::string, TriangleMesh>& meshes) {
  std::map<std::string, std::vector<CollisionShape>> capsules;
  CSPZ_ASSIGN_OR_RETURN(const std::shared_ptr<urdf::ModelInterface> model, parse_urdf(urdf_text, &capsules));
  CSPZ_ASSIGN_OR_RETURN(const std::vector<urdf::LinkConstSharedPtr> path, chain_path(*model, base, tip));
  UrdfChain out;
  for (size_t i = 0; i < path.size(); ++i) {
    const urdf::Link& link = *path[i];
    ChainLink cl;
    cl.name = link.name;
    CSPZ_ASSIGN_OR_RETURN(cl.shapes, link_shapes(link, meshes));
    if (const auto c = capsules.find(link.name); c != capsules.end())
      cl.shapes.insert(cl.shapes.end(), c->second.begin(), c->second.end());
    if (i > 0) {
      const urdf::Joint& j = *link.parent_joint;
      const KDL::Frame to_joint = to_kdl(j.parent_to_joint_origin_transform);
      KDL::Joint kj(j.name, KDL::Joint::Fixed);
      switch (j.type) {
        case urdf::Joint::FIXED:
          break;
        case urdf::Joint::REVOLUTE:
        case urdf::Joint::CONTINUOUS: {
          // KDL turns about the axis through the joint's origin, both in the parent's frame.
          kj = KDL::Joint(j.name, to_joint.p, to_joint.M * to_kdl(j.axis), KDL::Joint::RotAxis);
          MovableJoint mj{j.name};
          if (j.type == urdf::Joint::REVOLUTE) {
            if (!j.limits) return Status::invalid_argument("revolute joint '" + j.name + "' has no limits");
            mj.min_deg = limit_deg(j.limits->lower);
            mj.max_deg = limit_deg(j.limits->upper);
            if (!(mj.min_deg < mj.max_deg)) {
              return Status::invalid_argument("joint '" + j.name + "' has an empty range (lower >= upper)");
            }
          }
          out.joints.push_back(mj);
          break;
        }
        default: {
          const char* kind = j.type == urdf::Joint::PRISMATIC  ? "prismatic"
                             : j.type == urdf::Joint::FLOATING ? "floating"
                             : j.type == urdf::Joint::PLANAR   ? "planar"
                                                               : "of unknown type";
          return Status::unsupported("joint '" + j.name + "' is " + kind +
                                     "; only revolute, continuous and fixed joints are supported");
        }
      }
      out.chain.addSegment(KDL::Segment(link.name, kj, to_joint, link_inertia(link)));
    }
    cl.moved_by = static_cast<int>(out.joints.size());
    out.links.push_back(std::move(cl));
  }
  if (out.joints.empty())
    return Status::invalid_argument("the chain from '" + base + "' to '" + tip + "' has no movable joint");
  return out;
}

}  // namespace cspz::detail
