// binpick as a cell's pick planner: one call per scan turns the scan and the sensor's
// pose estimates into a robot trajectory, and reports of what happened feed the learner.
//
// The pick loop of one scan (Ellekilde et al., Section II, steps S1-S3), as a production
// cell needs it: it never gives up on a bin while some part in it can be picked.
//  - the bin map and collision world from the scan (make_pick_scene); every world the
//    pick is filtered and planned in holds the cell's fixtures grown by
//    fixture_clearance(motion resolution), as do the cell's kept ways and roadmap
//    (grasp_planner.h: a motion that passes the independent check touches no fixture);
//  - the candidates: every estimate of a known object. Each is filtered once per plan
//    (Omega(p), GraspFilter) when the object ranking first needs it, and ranked by the
//    object-choice order (PickPlannerOptions::object_order, or a custom ObjectChooser
//    that sees every candidate's feasible grasps). The default is the expected value of
//    picking the part, the learner's success estimate of its best feasible grasp (for a
//    policy with estimates of its own, of the grasp it would try first) times the
//    estimate's score (the paper's future work: "use the P_alpha in choosing which
//    object to pick"). A part that cannot be lifted straight out (a neighbour or a lip
//    over it; carried_part_margin_m) has no feasible grasp. A built-in order filters lazily: a candidate is ranked once its
//    value beats every unfiltered candidate's upper bound, so the order is the same as
//    filtering all, and a scan whose first part is pickable costs one filter;
//  - per candidate, its applicable grasps tried in the order the selection policy gives
//    (highest priority first by default), each planned (GraspPlanner) until one is
//    solved or the pick's budget (wall clock, state checks, grasps) is spent, then the
//    next candidate. A grasp blocked near the part (approach, retreat, pre-grasp, place
//    leg) is planned again with the gripper's other symmetric turns about its axis
//    (GraspFilter::other_variants) within the rest of its budget: one attempt;
//  - in a cell with a place position (Cell::place), every grasp's plan goes on with the
//    part to the place (MotionOptions::place, the part's carried body), and a solved
//    one then gets the way back to the start: the path kept for the cell when it is
//    free in this pick's world (planned once per scan pose when the planner is built),
//    else one planned for the pick. The trajectory is then the whole cycle.
// Every grasp that was feasible by the filter but failed in planning is a failed
// attempt of that grasp with its reason (AttemptRecord, FailureReason); the grasp
// that was planned is the last attempt, and report() later fills in how it went. A
// grasp cut short by cancellation is not an attempt (nothing was learned about it).
//
// Thread safety: plan() is const and may be called from several threads at once (each
// call builds its own collision scratch; only the OMPL stage is serialised, see
// grasp_planner.h). report() locks an internal mutex and calls the recorder under it.
//
//   PickPlanner planner(load_cell("robots/platform1.cell.yaml"),
//                       {load_object_model("objects/t_part/object.yaml")});
//   const Scan scan = load_scan("scans/0001");
//   PickPlan p = planner.plan(scan, scan.estimates, {});
//   if (p.status == PlanStatus::kSolved) execute(p.trajectory);
//   planner.report(p, PickOutcome{true});
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "binpick/cell/cell.h"
#include "binpick/grasping/grasp_filter.h"
#include "binpick/grasping/pick_scene.h"
#include "binpick/learning/attempt.h"
#include "binpick/learning/selection_policy.h"
#include "binpick/objects/object_model.h"
#include "binpick/planning/grasp_planner.h"
#include "binpick/scene/scan.h"
#include "binpick/scene/scan_calibration.h"

