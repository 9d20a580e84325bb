// Collision primitives shared by robot links, tools, the bin and static cell geometry.
// All sizes in metres; every shape is centred on its own frame (a cylinder or capsule
// along its z axis, a box with half of its size on each side), as in URDF.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "binpick/core/pose.h"

namespace binpick {

struct Box {
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // full edge lengths
};
struct Cylinder {
  double radius = 0;
  double length = 0;
};
struct Capsule {  // cylinder of `length` between the centres of two hemispheres
  double radius = 0;
  double length = 0;
};
struct Sphere {
  double radius = 0;
};
// A triangle mesh, shared read-only between the shapes that use it.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;
};
struct Mesh {
  std::shared_ptr<const TriangleMesh> mesh;
  // The mesh is a closed convex hull: collision tests treat it as a solid convex body
  // (FCL's GJK on fcl::Convex) rather than as a triangle soup (a BVH of its triangles).
  bool convex = false;
};

using Shape = std::variant<Box, Cylinder, Capsule, Sphere, Mesh>;

// A shape placed in some parent frame (a link, a tool flange, the cell base).
struct PlacedShape {
  std::string name;
  Shape shape;
  Pose parent_from_shape = Pose::Identity();
};

// The container the parts lie in: an open-top box. base_from_bin puts the bin frame at
// the centre of the inner floor, z up out of the bin.
struct BinGeometry {
  Pose base_from_bin = Pose::Identity();
  Eigen::Vector3d inner_size = Eigen::Vector3d::Zero();  // x, y, depth (inner)
  double wall_thickness = 0.005;
  double floor_thickness = 0.005;

  // The floor and the four walls as five boxes in the bin frame, the floor first, named
  // kBinFloor.
  std::vector<PlacedShape> wall_shapes() const;
  static constexpr const char* kBinFloor = "bin_floor";
};

}  // namespace binpick
