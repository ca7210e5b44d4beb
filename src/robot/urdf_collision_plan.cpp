#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/halfspace.h>
#include <fcl/geometry/shape/sphere.h>
#include <algorithm>
#include <cstdlib>
#include <set>
#include <string>

#include "robot/urdf_model.h"

namespace cspz::detail {
namespace {

std::shared_ptr<fcl::CollisionGeometryd> fcl_geometry(const CollisionShape& s) {
  std::shared_ptr<fcl::CollisionGeometryd> g;
  switch (s.kind) {
    case CollisionShape::Kind::kSphere:
      g = std::make_shared<fcl::Sphered>(s.size[0]);
      break;
    case CollisionShape::Kind::kBox:
      g = std::make_shared<fcl::Boxd>(s.size[0], s.size[1], s.size[2]);
      break;
    case CollisionShape::Kind::kCylinder:
      g = std::make_shared<fcl::Cylinderd>(s.size[0], s.size[1]);
      break;
    case CollisionShape::Kind::kCapsule:
      g = std::make_shared<fcl::Capsuled>(s.size[0], s.size[1]);
      break;
    case CollisionShape::Kind::kMesh: {
      const TriangleMesh& m = *s.mesh;
      std::vector<fcl::Vector3d> points;
      for (size_t v = 0; v + 2 < m.vertices.size(); v += 3)
        points.emplace_back(m.vertices[v] * s.size[0], m.vertices[v + 1] * s.size[1], m.vertices[v + 2] * s.size[2]);
      std::vector<fcl::Triangle> triangles;
      for (size_t t = 0; t + 2 < m.triangles.size(); t += 3)
        triangles.emplace_back(m.triangles[t], m.triangles[t + 1], m.triangles[t + 2]);
      auto bvh = std::make_shared<MeshGeometry>();
      bvh->beginModel();
      bvh->addSubModel(points, triangles);
      bvh->endModel();
      g = bvh;
      break;
    }
  }
  g->computeLocalAABB();
  return g;
}

// The scene in the base frame: plane x = base x, plane y (up) = base z.
std::vector<UrdfCollisionPlan::SceneObject> fcl_scene(const Scene& scene) {
  std::vector<UrdfCollisionPlan::SceneObject> out;
  if (scene.truss_x) {
    // Solid where n . p < d: x < truss_x.
    auto h = std::make_shared<fcl::Halfspaced>(fcl::Vector3d(1, 0, 0), *scene.truss_x);
    h->computeLocalAABB();
    out.push_back({h, KDL::Frame::Identity(), "truss"});
  }
  for (size_t i = 0; i < scene.boxes.size(); ++i) {
    const SceneBox& b = scene.boxes[i];
    auto box = std::make_shared<fcl::Boxd>(b.x_max - b.x_min, kSceneBoxDepth, b.y_max - b.y_min);
    box->computeLocalAABB();
    out.push_back({box, KDL::Frame(KDL::Vector((b.x_min + b.x_max) / 2, 0, (b.y_min + b.y_max) / 2)),
                   "box " + std::to_string(i)});
  }
  return out;
}

// The part pairs of the links with shapes: link with link (in chain order), then each moving
// link with each scene object.
void add_part_pairs(const UrdfChain& chain, const std::set<std::pair<int, int>>& allowed, UrdfCollisionPlan& plan) {
  const int links = static_cast<int>(chain.links.size());
  std::vector<std::vector<int>> shapes_of(static_cast<size_t>(links));
  for (size_t s = 0; s < plan.shapes.size(); ++s)
    shapes_of[static_cast<size_t>(plan.shapes[s].link)].push_back(static_cast<int>(s));
  for (int la = 0; la < links; ++la) {
    for (int lb = la + 1; lb < links; ++lb) {
      if (shapes_of[static_cast<size_t>(la)].empty() || shapes_of[static_cast<size_t>(lb)].empty()) continue;
      const bool adjacent = lb - la == 1;
      plan.part_pairs.push_back({chain.links[static_cast<size_t>(la)].name, chain.links[static_cast<size_t>(lb)].name,
                                 false, adjacent, !adjacent && !allowed.count({la, lb})});
      std::vector<std::pair<int, int>> shape_pairs;
      for (int a : shapes_of[static_cast<size_t>(la)]) {
        for (int b : shapes_of[static_cast<size_t>(lb)]) shape_pairs.push_back({a, b});
      }
      plan.part_shapes.push_back(std::move(shape_pairs));
    }
  }
  for (int l = 0; l < links; ++l) {
    if (chain.links[static_cast<size_t>(l)].moved_by == 0 || shapes_of[static_cast<size_t>(l)].empty()) continue;
    for (size_t o = 0; o < plan.scene.size(); ++o) {
      plan.part_pairs.push_back({chain.links[static_cast<size_t>(l)].name, plan.scene[o].name, true, false, true});
      std::vector<std::pair<int, int>> shape_pairs;
      for (int a : shapes_of[static_cast<size_t>(l)]) shape_pairs.push_back({a, static_cast<int>(o)});
      plan.part_shapes.push_back(std::move(shape_pairs));
    }
  }
}

}  // namespace

std::shared_ptr<fcl::CollisionGeometryd> copy_geometry(const fcl::CollisionGeometryd& g) {
  std::shared_ptr<fcl::CollisionGeometryd> copy;
  switch (g.getNodeType()) {
    case fcl::GEOM_SPHERE:
      copy = std::make_shared<fcl::Sphered>(static_cast<const fcl::Sphered&>(g));
      break;
    case fcl::GEOM_BOX:
      copy = std::make_shared<fcl::Boxd>(static_cast<const fcl::Boxd&>(g));
      break;
    case fcl::GEOM_CYLINDER:
      copy = std::make_shared<fcl::Cylinderd>(static_cast<const fcl::Cylinderd&>(g));
      break;
    case fcl::GEOM_CAPSULE:
      copy = std::make_shared<fcl::Capsuled>(static_cast<const fcl::Capsuled&>(g));
      break;
    case fcl::GEOM_HALFSPACE:
      copy = std::make_shared<fcl::Halfspaced>(static_cast<const fcl::Halfspaced&>(g));
      break;
    case fcl::BV_OBBRSS:
      copy = std::make_shared<MeshGeometry>(static_cast<const MeshGeometry&>(g));
      break;
    default:
      std::abort();  // plan_urdf_collisions makes no other shape
  }
  return copy;
}

Result<UrdfCollisionPlan> plan_urdf_collisions(const UrdfChain& chain, const UrdfRobotSpec& spec) {
  auto link_index = [&](const std::string& name) {
    for (size_t i = 0; i < chain.links.size(); ++i) {
      if (chain.links[i].name == name) return static_cast<int>(i);
    }
    return -1;
  };
  std::set<std::pair<int, int>> allowed;
  for (const auto& [a, b] : spec.allowed_pairs) {
    const int ia = link_index(a), ib = link_index(b);
    if (ia < 0 || ib < 0) {
      return Status::not_found("allowed pair (" + a + ", " + b + ") names link '" + (ia < 0 ? a : b) +
                               "', which is not on the chain from '" + spec.base_link + "' to '" + spec.tip_link + "'");
    }
    allowed.insert({std::min(ia, ib), std::max(ia, ib)});
  }

  UrdfCollisionPlan plan;
  for (size_t l = 0; l < chain.links.size(); ++l) {
    for (const CollisionShape& s : chain.links[l].shapes)
      plan.shapes.push_back({static_cast<int>(l), fcl_geometry(s), s.origin});
  }
  plan.scene = fcl_scene(spec.scene);
  const size_t joints = chain.joints.size();
  plan.pairs.resize(joints);
  plan.scene_pairs.resize(joints);
  const int n_shapes = static_cast<int>(plan.shapes.size());
  for (int a = 0; a < n_shapes; ++a) {
    const int la = plan.shapes[static_cast<size_t>(a)].link;
    const int moved_a = chain.links[static_cast<size_t>(la)].moved_by;
    // Links fixed to the base are mounted on the scene: only moving links meet it.
    if (moved_a > 0) {
      for (int o = 0; o < static_cast<int>(plan.scene.size()); ++o)
        plan.scene_pairs[static_cast<size_t>(moved_a - 1)].push_back({a, o});
    }
    for (int b = a + 1; b < n_shapes; ++b) {
      const int lb = plan.shapes[static_cast<size_t>(b)].link;
      // Same link, adjacent links (one joint apart) and allowed pairs are never checked.
      if (lb - la <= 1 || allowed.count({la, lb})) continue;
      const int moved = std::max(moved_a, chain.links[static_cast<size_t>(lb)].moved_by);
      (moved == 0 ? plan.static_pairs : plan.pairs[static_cast<size_t>(moved - 1)]).push_back({a, b});
    }
  }
  add_part_pairs(chain, allowed, plan);
  return plan;
}

}  // namespace cspz::detail