namespace binpick {

// One estimate of a known object, as the object ranking sees it and as the plan reports
// what became of it.
struct PickCandidate {
  int estimate_index = -1;  // into the plan's estimates
  std::string object;
  double score = 0;         // the sensor's
  Pose base_from_object = Pose::Identity();
  std::string pose_class;   // pose_class(base_from_object)
  bool filtered = false;    // the filter ran (a lazy order may rank without filtering all)
  int feasible_grasps = 0;  // |Omega(p)|
  // The highest expected success among the feasible grasps (expected_success()), or, for
  // a policy that learned its own (relearn), its estimate of the grasp it would try
  // first; 0 when none. value: what the order ranked by (expected_success: best_success
  // * score).
  double best_success = 0;
  double value = 0;
  double filter_ms = 0;
  std::string filter_message;  // why nothing is feasible, when so
  // After planning: kSolved, the last grasp's status, kNoFeasibleGrasp, or kNoObject
  // for a candidate never tried.
  PlanStatus status = PlanStatus::kNoObject;
  int rank = -1;  // its place in the order tried (0: first), -1: not tried
  int grasps_tried = 0;
};

// The order in which candidates are tried: indices into `candidates` (every one is
// filtered; those without feasible grasps are skipped whatever their place); a
// candidate left out is not tried. An index out of range is an InputError.
using ObjectChooser = std::function<std::vector<int>(const std::vector<PickCandidate>& candidates)>;
using AttemptRecorder = std::function<void(const AttemptRecord& attempt)>;
// Receives every reported pick with its attempts (e.g. ExperienceLog::record_pick).
using PickRecorder = std::function<void(const PickRecord& pick, const std::vector<AttemptRecord>& attempts)>;

enum class ObjectOrder {
  kExpectedSuccess,  // best_success * score, ties by score, then estimate order
  kScore,            // score, ties by estimate order (the sensor's trust alone)
};
// "expected_success", "score"
const char* to_string(ObjectOrder order);
// Throws InputError("--object-order", name, ...) for an unknown name.
ObjectOrder object_order_from_string(const std::string& name);

// The success a planner expects of grasp i of `db` on a part lying in `pose_class`: the
// learner's per-class estimate where the database has one, else its Eq. (3) estimate,
// else assumed_success() (the stated prior, or the priority level mapped to a prior).
double expected_success(const GraspDatabase& db, size_t i, const std::string& pose_class,
                        const SelectionPolicyOptions& options = {});

// The part as the gripper carries it: its mesh shrunk by `margin_m` on every side
// (scaled about its box centre, at most to a fifth per axis), so that the contacts it
// rests in are not collisions (PickPlannerOptions::carried_part_margin_m). Null without
// a mesh.
std::shared_ptr<const BodySet> carried_part_body(const ObjectModel& object, double margin_m);

struct PickPlannerOptions {
  GraspFilterOptions filter;            // `reference` is set to each plan's start
  std::string policy = "highest_priority";  // selection_policy_names()
  SelectionPolicyOptions policy_options;
  double target_padding_m = 0.003;      // the target's mesh grown by this when cleared
  // The part in the gripper: every grasp's retreat lifts it straight up by
  // MotionOptions::lift_m, so once per candidate (before its filter) its mesh, shrunk by
  // carried_part_margin_m on every side (the contacts it rests in are not collisions;
  // moving into anything is), is swept up at the workspace resolution against the bin,
  // the static geometry and the map cleared of the part by carried_part_clearance_m
  // (occupied voxels that close are as likely the part itself, its estimate being off by
  // millimetres and degrees, as a neighbour). A part that would hit something is
  // unpickable (PickCandidate::status kRetreatBlockedByPart), is not filtered, and no
  // grasp's attempt.
  // margin < 0: the part is not modelled.
  double carried_part_margin_m = 0.002;
  double carried_part_clearance_m = 0.010;
  BinMapOptions map;
  ObjectOrder object_order = ObjectOrder::kExpectedSuccess;
  ObjectChooser choose_object;          // replaces object_order when set
  AttemptRecorder recorder;             // receives every attempt on report()
  // Receives every reported pick, with or without attempts (use it or `recorder` to
  // log, not both: it carries the attempts too).
  PickRecorder pick_recorder;
  RobotBodiesOptions bodies;
  // Every drift_watch_every-th scan given to plan(scan, ...) also feeds a drift watch
  // (scene/scan_calibration.h: the bin registered in it, the last `window` registered
  // scans against the cell's calibration); the verdict is PickPlan::drift, and a move
  // is a warning of the plan. 0: no watch. Costs a few milliseconds per watched scan.
  int drift_watch_every = 0;
  DriftWatchOptions drift_watch;
  // For a cell with a place position, the cell's roadmap for the moves every pick
  // repeats (MotionOptions::roadmap): built with the planner in the cell's static
  // world from a fixed seed, with this many configurations besides the scan poses,
  // the place and the kept ways' waypoints (half of the flange over and in the bin,
  // half in the joint box those span); 0: none.
  int roadmap_nodes = 1000;
};

struct PlanOptions {
  MotionOptions motion;          // motion.cancel is replaced by `cancel` below
  double budget_ms = 1000;        // the whole pick after the map: every filter and plan
  double grasp_budget_ms = 250;   // per grasp (capped by what is left of budget_ms)
  int max_grasps = 0;             // at most this many grasps planned over the pick; 0: all
  int max_candidates = 0;         // at most this many estimates tried; 0: all
  // Deterministic work budgets in state checks (MotionOptions::max_state_checks): for the
  // whole pick after the filter, and per grasp (capped by what is left of the pick's);
  // 0: none. With them a plan depends on its inputs and seed only, never on the
  // machine's load, as long as the wall-clock budgets above are not reached first:
  // experiments set those high and plan on checks; a production cell keeps its
  // wall-clock budget.
  std::size_t check_budget = 0;
  std::size_t grasp_check_budget = 0;
  // Raised by another thread (the cell's PLC, an operator): the plan stops at its next
  // check (within one collision check or one filter) with status kCancelled.
  const std::atomic<bool>* cancel = nullptr;
  // plan(scan, ...) plans in this map of the scene (an octomap from elsewhere,
  // BinMap::from_octomap) instead of the one built from the scan's cloud; the scan still
  // gives the sensor pose and the start.
  std::shared_ptr<const BinMap> map;
  // Names the scan in the pick record (a directory, a sequence number).
  std::string scan_id;
  // The configuration after the scan; empty: the cell's scan pose whose flange pose is
  // nearest the scan's base_from_flange (the first for a PickScene).
  JointVector start;
  // With a place position, the place leg may join the way kept for the cell between
  // the start and the place (MotionOptions::place_via, unless motion.place_via is
  // given); false: it is the straight line or motion.planner's alone (a reference run
  // that judges a planner).
  bool place_via_kept_way = true;
  // The transfer and the place leg may go through the cell's roadmap
  // (PickPlannerOptions::roadmap_nodes, MotionOptions::roadmap, unless motion.roadmap is
  // given); false: not (a reference run that judges a planner).
  bool use_roadmap = true;
  // Throws InputError("plan options", field, constraint): a budget that is nan, below 0
  // or beyond kMaxBudgetMs, a negative count, and motion.validate()'s.
  void validate() const;
};

// One grasp tried in planning.
struct GraspTry {
  int candidate = -1;     // into PickPlan::candidates
  int grasp_index = -1;   // into that candidate's object's grasp database
  std::string grasp_id;
  int priority = 0;
  PlanStatus status = PlanStatus::kNoPath;
  std::string message;
  bool direct = false;
  double plan_ms = 0;
  std::size_t state_checks = 0;
};

struct PickTimings {
  double map_ms = 0, filter_ms = 0, plan_ms = 0, validate_ms = 0, total_ms = 0;
};

struct PickPlan {
  PlanStatus status = PlanStatus::kNoObject;
  std::string message;
  // The candidate planned last (the solved one when solved): its estimate, object, pose.
  int estimate_index = -1;
  std::string object;
  Pose base_from_object = Pose::Identity();
  int grasp_index = -1;   // into the object's grasp database
  std::string grasp_id;
  int variant = 0;
  // Timed: transfer, approach, retreat, and in a cell with a place position the place
  // and return stages (the whole cycle back to the start).
  Trajectory trajectory;
  double motion_time_s = 0;
  double path_length_rad = 0;
  bool direct = false;        // the transfer to the pre-grasp is the straight line
  bool transfer_from_above = false;  // ... else it joined the way in from above (GraspPlan::transfer_from_above)
  bool transfer_roadmap = false;     // ... else it went through the cell's roadmap (GraspPlan::transfer_roadmap)
  bool place_direct = false;  // the lift -> place motion is the straight line
  bool place_via = false;     // ... else it joined the way kept for the cell (GraspPlan::place_via)
  bool place_up = false;      // ... else it rose straight up out of the bin first (GraspPlan::place_up)
  bool place_roadmap = false; // ... else it went through the cell's roadmap (GraspPlan::place_roadmap)
  int segments_replanned = 0;  // stretches planned again after the independent check (GraspPlan::segments_replanned)
  // The way back to the start is the one kept for the cell (checked free in this pick's
  // world) rather than planned for this pick.
  bool return_kept = false;
  PickTimings timings;
  std::size_t state_checks = 0;          // over every grasp planned
  int feasible_grasps = 0;               // of that candidate
  // Every candidate (estimate of a known object), in estimate order, with what became of it.
  std::vector<PickCandidate> candidates;
  std::vector<GraspTry> tried;           // in the order tried, over all candidates
  std::vector<AttemptRecord> attempts;   // one per tried grasp, same order
  int executed_attempt = -1;             // the solved one (last), or -1
  std::string scan_id;                   // PlanOptions::scan_id
  int estimates = 0;                     // pose estimates given
  // The scan check's warnings and every estimate skipped because it lies outside the bin.
  std::vector<std::string> warnings;
  // The drift watch's verdict on this scan (PickPlannerOptions::drift_watch_every);
  // drift.checked is false for a scan it did not check.
  DriftCheck drift;
  // The priority set the plan was made with: the planned object's, or with none planned
  // the one all the planner's objects shared (else empty).
  std::string priority_set;
};

// What happened when the planned pick was run.
struct PickOutcome {
  bool success = false;
  FailureReason reason = FailureReason::Other;  // ignored on success
  std::string notes;
};

class PickPlanner {
 public:
  // Copies the cell and the objects (unique names; every grasp's tool must be a TCP of
  // the cell, else InputError). Builds the robot's collision bodies once.
  PickPlanner(Cell cell, std::vector<ObjectModel> objects, PickPlannerOptions options = {});
  ~PickPlanner();
  PickPlanner(PickPlanner&&) noexcept;
  PickPlanner& operator=(PickPlanner&&) noexcept;

