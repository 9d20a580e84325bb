// One motion of a plan that touches nothing (the transfer to the bin, the place leg with
// the part): the cheapest way first. The straight joint-space line, else a known way
// that ends at a goal (the ways kept for the cell, the way in from above a pre-grasp)
// or a way through the cell's roadmap (transfer_roadmap.h), the faster of the two when
// a kept way and the roadmap both give one, else the named OMPL planner.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "planning/motion_checker.h"
#include "planning/ompl_planning.h"
#include "planning/transfer_roadmap.h"

namespace binpick::planning_internal {

struct LegResult {
  OmplOutcome outcome = OmplOutcome::kNoPath;
  std::vector<JointVector> path;  // start ... goals[goal] (kExact only)
  int goal = -1;
  bool direct = false;            // the straight line (also when a known way was joined at its goal)
  bool via = false;               // along one of the known ways
  int way = -1;                   // which: an index into `ways`, then into more_ways()'s
  bool roadmap = false;           // through the cell's roadmap
  std::string planner_status;     // OMPL's, when it ran and failed
  double simplify_ms = 0;
};

// Known ways made only when the straight lines failed (they cost IK, not checks).
using WayMaker = std::function<std::vector<std::vector<JointVector>>()>;
// The motion time of a path (each segment its own rest-to-rest profile, as planned
// stages are timed: trajectory.h), seconds.
using LegTime = std::function<double(const std::vector<JointVector>&)>;

// start -> one of `goals` (all valid). direct_first: the straight line to each of the
// first three goals. Then the known paths that end at one of the goals (their motions
// are checked here), `ways` first and, only when none of those is joined, what
// more_ways() makes: straight from start to one of their waypoints, then on along that
// way, the shortest such path (in joint space) over the ways of that round first; the
// first whose motions are all free is shortcut, each point going straight to the
// farthest later one it reaches, then (simplify) as the planner's paths are
// (simplify_with_ompl). A motion from start found blocked is not checked again. Then
// (roadmap given) TransferRoadmap::query, its way shortcut the same way; then
// plan_with_ompl(planner, seed, simplify) within what is left of `budget`. With
// `motion_time` given, a joined way of `ways` (not one more_ways() made for this leg) does
// not end the search: the roadmap is asked too, and the faster of the two ways (each
// shortcut and simplified) is taken, the given one on a tie; otherwise a joined way is
// taken as it is.
LegResult plan_leg(MotionChecker& checker, const JointVector& start, const std::vector<JointVector>& goals,
                   const std::vector<const std::vector<JointVector>*>& ways, const std::string& planner,
                   std::uint64_t seed, bool simplify, bool direct_first, const Budget& budget,
                   const WayMaker& more_ways = nullptr, const TransferRoadmap* roadmap = nullptr,
                   const LegTime& motion_time = nullptr);

}  // namespace binpick::planning_internal
