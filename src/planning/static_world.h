// The cell's static world as every plan sees it.
#pragma once

#include "binpick/cell/cell.h"
#include "binpick/planning/grasp_planner.h"
#include "binpick/scene/collision_world.h"

namespace binpick::planning_internal {

// The bin and the cell's static geometry with an empty map, the fixtures grown by
// fixture_clearance at the default resolution: where the kept ways, the roadmap and the
// calibration tour are planned.
inline CollisionWorld cell_static_world(const Cell& cell) {
  return CollisionWorld(cell.bin, cell.static_geometry, BinMap(cell.bin))
      .with_static_clearance(fixture_clearance(MotionOptions{}.resolution_m));
}

}  // namespace binpick::planning_internal
