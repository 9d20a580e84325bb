// The execution outcome o(g, x) of the simulated cell (Ellekilde et al., Section IV-A),
// decided on the TRUE scene x, never scripted per grasp. The planner only ever saw the
// scan and the pose estimate; here the planned motion meets the real pile:
//  1. the motion collides with something the map did not show (a neighbour, or the
//     target itself before the final approach) -> collision_during_execution;
//  2. the grasp is geometrically invalid at the TRUE object pose:
//     parallel gripper: a jaw lands on the part (jaw_on_part), or the closing region
//     between the jaws holds no material, or less than the closed gap (object_missed),
//     or too little of the jaw width meets material (object_slipped);
//     suction cup: the cup's rim does not lie on one flat patch (some rim point misses
//     the part or the rim's depths spread beyond the bellows' tolerance, or the patch is
//     tilted beyond the cup's limit) -> no_seal;
//  2b. the part in the gripper, at its true pose, hits another part (not one resting on
//     it: step 3) or the bin on the retreat -> collision_during_execution;
//  3. a neighbour lying on the part drags or blocks the lift: each neighbour resting on
//     it fails the pick with `drag_probability` -> interference;
//  4. the hold: each grasp's failure probability from the physics of the grip (friction
//     torque of the jaws against the part's gravity torque, or the cup's holding force
//     against weight and peel moment, under the retreat's acceleration), with a modest
//     seeded per-grasp factor for what the physics misses (grasp_hold.h)
//     -> object_slipped.
// The hidden truth depends on the grasp, the part, the gripper and the seed only, never
// on a priority set: a model built from any priority set of the same grasps is the same
// model, and one model judges every arm of an experiment.
// Planning failures never reach this model: the planner already counted them as failed
// attempts of their grasps.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <unordered_map>
#include <vector>

#include "binpick/cell/cell.h"
#include "binpick/experiment/grasp_hold.h"
#include "binpick/grasping/robot_bodies.h"
#include "binpick/learning/attempt.h"
#include "binpick/objects/object_model.h"
#include "binpick/planning/trajectory.h"
#include "binpick/sim/pile_simulator.h"

namespace binpick {

struct OutcomeOptions {
  double drag_probability = 0.35;
  // The hold physics of step 4 (its seed is replaced by `seed` below).
  HoldOptions hold;
  // Parallel gripper: the jaws must meet material over at least this fraction of their
  // width.
  double min_jaw_contact = 0.3;
  // Suction cup: rim depth spread the bellows absorb, and the largest patch tilt.
  double seal_depth_tolerance = 0.003;
  double seal_max_tilt_deg = 25.0;
  int rim_samples = 16;
  // Motion check: joint step between checked configurations (rad). Every such
  // configuration is checked, coarse to fine: a run of them is cleared at once when
  // the robot's shapes at its middle, grown by how far they move within the run, touch
  // no part; otherwise the run is halved (the same verdict and first hit as checking
  // each in turn, at a fraction of the queries).
  double motion_step_rad = 0.03;
  // The part in the gripper on the retreat is checked against the other parts and the
  // bin with its boxes shrunk by this (the contacts it rests in are not hits); < 0: not
  // checked.
  double carried_part_margin_m = 0.002;
  std::uint64_t seed = 1;  // of the hidden per-grasp hold factors
};

struct OutcomeDecision {
  bool success = false;
  FailureReason reason = FailureReason::None;
  std::string detail;
};

class OutcomeModel {
 public:
  // `robot` gives the arm's and tool's shapes; all references must outlive the model.
  OutcomeModel(const Cell& cell, const RobotBodies& robot, const ObjectModel& object, OutcomeOptions options = {});

  // The hidden hold of a grasp, by id (nullptr for an id the model does not know);
  // stable for a seed, and the same under every priority set.
  const GraspHold* hold(const std::string& grasp_id) const;
  // Its failure probability once the grasp closed on the part (1 for an unknown id).
  double slip_probability(const Grasp& grasp) const;
  // Every grasp's hold, in the database order of the object the model was built with.
  const std::vector<GraspHold>& holds() const { return holds_; }

  // Decides the pick of `target_part` with `grasp` run along `trajectory` (transfer,
  // approach, retreat; the grasp configuration ends the approach).
  OutcomeDecision decide(const Trajectory& trajectory, const Grasp& grasp, const PileSimulator& pile, int target_part,
                         std::mt19937_64& rng) const;

  // Step 2 alone, for a TCP pose at the grasp (public for tests).
  OutcomeDecision check_grasp_geometry(const Pose& base_from_tcp, const TcpInfo& tcp, const SimPart& target) const;

 private:
  const Cell* cell_;
  const RobotBodies* robot_;
  const ObjectModel* object_;
  OutcomeOptions options_;
  std::vector<GraspHold> holds_;
  std::unordered_map<std::string, size_t> hold_index_;
};

}  // namespace binpick
