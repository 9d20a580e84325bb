#include "binpick/grasping/robot_bodies.h"

#include <random>

namespace binpick {
namespace {

// The tool body: tool collision shapes (flange frame) and every TCP's gripper.
Body make_tool_body(const Cell& cell) {
  Body tool{"tool:" + cell.tool.name, cell.tool.collision};
  for (const TcpInfo& tcp : cell.tool.tcps) {
    for (const PlacedShape& s : tcp.collision) {
      tool.shapes.push_back({s.name, s.shape, tcp.flange_from_tcp * s.parent_from_shape});
    }
  }
  return tool;
}

}  // namespace

RobotBodies::RobotBodies(const Cell& cell, const RobotBodiesOptions& options) : cell_(&cell) {
  const KinematicChain& chain = *cell.robot;
  std::vector<Body> bodies;
  for (size_t i = 0; i < chain.links().size(); ++i) {
    const LinkInfo& link = chain.links()[i];
    if (link.collision.empty()) continue;
    bodies.push_back({link.name, link.collision});
    body_link_.push_back(static_cast<int>(i));
  }
  tool_body_ = bodies.size();
  bodies.push_back(make_tool_body(cell));
  body_link_.push_back(-1);
  bodies_ = std::make_shared<const BodySet>(bodies);
  tool_only_ = std::make_shared<const BodySet>(std::vector<Body>{bodies.back()});

  const size_t n = bodies.size();
  flags_.assign(n, kBodyDefault);
  // The base link (first body, before any joint) never moves: checking it against the
  // world it stands in is wasted work, but it stays in self-collision checks.
  if (!body_link_.empty() && body_link_[0] == 0) flags_[0] = kBodyIgnoresMap | kBodyIgnoresBin | kBodyIgnoresStatic;
  flags_touch_ = flags_;
  flags_touch_[tool_body_] |= kBodyTouchesTarget;

  // Self-collision pairs: adjacent bodies along the chain are allowed to touch...
  allowed_ = AllowedPairs(n);
  for (size_t i = 0; i + 1 < n; ++i) allowed_.allow(i, i + 1);
  // ... and sampling classifies the rest.
  std::vector<int> hits(n * n, 0);
  const BinMap empty_map(cell.bin);
  const CollisionWorld empty_world(cell.bin, {}, empty_map);
  CollisionScratch scratch(empty_world, *bodies_);
  // One mask per candidate pair that leaves only that pair to check.
  std::vector<std::pair<size_t, size_t>> pairs;
  std::vector<AllowedPairs> only;
  for (size_t a = 0; a < n; ++a) {
    for (size_t b = a + 2; b < n; ++b) {
      AllowedPairs mask(n);
      for (size_t x = 0; x < n; ++x) {
        for (size_t y = x + 1; y < n; ++y) {
          if (!(x == a && y == b)) mask.allow(x, y);
        }
      }
      pairs.emplace_back(a, b);
      only.push_back(mask);
    }
  }
  std::mt19937_64 rng(options.seed);
  std::vector<Pose> poses;
  for (int s = 0; s < options.self_collision_samples; ++s) {
    body_poses(random_configuration(chain, rng), &poses);
    for (size_t k = 0; k < pairs.size(); ++k) {
      if (scratch.bodies_collide(poses, only[k])) ++hits[pairs[k].first * n + pairs[k].second];
    }
  }
  for (size_t a = 0; a < n; ++a) {
    for (size_t b = a + 2; b < n; ++b) {
      const int h = hits[a * n + b];
      if (h == 0 || h == options.self_collision_samples) {
        allowed_.allow(a, b);
      } else {
        ++checked_pairs_;
      }
    }
  }
}

void RobotBodies::body_poses(const JointVector& q, std::vector<Pose>* out) const {
  thread_local std::vector<Pose> links;
  cell_->robot->link_poses(q, &links);
  out->resize(body_link_.size());
  for (size_t i = 0; i < body_link_.size(); ++i) {
    (*out)[i] = body_link_[i] >= 0 ? links[static_cast<size_t>(body_link_[i])] : links.back();
  }
}

RobotScratch::RobotScratch(const RobotBodies& robot, const CollisionWorld& world)
    : robot_(&robot), world_(world), arm_(world, robot.bodies()), tool_(world, robot.tool_only()) {
  tool_pose_.resize(1);
  tool_flags_ = {kBodyDefault};
  tool_flags_touch_ = {kBodyTouchesTarget};
}

bool RobotScratch::in_collision(const JointVector& q, bool touch_target, CollisionReport* report) {
  ++checks_;
  robot_->body_poses(q, &poses_);
  if (arm_.collides(poses_, robot_->flags(touch_target), report)) return true;
  return arm_.bodies_collide(poses_, robot_->allowed_pairs());
}

bool RobotScratch::tool_in_collision(const Pose& base_from_flange, bool touch_target, CollisionReport* report) {
  ++checks_;
  tool_pose_[0] = base_from_flange;
  return tool_.collides(tool_pose_, touch_target ? tool_flags_touch_ : tool_flags_, report);
}

}  // namespace binpick
