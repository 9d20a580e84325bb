// Step S2 of Ellekilde et al.: for one estimated object pose p, the grasps of the
// object's database that the robot can really do, in priority order.
//
// For every grasp g (cheap tests first, expensive last):
//  1. From above, Omega(p) (Section II): the tool's approach direction in the base frame,
//     R(p * g) * approach_in_tcp, lies within `cone_deg` of straight down.
//  2. IK: the flange targets of the grasp and of the pre-grasp (pregrasp_distance back
//     along the approach) have IK solutions within limits, paired on the same branch
//     (no joint moves more than max_branch_jump_rad between them).
//  3. Gripper clearance: the tool alone collides with nothing at the pre-grasp, and with
//     nothing but its own target (the target-cleared map) at the grasp.
//  4. Arm clearance: the whole arm and tool are collision-free (world and self) at the
//     paired pre-grasp and grasp configurations.
// Steps 2-4 run per symmetric variant of the grasp (a parallel gripper flipped 180
// degrees about the approach, a suction cup turned about its axis; TcpInfo::variants)
// until one passes; MoveIt users needed exactly this near workspace edges.
// A rejected grasp keeps the reason of its best variant (the one that got furthest).
//
// The filter is immutable and thread-safe; per-thread state is the RobotScratch.
//
//   GraspFilter filter(robot, options);
//   CollisionWorld world = make_pick_world(base_world, object, base_from_object, 0.003);
//   RobotScratch scratch(robot, world);
//   GraspFilterResult r = filter.filter(object, base_from_object, scratch);
#pragma once

#include <array>
#include <string>
#include <vector>

#include "binpick/grasping/robot_bodies.h"
#include "binpick/objects/object_model.h"

namespace binpick {

enum class GraspRejection {
  kNone,
  kNotFromAbove,
  kNoIk,             // no IK solution within limits at the grasp or the pre-grasp
  kBranchSwitch,     // IK at both, but never on the same branch
  kToolCollision,    // the tool alone collides at the grasp (with anything but the target)
  kPregraspToolCollision,
  kArmCollision,     // every same-branch pair has the arm in collision
};
constexpr int kGraspRejectionCount = 7;
const char* to_string(GraspRejection r);

struct GraspFilterOptions {
  double cone_deg = 45.0;
  double max_branch_jump_rad = 0.7;
  bool try_variants = true;
  // Same-branch pairs are tried nearest to this configuration first (the robot's
  // configuration after the scan); empty: in IK order.
  JointVector reference;
  // Validates ranges; throws InputError("grasp filter options", field, constraint).
  void validate() const;
};

struct FeasibleGrasp {
  int grasp_index = -1;  // into the database's grasps
  int variant = 0;       // rotation step about the approach axis
  double variant_angle_rad = 0;
  double approach_angle_deg = 0;  // from straight down
  Pose base_from_tcp = Pose::Identity();           // at the grasp
  Pose base_from_pregrasp_tcp = Pose::Identity();  // at the pre-grasp
  JointVector q_pregrasp, q_grasp;                 // a checked collision-free pair
  // Every same-branch (pre-grasp, grasp) pair, nearest the reference first; the first
  // pair is q_pregrasp, q_grasp. The others are not collision-checked yet: the
  // planner's goal set.
  std::vector<std::pair<JointVector, JointVector>> pairs;
};

struct RejectedGrasp {
  int grasp_index = -1;
  GraspRejection reason = GraspRejection::kNone;
};

enum class GraspFilterStatus {
  kOk,            // at least one feasible grasp
  kNoneFeasible,  // every grasp rejected (see the reasons)
  kInvalidPose,   // the pose estimate is not finite, or lies outside the bin
};
const char* to_string(GraspFilterStatus s);

struct GraspFilterTimings {
  double from_above_us = 0, ik_us = 0, tool_us = 0, arm_us = 0, total_us = 0;
};

struct GraspFilterResult {
  GraspFilterStatus status = GraspFilterStatus::kNoneFeasible;
  std::string message;
  std::vector<FeasibleGrasp> feasible;  // priority order (then database order)
  std::vector<RejectedGrasp> rejected;
  std::array<int, kGraspRejectionCount> reason_counts{};
  GraspFilterTimings timings;
};

class GraspFilter {
 public:
  GraspFilter(const RobotBodies& robot, GraspFilterOptions options = {});

  GraspFilterResult filter(const ObjectModel& object, const Pose& base_from_object, RobotScratch& scratch) const;

  // The other symmetric variants of a feasible grasp that pass steps 2-4, in variant
  // order from the one after found.variant: the turns a planner tries when the found
  // variant's motions are blocked. Empty with try_variants off or a one-variant tool.
  std::vector<FeasibleGrasp> other_variants(const ObjectModel& object, const Pose& base_from_object,
                                            const FeasibleGrasp& found, RobotScratch& scratch) const;

  const GraspFilterOptions& options() const { return options_; }
  const RobotBodies& robot() const { return *robot_; }

 private:
  const RobotBodies* robot_;
  GraspFilterOptions options_;
};

// Why a pose estimate cannot be filtered (GraspFilterStatus::kInvalidPose), empty when
// it can: it must be finite and its origin inside the bin, with a part's size of margin.
std::string pose_problem(const BinGeometry& bin, const Pose& base_from_object);

// The collision world of one pick: `world` whose tool-touching queries see the map
// without the target object (its mesh at base_from_object grown by `padding`).
CollisionWorld make_pick_world(const CollisionWorld& world, const ObjectModel& object, const Pose& base_from_object,
                               double padding);

// Grasp pose helpers shared with the planner and the simulator.
Eigen::Vector3d approach_in_base(const Pose& base_from_tcp, const Grasp& grasp);
// Step 1: whether the grasp's approach at base_from_tcp lies within cone_deg of straight down.
bool from_above(const Pose& base_from_tcp, const Grasp& grasp, double cone_deg);
Pose pregrasp_pose(const Pose& base_from_tcp, const Grasp& grasp);
Pose variant_pose(const Pose& base_from_tcp, const Grasp& grasp, double angle_rad);

}  // namespace binpick
