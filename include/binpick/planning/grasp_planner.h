// Motion planning for one feasible grasp (the step after S2 of Ellekilde et al.): from
// the robot's configuration after the scan to the pre-grasp, then straight in to the
// grasp and straight up to the lift.
//
//  1. Approach and retreat first (cheap, and they decide the goal set): for each
//     same-branch IK pair (q_pregrasp, q_grasp) of the grasp, the TCP pose is
//     interpolated pre-grasp -> grasp and grasp -> lift (lift_m straight up in the
//     base frame); at every Cartesian step the IK solution nearest the previous one is
//     taken, and a joint jump above max_joint_jump_rad (a branch switch) fails the pair.
//     Only the target object may be touched on these stages (the tool sees the
//     target-cleared map). The part's own way out (it moves straight up with the tool
//     on every grasp's retreat) is the pick planner's check, once per part.
//     When no pair's straight lines are free, the pairs get a search, one by one until
//     one passes (MotionOptions::approach_search): a nearer pre-grasp on the same axis, then
//     approaches whose last straight_approach_m stay on the axis and whose upper part is
//     tilted within the from-above cone, each traced as a Cartesian line out from the
//     grasp configuration and checked like the straight one. A blocked retreat gets the
//     same: straight up for straight_approach_m, then tilted, with the carried part
//     checked along the tilted part (MotionOptions::carried_free). Last
//     (MotionOptions::plan_approach), the motion planner takes over where the tool's
//     straight part ends: the transfer is planned to the start of the final straight
//     approach, and in a cell with a place position the place leg is planned from the
//     top of the straight lift, with the part in the gripper.
//  2. The transfer: the straight joint-space line to the nearest goal first (a direct
//     check costs microseconds and is often enough above a bin), then the way in from
//     above a pre-grasp (over it at the start's height, then straight down; joined
//     where its motions are free), then OMPL (the named geometric planner, BiTRRT by
//     default) towards every goal pre-grasp at once, then path shortcutting within the
//     remaining budget.
//  3. With a place position (MotionOptions::place): lift -> place with the part in the
//     gripper, planned like the transfer (straight line first, then OMPL); a failure
//     is kPlaceBlocked, a grasp failure like the others (the grasp decides where the
//     part hangs).
//  4. Time law (trajectory.h) and an independent dense re-check of the whole
//     trajectory; a trajectory that fails it is never returned (kInvalidTrajectory).
//
// Motion checks are defined in the workspace: a joint-space segment dq is checked at
//   n = ceil(sum_i r_i |dq_i| / resolution_m)
// equally spaced configurations, where r_i bounds the distance of every robot and tool
// point from joint i's axis (computed once per cell from the link geometry), so no point
// moves more than resolution_m between two checks (a rotation by dq moves a point at
// distance r by at most r |dq|). OMPL's default, 1% of the space's extent, lets a KR5's
// tool jump about 11 cm between checks.
//
// Fixtures are kept at a distance, not only sampled: a planning world holds the cell's
// static shapes and the bin's four walls grown by fixture_clearance(resolution_m),
// a quarter of the resolution (CollisionWorld::with_static_clearance; the pick planner
// builds its worlds so). The independent check samples at half the resolution, so every
// point of a motion it passes lies within a quarter of the resolution of a sampled
// configuration that kept that clearance: the motion itself meets no fixture (box,
// sphere, cylinder or capsule) and no bin wall, however densely it is checked again.
// Mesh fixtures, the bin's floor, the map and the robot's own links are sampled only.
//
// Determinism: OMPL 1.5 seeds every sampler and planner from one process-wide seed
// generator (ompl::RNG::setSeed). Each OMPL call here runs under one process-wide mutex
// that first re-seeds that generator with MotionOptions::seed, so a seed gives a
// bit-identical trajectory; the price is that OMPL stages of concurrent plan() calls run
// one at a time (everything else runs in parallel). A program that uses OMPL itself in
// other threads while binpick plans breaks this determinism, not correctness.
//
// Thread safety: the planner is immutable; each thread passes its own RobotScratch.
//
//   GraspPlanner planner(robot);
//   // pick_world: make_pick_world(scene.world.with_static_clearance(fixture_clearance(0.005)), ...)
//   RobotScratch scratch(robot, pick_world);
//   GraspPlan p = planner.plan(grasp, feasible, q_scan, scratch, MotionOptions{}, 200.0);
//   if (p.status == PlanStatus::kSolved) send(p.trajectory);
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "binpick/grasping/grasp_filter.h"
#include "binpick/learning/attempt.h"
#include "binpick/planning/trajectory.h"

