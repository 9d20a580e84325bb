// The cell's roadmap for the moves that repeat every pick (the scan pose to the bin, the
// bin to the place): a graph of configurations and motions free in the cell's static
// world (the bin and the fixtures, an empty map), built once per cell, that each pick
// searches in its own world, checking only the motions of the way it is about to take
// and searching again where one is blocked (lazy checking, as Bohlin and Kavraki's
// Lazy PRM, ICRA 2000), with nodes drawn about an end the pick's world cuts off from the
// roadmap (their node enhancement: the map, a fixture of the pick's own, a held part).
// The map and a held part change every pick; the roadmap's own verdicts never stand in
// for a pick's check, so it stays valid whatever the map.
//
// Its nodes are the cell's known configurations (`anchors`: the scan poses, the place,
// the kept ways' waypoints), configurations of the flange over and in the bin oriented
// as at the first anchor turned about the vertical and tilted, and configurations drawn
// uniformly in the joint box those span (widened); each joins its nearest neighbours by
// the sweep distance (sum_i r_i |dq_i|, the workspace bound of sweep_bounds.h). Built
// from a fixed seed, so the same cell gives the same roadmap whichever thread builds it.
// Immutable once built: one roadmap serves every planning thread.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "binpick/cell/cell.h"
#include "planning/motion_checker.h"

namespace binpick {

struct TransferRoadmapOptions {
  int ik_nodes = 500;        // configurations of the flange over and in the bin
  int uniform_nodes = 500;   // configurations drawn in the joint box
  int neighbours = 10;       // each node's motions to its nearest (checked in the static world)
  int attach = 60;           // a query's start and goals join this many nearest nodes
                             // (the anchors join as many at the build, checked there)
  // The motions between nodes are checked in the static world at this coarser
  // resolution when the roadmap is built: that only drops the ones a fixture blocks
  // (a blocked sample is blocked at any resolution); a query checks each motion it
  // takes in its own world at the planner's resolution, whatever the build said.
  double build_resolution_m = 0.02;
  double joint_margin_rad = 0.3;
  double tilt_deg = 30;      // the flange turned from the first anchor's orientation by up to this
  // A query with no way left, start or its goals cut off from the roadmap (the map, a
  // held part, a fixture of the pick's own), draws this many nodes about that end, in up
  // to this many rounds, each joint moved so that the sweep is about enhance_sweep_m
  // (twice that in the second round); each joins that end and its enhance_joins nearest
  // nodes (0 nodes or rounds: none).
  int enhance_nodes = 16;
  int enhance_rounds = 2;
  int enhance_joins = 10;
  double enhance_sweep_m = 0.1;
  std::uint64_t seed = 1;
};

class TransferRoadmap {
 public:
  // `checker` checks in the cell's static world (the robot alone); `anchors` are valid
  // there or are left out.
  // joint_radius: the robot's per-joint sweep bound (SweepBounds::joint_radius).
  TransferRoadmap(planning_internal::MotionChecker& checker, const Cell& cell, const std::vector<double>& joint_radius,
                  const std::vector<JointVector>& anchors, const TransferRoadmapOptions& options = {});

  size_t nodes() const { return q_.size(); }
  size_t edges() const { return edges_; }

  struct Query {
    std::vector<JointVector> path;  // start ... goals[goal], every motion free in the query's world; empty: none
    int goal = -1;
    int searches = 0;        // graph searches (one more after each blocked motion)
    int motions_checked = 0;
  };
  // A way start -> one of `goals` (start valid in `checker`'s world, the pick's): start
  // and each goal join their nearest nodes (one that is a node, such as an anchor, joins
  // by that node's edges); the shortest way through the graph whose motions are not
  // known blocked is checked, the query's own motions first (those at the goal's end,
  // then from start), and searched again without the first blocked motion, until one
  // is free or `budget` is spent. With no way left, start (when it reaches less than
  // half of the roadmap) or else each goal is cut off: nodes drawn about it join it and
  // the search goes on (options' enhance_*), then none. Thread-safe (const); seeded, so
  // the same query in the same world gives the same way.
  Query query(planning_internal::MotionChecker& checker, const JointVector& start, const std::vector<JointVector>& goals,
              const planning_internal::Budget& budget) const;

 private:
  double distance(const JointVector& a, const JointVector& b) const;
  std::vector<int> nearest(const JointVector& q, int k) const;

  std::vector<JointVector> q_;
  std::vector<std::vector<std::pair<int, double>>> adjacent_;  // [node]: (neighbour, sweep distance)
  std::vector<double> radius_;                                  // per joint (sweep_bounds.h)
  int attach_ = 10;
  size_t edges_ = 0;
  int enhance_nodes_ = 16, enhance_rounds_ = 2, enhance_joins_ = 10;
  double enhance_sweep_m_ = 0.1;
  std::uint64_t enhance_seed_ = 1;
};

}  // namespace binpick
