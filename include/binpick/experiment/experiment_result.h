// What one run of the paper's four-step experiment (Ellekilde et al., Section V) produced,
// in the form the report and the JSON output read:
//  1. baseline priorities from the grasp database;
//  2. N attempts with the baseline priorities (phase kBaseline);
//  3. the Eq. (3) update;
//  4. M attempts switching at random between baseline and updated priorities
//     (phase kAb), then the comparison of Table I.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "binpick/calibration/hand_eye.h"
#include "binpick/core/pose.h"
#include "binpick/learning/attempt.h"
#include "binpick/learning/statistics.h"
#include "binpick/objects/grasp_database.h"

namespace binpick {

enum class ExperimentPhase { kBaseline, kAb };

// One logged attempt, in time order.
struct ExperimentAttempt {
  int index = 0;  // 0-based, over the whole run
  ExperimentPhase phase = ExperimentPhase::kBaseline;
  std::string priority_set;  // "baseline" or the updated set's name
  std::string grasp_id;      // empty when no grasp was feasible
  bool success = false;
  FailureReason reason = FailureReason::None;
  bool executed = false;     // false: a planning failure counted as a failed attempt
  int pick = -1;             // 0-based pick over the whole run; a pick's attempts share it
  std::string policy;        // the selection policy that chose the grasp
};

// One priority set's attempts seen the three ways a cell is judged:
//  - per attempt: every attempt, planning failures included (the paper's Eq. 1 and Table I);
//  - per pick: a pick (one scan) succeeds when its executed grasp holds the part; a pick
//    whose every grasp failed in planning, or with no feasible grasp for any part, is a
//    failed pick;
//  - per executed grasp: only the grasps the robot ran (the gripper's own success).
//  - production: the mean cycle time of a pick (the cell's `cycle` scan time, the
//    planning time, the planned motion, and the gripper and place overhead of an
//    executed pick) and picks per hour (successful picks per hour of cycles, with a
//    95% interval by the delta method; ratio_estimate()).
struct ArmSummary {
  ProportionSummary per_attempt, per_pick, per_executed;
  double attempts_per_pick = 0;
  double cycle_s = 0;
  RatioEstimate picks_per_hour;
};

// Learning in production: an online policy (e.g. thompson with the engineer's priors),
// from the first pick on and on fresh piles, against the frozen baseline (highest
// priority, baseline priorities) on common random numbers: every pick is planned with
// both and both plans are decided on the same true pile with the same outcome draws; the
// pile moves on with the online policy's result, which is what production got.
// `attempts` are the online policy's. `gap` is the online policy's per-pick success minus
// the baseline's over the paired picks so far, after every 50 (and the last); `worst_gap`
// its minimum: how much production lost against the baseline while it learned.
// `per_pick_paired` is McNemar's test over the same picks (a = baseline, b = online).
// `late_gap` is the gap over the `late_picks` picks made after the online policy's first
// third of its attempts: what it gives once it has learned from a third of a batch, to
// set beside step 4's gain.
struct OnlineEvaluation {
  std::string policy;
  int attempts = 0;
  ArmSummary frozen, online;
  ZTest z_per_attempt, z_per_pick;
  PairedTest per_pick_paired;
  std::vector<std::pair<int, double>> gap;  // (paired picks so far, online - frozen per pick)
  double worst_gap = 0, final_gap = 0;
  int late_picks = 0;
  double late_gap = 0;
};

// Step 4 once more on common random numbers: the same seeded piles, scans and outcome
// draws picked once with each priority set, pick by pick; the pile then moves on with
// one of the two results, chosen by a fair coin. McNemar's test per pick.
struct PairedEvaluation {
  PairedTest per_pick;             // a = baseline, b = updated
  ArmSummary baseline, updated;    // over the paired picks
};

// The approach planning judged on common random numbers (ExperimentOptions::
// approach_ab_picks): fresh piles picked with the baseline priorities, every pick
// planned twice, with the straight approach and retreat lines alone
// (MotionOptions::straight_lines_only) and as the run plans; both plans are decided on
// the same true pile with the same outcome draws, and the pile moves on with one of the
// two results, chosen by a fair coin. McNemar's test per pick (a = straight, b =
// searched); Eq. (4) per pick and per attempt over the same picks; each arm's failure
// reasons.
struct ApproachComparison {
  PairedTest per_pick;
  ArmSummary straight, searched;
  ZTest z_per_pick, z_per_attempt;
  std::map<std::string, int> straight_failures, searched_failures;  // by reason code
};

// Per-stage times of the simulated attempts, in milliseconds, one entry per pick.
struct StageTimes {
  std::vector<double> pile_ms, scan_ms, estimate_ms, map_ms, filter_ms, plan_ms, validate_ms, outcome_ms, total_ms;
  std::vector<double> state_checks;  // of the planner, per pick (what the check budget counts)
};

struct ExperimentResult {
  std::string cell;
  std::string object;
  std::string policy;
  std::uint64_t seed = 0;
  double n_crit = 0;
  std::string fallback;    // Eq. (3) fallback of step 3
  std::string run;         // the run id in the records (empty: none)
  int shard = 0, shards = 1;  // a shard's own result: shard K of N (shards 1: the whole run)
  bool merged = false;        // read back from the store by merge_experiment
  int picks = 0;              // every pick, with or without attempts
  GraspDatabase baseline;  // step 1
  GraspDatabase updated;   // step 3
  std::vector<ExperimentAttempt> attempts;
  // Step 4's comparison: the A/B attempts of each set.
  ProportionSummary baseline_stats, updated_stats;
  ZTest z_test;
  // The same attempts per pick and per executed grasp, with Eq. (4) for each, and the
  // per-attempt comparison with pick-clustered standard errors.
  ArmSummary baseline_arm, updated_arm;
  ZTest z_per_pick, z_per_executed;
  ClusteredZTest clustered;
  // Run only when ExperimentOptions::paired_picks > 0 (pairs == 0 otherwise).
  PairedEvaluation paired;
  // Run only when ExperimentOptions::online_policy is set (attempts == 0 otherwise).
  OnlineEvaluation online;
  // Run only when ExperimentOptions::approach_ab_picks > 0 (pairs == 0 otherwise).
  ApproachComparison approach_ab;
  LjungBox autocorrelation;
  // Step 2 (the learning batch) on its own.
  ProportionSummary learning_batch;
  std::map<std::string, int> failure_reasons;  // over all attempts, by reason code
  StageTimes timings;
  double wall_s = 0;
};

// One phase of a maintenance run (run_maintenance in experiment.h).
struct MaintenancePhase {
  std::string name;  // "before", "moved", "recalibrated"
  ProportionSummary stats;  // over its attempts (planning failures count as failures)
  std::map<std::string, int> failure_reasons;
  int picks = 0;
  double wall_s = 0;
};

// The maintenance story: success before, with the sensor moved, after recalibration.
struct MaintenanceResult {
  std::string cell;
  std::string object;
  std::string policy;
  std::uint64_t seed = 0;
  Pose file_flange_from_sensor = Pose::Identity();          // the cell's calibration file
  Pose true_flange_from_sensor = Pose::Identity();          // after the move
  Pose recalibrated_flange_from_sensor = Pose::Identity();  // solved from the routine's log
  // The file's error once the sensor moved, and the recalibrated mount's error, both
  // against the true mount: position difference and rotation angle between them.
  double moved_translation_mm = 0, moved_rotation_deg = 0;
  double error_translation_mm = 0, error_rotation_deg = 0;
  HandEyeResult calibration;
  Pose base_from_target = Pose::Identity();  // the routine's target (truth)
  std::string method = "target";  // "target" (the routine) or "scans" (production scans)
  int stations = 0, candidates = 0;
  int scans = 0, scans_used = 0;  // method "scans"
  // The drift watch (method "scans"): false alarms over the unmoved sensor's scans, and
  // the moved sensor's scan at which it flagged (-1: it did not).
  int watch_quiet_scans = 0, watch_false_alarms = 0;
  int watch_flagged_after = -1;
  std::string watch_sentence;
  std::vector<std::string> routine_outlier_ids;  // stations given a gross error
  MaintenancePhase before, moved, recalibrated;  // recalibrated.stats.trials == 0: not run
  // The moved sensor planned with its exact mount: what a perfect recalibration gives.
  MaintenancePhase exact;
  // Eq. (4) between phases (two_proportion_z_test(a, b): a small p_value says b beats a):
  ZTest drop;      // (moved, before): the moved sensor did worse than the correct file
  ZTest recovery;  // (moved, recalibrated): recalibration did better than the moved sensor
  ZTest residual;  // (before, recalibrated): see p_value_two_sided for any difference left
  ZTest gap;       // (exact, recalibrated): what the recalibration's error costs (two-sided)
  double routine_s = 0;  // the routine and the solve
  double wall_s = 0;
};

}  // namespace binpick
