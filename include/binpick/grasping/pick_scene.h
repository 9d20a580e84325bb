// One scan turned into what grasp feasibility and planning need: the scan's cloud in the
// base frame through the cell's calibration, the bin map (OctoMap) and the collision
// world (bin walls and floor, static cell geometry, the map).
//
//   PickScene scene = make_pick_scene(cell, scan);
//   if (!scene.check.plannable()) { ... scene.check.problem says why ... }
#pragma once

#include <string>
#include <vector>

#include "binpick/cell/cell.h"
#include "binpick/scene/bin_map.h"
#include "binpick/scene/collision_world.h"
#include "binpick/scene/scan.h"

namespace binpick {

// Whether a scan is fit to plan on: a cloud in millimetres, in the wrong frame or taken
// at a wrong flange pose still builds a map, one with nothing (or the wrong things) in
// the bin, and planning into it would "solve" picks of parts that are not there.
struct ScanCheck {
  std::size_t finite_points = 0;
  std::size_t in_range = 0;  // finite points in the sensor's working range (sensor z, +-10 %)
  std::size_t in_bin = 0;    // of those, the points inside the bin's box (walls and rim included)
  double median_range_m = 0; // of the finite points, along the sensor's z (set when out of range)
  // kOk when fit to plan; else why not, with the likely cause in `problem`.
  enum class Verdict {
    kOk,
    kOutOfRange,    // fewer than half the finite points lie in the working range (units?)
    kNoPointsInBin  // no point lies in the bin's volume (frame, calibration, flange pose?)
  };
  Verdict verdict = Verdict::kOk;
  std::string problem;
  std::vector<std::string> warnings;  // fit to plan, but worth a look (most points outside the bin)

  bool plannable() const { return verdict == Verdict::kOk; }
};

ScanCheck check_scan(const Cell& cell, const PointCloud& cloud, const Pose& base_from_sensor, const BinMap& map);

struct PickScene {
  Pose base_from_sensor = Pose::Identity();
  BinMap map;
  CollisionWorld world;
  double map_ms = 0;  // time to build the map and the world
  ScanCheck check;    // PickPlanner refuses to plan on a scene that is not plannable()
};

PickScene make_pick_scene(const Cell& cell, const Scan& scan, const BinMapOptions& options = {});
// The scene of the scan on a map made without its cloud (an octomap of the scene,
// BinMap::from_octomap): the check is on the map alone (nothing occupied in the bin:
// kNoPointsInBin); the scan gives the sensor pose its estimates are in.
PickScene make_pick_scene(const Cell& cell, const Scan& scan, const BinMap& map);

}  // namespace binpick