namespace binpick {

class TransferRoadmap;  // the cell's roadmap (the pick planner builds it; opaque here)

enum class PlanStatus {
  kSolved,
  kNoPath,             // the planner gave up (or found only an approximate path)
  kTimeout,            // the budget ran out before a path was found
  kApproachBlocked,    // no IK pair has a collision-free, continuous straight approach
  kRetreatBlocked,     // approaches exist, but none with a free straight retreat
  kRetreatBlockedByPart,  // pick level: the part itself cannot be lifted out (PickPlanner)
  kPlaceBlocked,       // no motion from the lift to the place position with the part was found
  kStartInCollision,   // the configuration after the scan collides
  kGoalInCollision,    // every pre-grasp with a good approach collides
  kInvalidTrajectory,  // the independent check rejected the result (a bug)
  kNoFeasibleGrasp,    // pick level: the filter found no grasp for any estimate
  kNoObject,           // pick level: no pose estimate of a known object
  kScanOutOfRange,     // pick level: the cloud mostly lies outside the sensor's working range (units?)
  kNoPointsInBin,      // pick level: no point of the cloud lies in the bin (frame, flange pose?)
  kCancelled,          // the caller's cancellation flag was raised
};
// "solved", "no_path", "timeout", "approach_blocked", ...
const char* to_string(PlanStatus status);
// The attempt record's reason for a grasp that failed in planning with `status`.
FailureReason failure_reason(PlanStatus status);

// The longest wall-clock budget a plan takes (about 11.6 days); a longer one, or nan, is
// refused with InputError. GraspPlanner counts a budget below 0 as spent (what is left
// of a pick's); PlanOptions::validate refuses one.
inline constexpr double kMaxBudgetMs = 1e9;

// How far a planning world's static shapes are grown for motions checked at
// resolution_m (see above): a quarter of it.
inline constexpr double fixture_clearance(double resolution_m) { return resolution_m / 4; }

struct MotionOptions {
  std::string planner = "BiTRRT";  // one of planner_names()
  std::uint64_t seed = 1;
  double resolution_m = 0.005;      // max motion of any robot point between checks
  double lift_m = 0.10;             // retreat distance, straight up
  double cartesian_step_m = 0.005;  // TCP translation per Cartesian step
  double cartesian_step_rad = 0.05; // TCP rotation per Cartesian step
  double max_joint_jump_rad = 0.25; // per Cartesian step; more is a branch switch
  // A step whose nearest IK solution jumps more is halved, up to this many times (near
  // the wrist singularity joints 4 and 6 turn fast for a small TCP motion); 0: never,
  // every such step fails the line.
  int max_step_halvings = 5;
  bool direct_first = true;         // try the straight joint-space line first
  // The moves an integrator teaches, tried before the planner and joined where their
  // motions are free, shortcut like a planned path. When the straight transfer is
  // blocked, the way in from above: the pre-grasp's TCP raised straight up to the
  // height of the start's TCP (over the goal, then down). When the place leg's
  // straight line and kept ways are blocked, the way up out of the bin: the lift's TCP
  // raised straight up to that height, then straight to the place or on to a kept way.
  bool ways_from_above = true;
  // When no pair's straight approach and lift are free, search other approaches, pair
  // by pair until one is found: the pre-grasp at half the standoff, then the
  // approach tilted by each of approach_tilts_deg towards approach_azimuths directions
  // about the grasp's axis, above the tool's straight final part
  // (TcpInfo::straight_approach_m), never beyond approach_cone_deg from straight down.
  bool approach_search = true;
  double approach_cone_deg = 45.0;  // the filter's from-above cone (PickPlanner sets it)
  std::vector<double> approach_tilts_deg{15.0, 30.0};
  int approach_azimuths = 8;
  // When the search finds no Cartesian way either: the pre-grasp moves to the start of
  // the final straight part (straight_approach_m from the grasp, on its axis, touching
  // nothing), and the transfer (straight line, then OMPL) finds its way there through
  // the bin map. A blocked lift, in a cell with a place position: the retreat ends at
  // the top of its straight part and the place leg, planned with the part, starts
  // there. Only with approach_search.
  bool plan_approach = true;
  // The same for a blocked retreat: straight up by the tool's straight_approach_m, then
  // tilted from vertical by approach_tilts_deg (within the cone) up to the height of
  // the straight lift. With the part in the gripper: `carried_free(from, to)` says
  // whether the part, moved from where it lies by `from` to `to` (base-frame
  // translations; a retreat keeps the tool's orientation) in a straight line, hits
  // nothing; PickPlanner sets it. Not set: the part is not checked on a tilted retreat.
  std::function<bool(const Eigen::Vector3d& from, const Eigen::Vector3d& to)> carried_free;
  // The cell's place position (Cell::place): when set, the plan goes on from the lift
  // to it (TrajectoryStage::kPlace), planned like the transfer, with `carried` in the
  // gripper: the part's collision body, which lies at base_from_part when grasped (the
  // pick planner sets both). The tool may then touch the target's place in the map, and
  // the part meets the world (RobotScratch::carry). No body: the robot alone is checked.
  std::optional<JointVector> place;
  std::shared_ptr<const BodySet> carried;
  Pose base_from_part = Pose::Identity();
  // Known ways that end at `place` (the pick planner passes the ways it keeps between
  // the start and the place: the robot's own, and one wide enough for any hold of the
  // carried part; none: empty). When the straight line from the lift to the place is
  // blocked, the lift joins one before the planner is asked: straight to one of its
  // waypoints, then along it, the shortest such path over all ways first, every motion
  // checked in this pick's world with the part; the first free one is shortcut where
  // straight lines are free.
  std::vector<std::shared_ptr<const std::vector<JointVector>>> place_via;
  // The cell's roadmap (the pick planner passes the one it builds for a cell with a
  // place position): when the straight lines and the known ways are blocked, a transfer
  // or place leg takes the shortest way through it whose motions are free in this
  // pick's world (checked lazily), shortcut like a planned path, before the planner is
  // asked with what is left of the budget. None: the planner.
  std::shared_ptr<const TransferRoadmap> roadmap;
  bool simplify = true;             // shortcut the planned path within the budget
  // A deterministic budget: at most this many state checks for the grasp (approach,
  // retreat, transfer, shortcutting); 0: none. The wall-clock budget of plan() bounds
  // the time as well; a plan stopped by the check budget is the same on any machine.
  std::size_t max_state_checks = 0;
  // Raised by another thread (a PLC stop, an operator): planning stops at the next
  // check and returns kCancelled. Not owned; nullptr: none.
  const std::atomic<bool>* cancel = nullptr;
  // Test hook: applied to the finished trajectory just before the independent check.
  std::function<void(Trajectory*)> tamper;
  // Throws InputError("motion options", field, constraint).
  void validate() const;
  // These options planning a grasp's approach and retreat on the straight lines alone:
  // the fixed pre-grasp and lift, no step halved near the wrist singularity, nothing
  // searched (approach_search and max_step_halvings off); the rest as it is.
  MotionOptions straight_lines_only() const;
};

struct GraspPlanTimings {
  double approach_ms = 0;  // approach and retreat, all pairs tried
  double plan_ms = 0;      // direct check and OMPL
  double simplify_ms = 0;
  double validate_ms = 0;  // independent check
  double total_ms = 0;
  // Adds another pass's stage times (not total_ms: that is the caller's own clock).
  void add_stages(const GraspPlanTimings& o) {
    approach_ms += o.approach_ms;
    plan_ms += o.plan_ms;
    simplify_ms += o.simplify_ms;
    validate_ms += o.validate_ms;
  }
};

struct GraspPlan {
  PlanStatus status = PlanStatus::kNoPath;
  std::string message;
  Trajectory trajectory;   // start -> pre-grasp -> grasp -> lift, timed; empty unless solved
  bool direct = false;     // the transfer is the straight joint-space line
  bool transfer_from_above = false;  // the transfer joined the way in from above (MotionOptions::ways_from_above)
  bool transfer_roadmap = false;     // ... else it went through the cell's roadmap (MotionOptions::roadmap)
  int pair_index = -1;     // the FeasibleGrasp::pairs entry used
  // The approach used: 0 / the grasp's pregrasp_distance for the straight one; else the
  // tilt of its upper part from the grasp's axis and the pre-grasp's distance.
  double approach_tilt_deg = 0;
  double approach_standoff_m = 0;
  double retreat_tilt_deg = 0;  // 0: straight up
  // MotionOptions::plan_approach used: the pre-grasp is the start of the final straight
  // part, reached by the planned transfer; the retreat is the straight part only, and
  // the place leg is planned from its top.
  bool approach_planned = false;
  bool retreat_planned = false;
  bool place_direct = false;    // with MotionOptions::place: the lift -> place motion is the straight line
  bool place_via = false;       // the place leg ran along one of MotionOptions::place_via
  // ... else it rose straight up out of the bin first (MotionOptions::ways_from_above)
  bool place_up = false;
  bool place_roadmap = false;   // ... else it went through the cell's roadmap (MotionOptions::roadmap)
  std::size_t state_checks = 0;  // state checks spent (what MotionOptions::max_state_checks counts)
  // Transfer or place stretches the independent check refused (a graze between two of
  // the planner's checks) that were planned again where they were refused, at half the
  // resolution, the rest of the plan kept.
  int segments_replanned = 0;
  // The resolution it was planned at: MotionOptions::resolution_m, or half of it when
  // the independent check refused the first plan (a graze between two of the planner's
  // checks) and it was planned again (GraspPlanner::plan).
  double resolution_m = 0;
  GraspPlanTimings timings;
};

// The independent check's verdict.
struct TrajectoryCheck {
  bool ok = true;
  std::string problem;   // empty when ok
  int segment = -1;      // the first bad segment
  size_t configurations = 0;  // configurations checked (kMapOnly: or cleared by their segment's bound)
};

class GraspPlanner {
 public:
  explicit GraspPlanner(const RobotBodies& robot);
  ~GraspPlanner();
  GraspPlanner(GraspPlanner&&) noexcept;
  GraspPlanner& operator=(GraspPlanner&&) noexcept;