  PickPlan plan(const Scan& scan, const std::vector<ObjectPose>& estimates, const PlanOptions& options = {}) const;
  // The same with the scene already built (estimates in the scene's sensor or base frame).
  PickPlan plan(const PickScene& scene, const std::vector<ObjectPose>& estimates,
                const PlanOptions& options = {}) const;

  // Every candidate of `estimates` filtered, with its place in the object ranking
  // (PickCandidate::rank; -1: nothing feasible), without motion planning: what plan()
  // would try, in which order (`options.start` is the filter's reference). Empty for a
  // scene that is not plannable; estimates outside the bin are left out.
  std::vector<PickCandidate> rank(const PickScene& scene, const std::vector<ObjectPose>& estimates,
                                  const PlanOptions& options = {}) const;

  // The part in the gripper of a solved plan as the planner checked it: the planned
  // object's carried_part_body (PickPlannerOptions::carried_part_margin_m) held where
  // the estimate put it at the grasp (grasped_part). A cell controller checks a held
  // part with it. Its body is null for an unsolved plan or a part without a mesh.
  CarriedPart carried_part(const PickPlan& plan) const;

  // The ways the planner keeps from `start` to the cell's place for `object`, which its
  // place legs join (MotionOptions::place_via): the robot's own way there (the way back
  // run forwards), and one planned with a sphere at each TCP through the part's farthest
  // point in any of its grasps, free for the part however it is held. Each is planned
  // once, in the cell's static world, with fixed seeds; empty without a place position.
  std::vector<std::shared_ptr<const std::vector<JointVector>>> place_ways(const std::string& object,
                                                                          const JointVector& start) const;

