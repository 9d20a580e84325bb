#include "planning/sweep_bounds.h"

#include <algorithm>
#include <variant>

namespace binpick::planning_internal {

void shape_points(const PlacedShape& s, std::vector<Eigen::Vector3d>* points) {
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
  if (const auto* b = std::get_if<Box>(&s.shape)) {
    half = b->size / 2;
  } else if (const auto* c = std::get_if<Cylinder>(&s.shape)) {
    half = Eigen::Vector3d(c->radius, c->radius, c->length / 2);
  } else if (const auto* c = std::get_if<Capsule>(&s.shape)) {
    half = Eigen::Vector3d(c->radius, c->radius, c->length / 2 + c->radius);
  } else if (const auto* sp = std::get_if<Sphere>(&s.shape)) {
    half = Eigen::Vector3d::Constant(sp->radius);
  } else if (const auto* m = std::get_if<Mesh>(&s.shape)) {
    if (m->mesh) {
      for (const auto& v : m->mesh->vertices) points->push_back(s.parent_from_shape * v);
    }
    return;
  }
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d corner((k & 1) ? half.x() : -half.x(), (k & 2) ? half.y() : -half.y(),
                                 (k & 4) ? half.z() : -half.z());
    points->push_back(s.parent_from_shape * corner);
  }
}

SweepBounds compute_sweep_bounds(const RobotBodies& robot) {
  const KinematicChain& chain = *robot.cell().robot;
  const int dof = chain.dof();
  // Body frames: the links with collision shapes in chain order, then the tool on the
  // tip link (RobotBodies' construction).
  std::vector<size_t> body_link;
  for (size_t i = 0; i < chain.links().size(); ++i) {
    if (!chain.links()[i].collision.empty()) body_link.push_back(i);
  }
  body_link.push_back(chain.links().size() - 1);

  // Which joint last moves each link: perturb each joint and see which links move.
  JointVector q0 = JointVector::Zero(dof);
  for (int j = 0; j < dof; ++j) {
    const JointInfo& info = chain.joints()[static_cast<size_t>(j)];
    if (std::isfinite(info.lower) && std::isfinite(info.upper)) q0[j] = 0.5 * (info.lower + info.upper);
  }
  std::vector<Pose> links0, links1, joints0;
  Pose tip0;
  chain.link_poses(q0, &links0);
  chain.joint_frames(q0, &joints0, &tip0);
  std::vector<int> last_joint(links0.size(), -1);
  for (int j = 0; j < dof; ++j) {
    JointVector q = q0;
    q[j] += 0.3;
    chain.link_poses(q, &links1);
    for (size_t l = 0; l < links0.size(); ++l) {
      if (!links0[l].isApprox(links1[l], 1e-12)) last_joint[l] = j;
    }
  }
  // |origin of joint j in the moving frame of joint j-1|.
  std::vector<double> hop(static_cast<size_t>(dof), 0.0);
  for (int j = 1; j < dof; ++j) {
    hop[static_cast<size_t>(j)] =
        (joints0[static_cast<size_t>(j - 1)].inverse() * joints0[static_cast<size_t>(j)]).translation().norm();
  }

  SweepBounds out;
  out.joint_radius.assign(static_cast<size_t>(dof), 0.0);
  const BodySet& bodies = robot.bodies();
  std::vector<Eigen::Vector3d> points;
  for (size_t b = 0; b < bodies.size(); ++b) {
    std::vector<double> r(static_cast<size_t>(dof), 0.0);
    const size_t link = body_link[std::min(b, body_link.size() - 1)];
    const int k = last_joint[link];
    if (k >= 0) {
      const Pose joint_from_body = joints0[static_cast<size_t>(k)].inverse() * links0[link];
      points.clear();
      for (const PlacedShape& s : bodies.body(b).shapes) shape_points(s, &points);
      double extent = 0;
      for (const auto& p : points) extent = std::max(extent, (joint_from_body * p).norm());
      const bool tool = b + 1 == bodies.size();
      if (tool) {
        out.tool_chain.assign(static_cast<size_t>(dof), -1.0);
        out.joint_from_flange = joint_from_body;
      }
      double chain_length = 0;
      for (int i = k; i >= 0; --i) {
        if (i < k) chain_length += hop[static_cast<size_t>(i + 1)];
        const bool prismatic = chain.joints()[static_cast<size_t>(i)].type == JointType::kPrismatic;
        r[static_cast<size_t>(i)] = prismatic ? 1.0 : chain_length + extent;
        if (tool) out.tool_chain[static_cast<size_t>(i)] = prismatic ? -1.0 : chain_length;
      }
    }
    for (int i = 0; i < dof; ++i) out.joint_radius[static_cast<size_t>(i)] = std::max(out.joint_radius[static_cast<size_t>(i)], r[static_cast<size_t>(i)]);
    out.radius.push_back(std::move(r));
  }
  return out;
}

std::vector<double> carried_radius(const SweepBounds& bounds, const CarriedPart& part) {
  std::vector<double> r(bounds.tool_chain.size(), 0.0);
  if (part.body == nullptr) return r;
  std::vector<Eigen::Vector3d> points;
  for (size_t b = 0; b < part.body->size(); ++b) {
    for (const PlacedShape& s : part.body->body(b).shapes) shape_points(s, &points);
  }
  double extent = 0;
  const Pose joint_from_part = bounds.joint_from_flange * part.flange_from_part;
  for (const auto& p : points) extent = std::max(extent, (joint_from_part * p).norm());
  for (size_t i = 0; i < r.size(); ++i) r[i] = bounds.tool_chain[i] < 0 ? 1.0 : bounds.tool_chain[i] + extent;
  return r;
}

}  // namespace binpick::planning_internal