  // Plans `feasible` (a filter result for `grasp`) from `start` within budget_ms.
  // `scratch` must be built on the pick world (make_pick_world). Expected failures are
  // statuses; throws InputError only for bad options (an unknown planner name, a
  // budget_ms that is nan or beyond kMaxBudgetMs). A plan
  // the independent check refuses is made once more at half the resolution, within
  // what is left of both budgets (the wall clock's and max_state_checks); refused
  // again, it is kInvalidTrajectory.
  GraspPlan plan(const Grasp& grasp, const FeasibleGrasp& feasible, const JointVector& start, RobotScratch& scratch,
                 const MotionOptions& options, double budget_ms) const;

  // A motion from `start` to `goal` that touches nothing in the scratch's world (a
  // calibration tour, a move home): the straight joint-space line when it is free, else
  // the named OMPL planner and shortcutting within budget_ms; timed, and independently
  // checked as plan()'s are. The trajectory is one transfer stage. Failures are plan()'s
  // statuses (start or goal in collision, no path, timeout, cancelled).
  // With `held` (its body not null) the part is in the gripper all the way: it is
  // checked with the robot, the tool may touch the target's place in the map, and the
  // trajectory is one place stage.
  GraspPlan plan_motion(const JointVector& start, const JointVector& goal, RobotScratch& scratch,
                        const MotionOptions& options, double budget_ms, const CarriedPart* held = nullptr) const;