  // The pick record of a reported plan: its status, what was tried, and the cycle time
  // from the cell's `cycle` figures (scan time, planning time, the planned motion and,
  // for an executed plan, the gripper and place overhead). A solved plan is executed.
  // Its priority set is the planned object's, or with none planned the one all the
  // planner's objects share (else empty).
  PickRecord pick_record(const PickPlan& plan, const PickOutcome& outcome) const;

  // Fills the executed attempt with `outcome`, lets the selection policy observe it and
  // passes every attempt of the plan (planning failures included) to the recorder.
  // Returns the attempts as recorded. The pick recorder gets pick_record() and them;
  // report every plan, solved or not, so that every pick is counted. A success reported
  // for a plan that was not solved is an InputError (nothing was executed), and nothing
  // is recorded.
  std::vector<AttemptRecord> report(const PickPlan& plan, const PickOutcome& outcome);

  const Cell& cell() const;
  const PickPlannerOptions& options() const;
  const RobotBodies& robot() const;
  const GraspPlanner& grasp_planner() const;
  // The object in force (valid until the next set_grasp_database).
  const ObjectModel* find_object(const std::string& name) const;

  // Puts a new grasp database (a newly published priority set) in force for the object
  // it names, from the next plan() on: a plan running meanwhile keeps the one it started
  // with, so every pick uses one set from start to end. The object's selection policy
  // starts afresh with the new priorities; reports of earlier plans still reach it, by
  // grasp id. Throws InputError, changing nothing, for an object the planner does not
  // have or a grasp whose tool is not one of the cell's.
  void set_grasp_database(const GraspDatabase& grasps);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The plan's trajectory as JSON, what `binpick plan --out` writes and a robot controller
// reads: cell, status, object, estimate_index, grasp, variant, the joint names, the
// motion time, and per waypoint its time `t` (s from the start), joint values `q` (rad,
// or m for prismatic joints, in the order of `joints`) and `stage` ("start", then the
// stage of the segment that ends there: "transfer", "approach", "retreat").
std::string trajectory_json(const Cell& cell, const PickPlan& plan);
// The same, written atomically (a reader never sees half a file). Throws InputError(path,
// "", ...) when the file cannot be written.
void write_trajectory(const std::string& path, const Cell& cell, const PickPlan& plan);

}  // namespace binpick
