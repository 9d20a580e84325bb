// A serial kinematic chain read from a URDF: the movable joints between a base link and
// a tip link, their limits, the links on the way with their collision shapes, and forward
// kinematics.
//
// Forward kinematics composes, for every movable joint i (base to tip),
//   base_from_tip(q) = P_1 M_1(q_1) P_2 M_2(q_2) ... P_n M_n(q_n) P_tip
// where P_i is the constant transform from the previous movable joint's frame (or the
// base link) to joint i's frame at q_i = 0 (all fixed joints in between folded in) and
// M_i(q_i) is the rotation about (or translation along) the joint axis in that frame.
//
// The chain is immutable once loaded and safe to share between threads.
//
//   KinematicChain robot = KinematicChain::from_urdf("robots/kr5_sixx_r650.urdf");
//   JointVector q = JointVector::Zero(robot.dof());
//   Pose base_from_flange = robot.fk(q);
#pragma once

#include <Eigen/Core>
#include <random>
#include <string>
#include <vector>

#include "binpick/core/pose.h"
#include "binpick/core/shapes.h"

namespace binpick {

// Joint values (rad or m), at most 8 of them, stored inline (no heap allocation).
using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 8, 1>;
constexpr int kMaxDof = 8;

enum class JointType { kRevolute, kContinuous, kPrismatic };

struct JointInfo {
  std::string name;
  // Position limits. A continuous joint has lower = -inf, upper = +inf.
  double lower = 0, upper = 0;
  double max_velocity = 0;      // rad/s (m/s for prismatic joints), from the URDF
  double max_acceleration = 0;  // 0 = unknown (URDF does not carry it)
  JointType type = JointType::kRevolute;
};

struct LinkInfo {
  std::string name;
  std::vector<PlacedShape> collision;  // shapes in the link frame
  bool moving = false;                 // below the first movable joint
  // The URDF gives it neither <visual> nor <collision>: a frame (flange, tool0), not a body.
  bool frame_only = false;
};

// How a link's collision mesh is tested: as the convex hull of its vertices (fast, and
// safe: it contains the mesh) or as its triangles in a bounding-volume hierarchy (exact
// for concave links, slower).
enum class LinkCollision { kConvexHull, kMesh };
const char* to_string(LinkCollision c);  // "convex", "mesh"

// How a URDF is loaded.
struct UrdfOptions {
  std::string base_link;  // empty: the URDF's root
  std::string tip_link;   // empty: the single leaf below the base
  // Folders that package://PKG/... URIs are looked up in, in order (a folder is a package
  // when its package.xml names PKG, searched a few levels down as ROS does).
  std::vector<std::string> package_path;
  LinkCollision collision = LinkCollision::kConvexHull;
  // false: kinematics only, collision meshes are neither resolved nor read.
  bool load_meshes = true;
  // true: a mesh that cannot be resolved or read is a warning (listed in warnings() and
  // missing_meshes()) and its link is left without it; false: an InputError.
  bool allow_missing_meshes = false;
};

// A collision mesh that was not loaded (with UrdfOptions::allow_missing_meshes).
struct MissingMesh {
  std::string link;
  std::string uri;     // as the URDF writes it
  std::string reason;  // what was searched, or why the file could not be read
};

// The constant geometry of one movable joint: where it sits relative to the previous
// movable joint's moving frame (or the base link) and its unit axis in its own frame.
struct ChainJoint {
  Pose prev_from_joint = Pose::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  JointType type = JointType::kRevolute;
};

class KinematicChain {
 public:
  // Loads a URDF with urdfdom; base/tip default to the root link and the single leaf of
  // the tree (an error if there are several leaves). Throws InputError naming the file
  // (and the link or joint) on bad input: missing file, malformed XML, unknown links, no
  // chain between base and tip, non-finite numbers, unsupported joint types on the chain,
  // a collision mesh that cannot be resolved or read (unless allow_missing_meshes).
  // Collision meshes (STL, COLLADA, OBJ, with the URDF's scale) become convex hulls or
  // triangle meshes as options.collision says; processed meshes are cached per file.
  static KinematicChain from_urdf(const std::string& urdf_path, const UrdfOptions& options);
  static KinematicChain from_urdf(const std::string& urdf_path, const std::string& base_link = "",
                                  const std::string& tip_link = "");

  int dof() const { return static_cast<int>(joints_.size()); }
  const std::vector<JointInfo>& joints() const { return joints_; }  // movable joints, base to tip
  const std::vector<LinkInfo>& links() const { return links_; }     // every link on the chain, base..tip
  const std::vector<ChainJoint>& chain_joints() const { return chain_joints_; }
  // Constant transform from the last movable joint's moving frame to the tip link.
  const Pose& last_joint_from_tip() const { return last_joint_from_tip_; }
  const std::string& base_link() const { return base_link_; }
  const std::string& tip_link() const { return tip_link_; }
  const std::string& source() const { return source_; }  // the URDF path
  const std::string& robot_name() const { return robot_name_; }
  const std::vector<std::string>& warnings() const { return warnings_; }
  // Every link of the URDF, on the chain or not (SRDF files name them).
  const std::vector<std::string>& urdf_links() const { return urdf_links_; }
  LinkCollision collision_mode() const { return collision_mode_; }
  int meshes_loaded() const { return meshes_loaded_; }
  const std::vector<MissingMesh>& missing_meshes() const { return missing_meshes_; }

  // base_from_tip. q must have dof() entries.
  Pose fk(const JointVector& q) const;
  // One pose per links()[i], in the base frame.
  void link_poses(const JointVector& q, std::vector<Pose>* base_from_link) const;
  // base_from_joint_i (the moving frame of each movable joint, after its motion) and the
  // tip pose, for Jacobians.
  void joint_frames(const JointVector& q, std::vector<Pose>* base_from_joint, Pose* base_from_tip) const;
  // The 6 x dof geometric Jacobian of the tip origin in the base frame: rows 0-2 linear
  // velocity, rows 3-5 angular velocity.
  Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxDof> jacobian(const JointVector& q) const;

  bool within_limits(const JointVector& q, double tol = 1e-9) const;

 private:
  KinematicChain() = default;

  std::string source_;
  std::string robot_name_;
  std::string base_link_;
  std::string tip_link_;
  std::vector<JointInfo> joints_;
  std::vector<ChainJoint> chain_joints_;
  Pose last_joint_from_tip_ = Pose::Identity();
  std::vector<LinkInfo> links_;
  // For links_[i]: index of the last movable joint before it (-1: none) and the constant
  // transform from that joint's moving frame (or the base) to the link.
  std::vector<int> link_joint_;
  std::vector<Pose> joint_from_link_;
  std::vector<std::string> warnings_;
  std::vector<std::string> urdf_links_;
  LinkCollision collision_mode_ = LinkCollision::kConvexHull;
  int meshes_loaded_ = 0;
  std::vector<MissingMesh> missing_meshes_;
};

// The folders of the ROS_PACKAGE_PATH environment variable (colon-separated), empty
// entries dropped; none when it is unset.
std::vector<std::string> ros_package_path();

// A configuration drawn uniformly within the joint limits (continuous joints in
// [-pi, pi]). Deterministic for a given generator state.
JointVector random_configuration(const KinematicChain& chain, std::mt19937_64& rng);

}  // namespace binpick