  // The independent dense check of a trajectory that starts at `start`: finite values
  // within joint limits, a first waypoint equal to start, timing that respects the
  // cell's velocity limits, and every segment collision-free (transfer: nothing may be
  // touched; from the approach on: the tool may touch the target; place: `carried`,
  // when given, is checked in the gripper as well) at configurations no further apart
  // than resolution_m / 2 for any body, with per-body bounds computed separately from
  // the planner's. The scratch's own carried part is restored afterwards.
  // CheckScope::kMapOnly checks the collisions with the bin map alone
  // (RobotScratch::map_collision), for a trajectory that passed this check at the same
  // resolution in a world that differs only in its map (a way kept in the cell's static
  // world): the other checks are made in full, and a run of a segment's configurations
  // none of whose bodies can reach the map within its sweep bound
  // (RobotScratch::map_out_of_reach) is not sampled.
  enum class CheckScope { kEverything, kMapOnly };
  TrajectoryCheck check(const Trajectory& trajectory, const JointVector& start, RobotScratch& scratch,
                        double resolution_m, const CarriedPart* carried = nullptr,
                        CheckScope scope = CheckScope::kEverything) const;

  // The planner's bound on how far any robot point moves along the segment a -> b.
  double sweep_bound(const JointVector& a, const JointVector& b) const;
  // r_i per joint (metres; 1 for prismatic joints).
  const std::vector<double>& joint_radii() const;
  const RobotBodies& robot() const;

 private:
  // The time law and the independent check of out->trajectory: its verdict, the
  // problem prefixed "independent check: ".
  TrajectoryCheck time_and_check(const JointVector& start, RobotScratch& scratch, const MotionOptions& options,
                                 GraspPlan* out, const CarriedPart* carried = nullptr) const;
  // One pass of plan() and plan_motion() at options.resolution_m.
  GraspPlan plan_pass(const Grasp& grasp, const FeasibleGrasp& feasible, const JointVector& start,
                      RobotScratch& scratch, const MotionOptions& options, double budget_ms) const;
  GraspPlan motion_pass(const JointVector& start, const JointVector& goal, RobotScratch& scratch,
                        const MotionOptions& options, double budget_ms, const CarriedPart* held) const;

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The OMPL geometric planners MotionOptions::planner accepts.
std::vector<std::string> planner_names();

}  // namespace binpick
