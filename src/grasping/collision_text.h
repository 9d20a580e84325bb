// What a robot meets at a configuration, for messages: the cell check's poses and the
// independent check's refusals say it the same way.
#pragma once

#include <string>
#include <utility>

#include "binpick/grasping/robot_bodies.h"

namespace binpick::grasping_internal {

// "<body> touches <obstacle>" for the first body of the robot (or of the part the
// scratch carries) that meets the world at q, else "<body> touches <body>" for the first
// pair of its own bodies that meet; "" when nothing does.
inline std::string collision_text(const RobotBodies& robot, RobotScratch& scratch, const JointVector& q,
                                  bool touch_target = false) {
  const BodySet& bodies = robot.bodies();
  const auto name = [&bodies](size_t b) { return b < bodies.size() ? bodies.body(b).name : std::string("the carried part"); };
  CollisionReport report;
  if (scratch.in_collision(q, touch_target, &report) && !report.contacts.empty()) {
    const Contact& c = report.contacts.front();
    return name(c.body) + " touches " + c.obstacle_name;
  }
  std::pair<size_t, size_t> pair;
  if (scratch.self_collision(q, &pair)) return name(pair.first) + " touches " + name(pair.second);
  return "";
}

}  // namespace binpick::grasping_internal
