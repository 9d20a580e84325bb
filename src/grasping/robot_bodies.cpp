#include "binpick/grasping/robot_bodies.h"

#include <algorithm>
#include <random>
#include <set>
#include <utility>

#include "grasping/collision_text.h"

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

  // Self-collision pairs. With an SRDF its pairs decide for the robot's own links, and
  // only pairs with the tool are left to sampling (the tool is on the last body, next to
  // the flange link). Without, adjacent bodies along the chain are allowed to touch...
  allowed_ = AllowedPairs(n);
  const bool srdf = cell.srdf.has_value();
  const auto is_link = [&](size_t b) { return body_link_[b] >= 0; };
  if (srdf) {
    std::set<std::pair<std::string, std::string>> disabled;
    for (const DisabledCollision& d : cell.srdf->disabled) {
      disabled.insert({d.link1, d.link2});
      disabled.insert({d.link2, d.link1});
    }
    for (size_t a = 0; a < n; ++a) {
      for (size_t b = a + 1; b < n; ++b) {
        if (is_link(a) && is_link(b) && disabled.count({bodies[a].name, bodies[b].name})) {
          allowed_.allow(a, b);
          ++srdf_pairs_;
        }
      }
    }
    if (tool_body_ > 0) allowed_.allow(tool_body_ - 1, tool_body_);
  } else {
    for (size_t i = 0; i + 1 < n; ++i) allowed_.allow(i, i + 1);
  }
  // ... and sampling classifies the rest.
  std::vector<int> hits(n * n, 0);
  const BinMap empty_map(cell.bin);
  const CollisionWorld empty_world(cell.bin, {}, empty_map);
  CollisionScratch scratch(empty_world, *bodies_);
  // One mask per candidate pair that leaves only that pair to check.
  std::vector<std::pair<size_t, size_t>> pairs;
  std::vector<AllowedPairs> only;
  const auto sampled = [&](size_t a, size_t b) {
    return !allowed_.allowed(a, b) && !(srdf && is_link(a) && is_link(b));
  };
  for (size_t a = 0; a < n; ++a) {
    for (size_t b = a + 1; b < n; ++b) {
      if (!sampled(a, b)) continue;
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
    for (size_t b = a + 1; b < n; ++b) {
      if (allowed_.allowed(a, b)) continue;
      const int h = hits[a * n + b];
      if (sampled(a, b) && (h == 0 || h == options.self_collision_samples)) {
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
  for (const bool touch : {false, true}) {
    std::vector<uint32_t>& f = map_flags_[touch ? 1 : 0];
    f = robot.flags(touch);
    for (uint32_t& x : f) x |= kMapOnly;
  }
}

const std::vector<Pose>& RobotScratch::place_part() {
  std::fill(part_pose_.begin(), part_pose_.end(), poses_[robot_->tool_body()] * carried_->flange_from_part);
  return part_pose_;
}

bool RobotScratch::in_collision(const JointVector& q, bool touch_target, CollisionReport* report) {
  ++checks_;
  robot_->body_poses(q, &poses_);
  if (arm_.collides(poses_, robot_->flags(touch_target), report)) return true;
  if (arm_.bodies_collide(poses_, robot_->allowed_pairs())) return true;
  if (!part_) return false;
  CollisionReport part_report;
  if (!part_->collides(place_part(), part_flags_, report ? &part_report : nullptr)) return false;
  if (report) {
    for (Contact c : part_report.contacts) {
      c.body = robot_->bodies().size();  // the part
      report->contacts.push_back(c);
    }
    report->fcl_calls += part_report.fcl_calls;
  }
  return true;
}

bool RobotScratch::map_collision(const JointVector& q, bool touch_target) {
  ++checks_;
  robot_->body_poses(q, &poses_);
  if (arm_.collides(poses_, map_flags_[touch_target ? 1 : 0])) return true;
  return part_ && part_->collides(place_part(), map_part_flags_);
}

bool RobotScratch::map_out_of_reach(const JointVector& q, bool touch_target, double reach) {
  robot_->body_poses(q, &poses_);
  if (!arm_.map_out_of_reach(poses_, robot_->flags(touch_target), reach)) return false;
  return !part_ || part_->map_out_of_reach(place_part(), part_flags_, reach);
}

CarriedPart grasped_part(const Cell& cell, std::shared_ptr<const BodySet> body, const JointVector& q_grasp,
                         const Pose& base_from_part) {
  return CarriedPart{std::move(body), cell.base_from_flange(q_grasp).inverse() * base_from_part};
}

void RobotScratch::carry(const CarriedPart* part) {
  part_.reset();
  carried_.reset();
  if (part == nullptr || part->body == nullptr || part->body->size() == 0) return;
  carried_ = *part;
  part_.emplace(world_, *carried_->body);
  part_pose_.assign(carried_->body->size(), Pose::Identity());
  part_flags_.assign(carried_->body->size(), kBodyTouchesTarget);
  map_part_flags_.assign(carried_->body->size(), kBodyTouchesTarget | kMapOnly);
}

RobotScratch RobotScratch::fresh() const {
  RobotScratch s(*robot_, world_);
  s.carry(carried());
  return s;
}

bool RobotScratch::world_collision(const JointVector& q, CollisionReport* report) {
  robot_->body_poses(q, &poses_);
  return arm_.collides(poses_, robot_->flags(false), report);
}

bool RobotScratch::self_collision(const JointVector& q, std::pair<size_t, size_t>* pair) {
  robot_->body_poses(q, &poses_);
  return arm_.bodies_collide(poses_, robot_->allowed_pairs(), pair);
}

bool RobotScratch::tool_in_collision(const Pose& base_from_flange, bool touch_target, CollisionReport* report) {
  ++checks_;
  tool_pose_[0] = base_from_flange;
  return tool_.collides(tool_pose_, touch_target ? tool_flags_touch_ : tool_flags_, report);
}

}  // namespace binpick

namespace binpick {

std::vector<CellCheckItem> check_cell_collisions(const Cell& cell, const RobotBodies& robot) {
  std::vector<CellCheckItem> items;
  // Geometry on every moving link.
  {
    CellCheckItem item{"link_geometry", true, ""};
    std::vector<std::string> bare, declared;
    int bodies = 0, with_shapes = 0;
    for (const LinkInfo& l : cell.robot->links()) {
      if (!l.moving || l.frame_only) continue;
      ++bodies;
      if (!l.collision.empty()) {
        ++with_shapes;
      } else if (std::find(cell.links_without_geometry.begin(), cell.links_without_geometry.end(), l.name) !=
                 cell.links_without_geometry.end()) {
        declared.push_back(l.name);
      } else {
        bare.push_back(l.name);
      }
    }
    const auto names = [](const std::vector<std::string>& v) {
      std::string s;
      for (const auto& n : v) s += " " + n;
      return s;
    };
    if (bare.empty()) {
      item.detail = std::to_string(with_shapes) + " of " + std::to_string(bodies) +
                    " moving links have collision shapes (" + std::to_string(cell.robot->meshes_loaded()) +
                    " meshes, tested as " + to_string(cell.robot->collision_mode()) + ")";
      if (!declared.empty()) item.detail += "; declared without geometry:" + names(declared);
    } else {
      item.ok = false;
      item.detail = "moving links with a body in the URDF but no collision geometry:" + names(bare) +
                    " (the planner would move them through the bin: give their meshes, or list them under "
                    "robot.links_without_geometry)";
    }
    items.push_back(item);
  }
  // Home and scan poses clear.
  {
    CellCheckItem item{"poses_collision_free", true, ""};
    const BinMap empty_map(cell.bin);
    const CollisionWorld world(cell.bin, cell.static_geometry, empty_map);
    RobotScratch scratch(robot, world);
    std::vector<std::pair<std::string, JointVector>> poses{{"home", cell.home}};
    for (const ScanPose& sp : cell.scan_poses) poses.push_back({"scan pose '" + sp.name + "'", sp.joints});
    if (cell.place) poses.push_back({"place '" + cell.place->name + "'", cell.place->joints});
    for (const auto& [name, q] : poses) {
      const std::string problem = grasping_internal::collision_text(robot, scratch, q);
      if (!problem.empty()) {
        item.ok = false;
        item.detail += (item.detail.empty() ? "" : "; ") + name + ": " + problem;
      }
    }
    if (item.ok) {
      item.detail = std::to_string(poses.size()) + " poses clear; " + std::to_string(robot.checked_pairs()) +
                    " body pairs checked" +
                    (cell.srdf ? ", " + std::to_string(robot.srdf_pairs()) + " disabled by " + cell.srdf->source
                               : std::string(", the others skipped after sampling"));
    }
    items.push_back(item);
  }
  return items;
}

}  // namespace binpick
