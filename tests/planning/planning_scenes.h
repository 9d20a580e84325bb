// Planning test scenes: one T-part lying flat in platform 1's bin, optionally with
// static obstacles, as a PickScene (map from surface points, base frame = sensor frame).
#pragma once

#include <memory>
#include <vector>

#include "binpick/grasping/grasp_filter.h"
#include "binpick/grasping/pick_scene.h"
#include "grasping/scene_util.h"

namespace binpick::testing {

struct PlanningFixtureData {
  Cell cell;
  ObjectModel part;
  std::unique_ptr<RobotBodies> robot;
  PlanningFixtureData()
      : cell(load_cell(source("robots/platform1.cell.yaml"))),
        part(load_object_model(source("objects/t_part/object.yaml"))),
        robot(std::make_unique<RobotBodies>(cell)) {}
};

// The shared cell, part and robot bodies (built once per test program).
inline PlanningFixtureData& planning_data() {
  static PlanningFixtureData data;
  return data;
}

inline PickScene scene_with(const Cell& cell, const ObjectModel& part, const Pose& base_from_object,
                            const std::vector<PlacedShape>& obstacles = {}) {
  std::vector<Eigen::Vector3f> points;
  add_surface_points(*part.mesh, base_from_object, 0.003, &points);
  std::vector<PlacedShape> statics = cell.static_geometry;
  statics.insert(statics.end(), obstacles.begin(), obstacles.end());
  BinMap map = map_from_points(cell.bin, points);
  CollisionWorld world(cell.bin, statics, map);
  return PickScene{Pose::Identity(), std::move(map), std::move(world), 0.0, {}};
}

inline PlacedShape box_at(const std::string& name, const Pose& base_from_box, const Eigen::Vector3d& size) {
  return PlacedShape{name, Box{size}, base_from_box};
}

inline JointVector scan_joints() { return planning_data().cell.scan_poses.front().joints; }

}  // namespace binpick::testing
