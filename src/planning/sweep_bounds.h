// Bounds on how far robot points move along a straight joint-space segment.
//
// For a revolute joint i, a point at distance d from the joint's axis moves at most
// d |dq_i| when the joint turns by dq_i; over a straight segment dq all joints move
// together, so a point moves at most sum_i d_i |dq_i|. d_i is bounded without knowing
// the configuration by the triangle inequality along the chain: the distance from joint
// i's origin to a body on the moving side of joint k >= i is at most
//   sum_{j=i+1..k} |origin_j in frame j-1| + max_{p in body} |p in frame k|,
// which also bounds the distance from the axis. A prismatic joint moves every point on
// its moving side by |dq_i| (radius 1).
#pragma once

#include <cmath>
#include <vector>

#include "binpick/grasping/robot_bodies.h"

namespace binpick::planning_internal {

struct SweepBounds {
  // radius[b][i]: bound for body b (RobotBodies::bodies() order) about joint i; 0 when
  // joint i does not move body b.
  std::vector<std::vector<double>> radius;
  // max over bodies: the planner's per-joint bound.
  std::vector<double> joint_radius;
  // For a part in the gripper: per joint, the chain length from its axis to the last
  // joint moving the tool (-1: prismatic), and the flange in that joint's frame.
  std::vector<double> tool_chain;
  Pose joint_from_flange = Pose::Identity();
};

// radius[i] of a part held on the flange (carried_radius(bounds, part)[i] bounds how far
// any of its points is from joint i's axis); zeros without a body.
std::vector<double> carried_radius(const SweepBounds& bounds, const CarriedPart& part);

SweepBounds compute_sweep_bounds(const RobotBodies& robot);

// sum_i radius[i] |b_i - a_i|: no point that `radius` bounds moves further along the
// straight joint-space motion a -> b.
inline double sweep_distance(const std::vector<double>& radius, const JointVector& a, const JointVector& b) {
  double d = 0;
  for (int i = 0; i < a.size(); ++i) d += radius[static_cast<size_t>(i)] * std::abs(b[i] - a[i]);
  return d;
}

// Corners of a shape's bounding box (mesh: its vertices) in the shape's parent frame.
void shape_points(const PlacedShape& shape, std::vector<Eigen::Vector3d>* points);

}  // namespace binpick::planning_internal
