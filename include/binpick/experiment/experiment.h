// The paper's experiment (Ellekilde et al., Section V) on the simulated cell, the paper's
// own future work ("simulate bin picking to get huge experimental sets"):
//  1. baseline priorities from the object's grasp database;
//  2. N attempts with the baseline priorities and the selection policy, logged;
//  3. the Eq. (3) update of the priorities from those N attempts;
//  4. M attempts switching at random, per pick, between baseline and updated
//     priorities, then the comparison of Table I (Eq. 4) and the autocorrelation check.
//
// Each pick: the simulated scanner renders the true pile from the scan pose, the
// pose-estimation model reports estimates, the PickPlanner (the same code a real cell
// embeds) plans a pick on the scan, and the outcome model decides o(g, x) on the true
// scene. A grasp that failed in planning is a failed attempt of that grasp. A picked part
// leaves the bin and the pile re-settles; a part whose pick failed is set aside for the
// next picks until the pile changes; when nothing is left to try, the bin is refilled.
//
// Deterministic for a given seed and worker count: every worker owns one pile seeded
// from the run's seed and its index, and attempts are merged in worker order.
//
// Sharded runs (across processes or machines, into one store): shard K of N runs the
// workers K*T .. K*T+T-1 of a run of N*T workers (T = threads) with their own seeds,
// piles and shares of the attempts, and logs every record with the run and its shard
// ("<run>/step2/shard<K>of<N>", "<run>/step4/..."). Step 3 waits until the store holds
// all of the run's step-2 attempts and learns from the store's counts, so every shard
// learns the same set; merge_experiment() then reads the run back and computes the
// whole experiment's results. Merged shards equal one process running N*T workers in
// everything but wall-clock times. A shard's records have uids derived from their run
// and place in it (derived_record_uid), so a shard re-run after a failure stores
// nothing twice.
//
// Miscalibration and maintenance (run_maintenance): the sensor reports its cloud and its
// pose estimates in its own (true) frame; the planner maps both to the base with the
// cell's calibration file, and the outcome model decides on the true pile. When the true
// mount differs from the file (ExperimentOptions::sensor_move), the map and the
// estimates land where the parts are not, and picks fail. The maintenance run shows it
// end to end: K picks with the correct file, K with the sensor moved, the simulated
// calibration routine (sim/calibration_routine.h) logs a pose log, the calibration layer
// solves it (calibration/hand_eye.h), and K picks with the new file.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "binpick/calibration/hand_eye.h"
#include "binpick/cell/cell.h"
#include "binpick/experiment/experiment_result.h"
#include "binpick/experiment/outcome_model.h"
#include "binpick/learning/estimators.h"
#include "binpick/learning/experience_log.h"
#include "binpick/objects/object_model.h"
#include "binpick/planning/pick_planner.h"
#include "binpick/sim/calibration_routine.h"
#include "binpick/sim/pile_simulator.h"
#include "binpick/sim/pose_estimator_model.h"
#include "binpick/sim/simulated_scanner.h"

namespace binpick {

struct ExperimentProgress {
  int done = 0, total = 0;
  ExperimentPhase phase = ExperimentPhase::kBaseline;
  int baseline_trials = 0, baseline_successes = 0;  // of the current phase's baseline picks
  int updated_trials = 0, updated_successes = 0;
  double elapsed_s = 0;
  std::string label;  // maintenance runs: the phase's name ("before", "moved", "recalibrated");
                      // the evaluations after step 4: theirs ("paired picks", "online thompson",
                      // "approach A/B")
  std::string other_label;  // the evaluations after step 4: the name of the updated count's set
};

// A move of the sensor on its mount, in the frame of the calibrated sensor:
//   true flange_from_sensor = calibrated flange_from_sensor * [R | t],
//   R = Rz(tilt_deg.z) Ry(tilt_deg.y) Rx(tilt_deg.x),  t = shift_mm / 1000.
struct SensorMove {
  Eigen::Vector3d shift_mm = Eigen::Vector3d::Zero();
  Eigen::Vector3d tilt_deg = Eigen::Vector3d::Zero();

  Pose pose() const;  // sensor_from_moved_sensor
  bool is_zero() const { return shift_mm.isZero(0) && tilt_deg.isZero(0); }
};
// "dx_mm,dy_mm,dz_mm,rx_deg,ry_deg,rz_deg" (six finite numbers; shifts up to 100 mm, tilts
// up to 30 degrees). Throws InputError(source, "", ...) otherwise.
SensorMove parse_sensor_move(const std::string& text, const std::string& source);

// What experiments plan with: the deterministic budgets of state checks (per pick 60,000,
// per grasp 15,000: about what the production wall-clock budgets of 1 s and 250 ms allow
// on this project's 2-core machines) and wall-clock budgets ten times the production
// ones, as a bound that a healthy run never reaches.
PlanOptions experiment_plan_options();

struct ExperimentOptions {
  std::uint64_t seed = 1;
  // Attempts of step 2 and step 4; -1: the paper's sizes for the bundled platforms
  // (1029 and 918 for platform1, 3063 and 2256 for platform2), else 1000 and 1000.
  int baseline_attempts = -1;
  int ab_attempts = -1;
  std::string policy = "highest_priority";
  double n_crit = 10;  // N_crit of Eq. (3); the paper does not state its value
  int levels = 0;      // 0: full ranking of the updated priorities; 3: the paper's levels
  Eq3Fallback fallback = Eq3Fallback::kLevel;  // what Eq. (3) shrinks rarely tried grasps towards
  bool per_class = false;  // step 3 also learns per pose class (estimators.h)
  // After step 4: this many picks on common random numbers, each with both sets
  // (ExperimentResult::paired); 0: none; -1: min(400, ab_attempts / 2). Not logged: only
  // one of each pair's two picks really happened to the pile.
  int paired_picks = 0;
  // After that: `online_attempts` attempts (-1: as many as step 2) of the named online
  // policy learning from its own picks against the frozen baseline, interleaved per pick
  // on fresh piles (ExperimentResult::online); empty: none. Not logged.
  std::string online_policy;
  int online_attempts = -1;
  // After step 4: this many picks on common random numbers that judge the approach
  // planning (ExperimentResult::approach_ab): fresh piles, the baseline priorities and
  // policy, each pick planned with the straight approach and retreat lines alone
  // (MotionOptions::straight_lines_only) and as `plan` plans; 0: none. Not logged.
  int approach_ab_picks = 0;
  // Workers, each with its own pile and random streams. With a policy that learns online
  // (selection_policy_learns_online) they pick in rounds, so a seed gives one result.
  int threads = 1;
  // The run's id in the records (AttemptRecord::run): "<run>/step2/shard<K>of<N>" and
  // "<run>/step4/...". Empty: the records carry no run (unsharded runs only). A run id
  // must name one experiment: two runs with different options under one id mix.
  std::string run;
  // Sharding (see the top of this file): this process runs shard `shard` (0-based) of
  // `shards`, into the log given to run_experiment (needed when shards > 1).
  int shard = 0, shards = 1;
  // How long step 3 of a shard waits for the other shards' step-2 attempts.
  double shard_wait_s = 3600;
  PileOptions pile;
  ScannerOptions scanner;
  PoseErrorOptions estimator;
  // The true mount differs from the cell's calibration file by this (the sensor moved in
  // maintenance); the cell keeps planning with its file. Exclusive with
  // scanner.true_flange_from_sensor.
  SensorMove sensor_move;
  OutcomeOptions outcome;
  // Planning budgets: deterministic by default (experiment_plan_options()).
  PlanOptions plan = experiment_plan_options();
  PickPlannerOptions planner;
  std::function<void(const ExperimentProgress&)> progress;
  // Throws InputError("experiment options", field, constraint).
  void validate() const;
};

// Resolves -1 attempt counts for `cell` (and -1 paired picks from them).
void apply_paper_defaults(const Cell& cell, ExperimentOptions* options);
// The paper's platform a cell is: 1 or 2 for the cells named platform1 and platform2
// and their variants (platform1_cluttered, ...), 0 for any other.
int paper_platform(const Cell& cell);

// Runs the four steps; every attempt is recorded in `log` (may be null) as it happens.
// With options.shards > 1 it runs one shard (log and run needed): the result holds that
// shard's picks only, and its comparison is left undefined where one arm had no
// attempt; the whole experiment's is merge_experiment's.
ExperimentResult run_experiment(const Cell& cell, const ObjectModel& object, const ExperimentOptions& options,
                                ExperienceLog* log);

// The whole experiment of run options.run from the records its shards (options.shards of
// them, options.threads workers each) left in `log`: steps 2 and 4 in worker order,
// step 3 learned again from the step-2 counts, and the statistics and comparison of
// run_experiment (paired and online evaluations, which are not logged, are not part of
// it, nor are the per-stage timings: the shards report their own). Throws InputError
// when the run is not complete in the store (naming the shards and steps whose
// attempts are missing), when it holds no record of the run, or when its records do
// not come from run_experiment with these shards and threads.
ExperimentResult merge_experiment(const Cell& cell, const ObjectModel& object, const ExperimentOptions& options,
                                  const ExperienceLog& log);

// The run value of step 2 or 4 of a shard: "<run>/step2/shard<K>of<N>".
std::string shard_run_value(const std::string& run, int step, int shard, int shards);

// How step 3 recalibrates: the calibration routine with a target in the emptied bin,
// or the production scans the cell takes anyway (the bin as the target).
enum class RecalibrationMethod { kTarget, kScans };
const char* to_string(RecalibrationMethod method);  // "target", "scans"
RecalibrationMethod recalibration_method_from_string(const std::string& name);  // throws InputError

struct MaintenanceOptions {
  int attempts = 300;  // K: attempts of each of the three phases
  RecalibrationMethod method = RecalibrationMethod::kTarget;
  int scans = 50;  // kScans: production scans by the moved sensor the mount is solved from
  // kScans: scans of the unmoved sensor the drift watch sees first (its false alarms are
  // counted), before the moved sensor's scans (the scan at which it flags is reported).
  int watch_scans = 20;
  // The move maintenance gave the sensor: phase "moved" and "recalibrated" run with it.
  SensorMove sensor_move;
  CalibrationRoutineOptions routine;
  // Where the routine's pose log and the new calibration file are written (the same
  // files `binpick calibrate --poses P --out C` reads and writes); empty: not written.
  std::string poses_path;
  std::string calibration_path;
  std::string date;  // provenance date of the new file; empty: the current UTC time
  // Throws InputError("maintenance options", field, constraint).
  void validate() const;
};

// The maintenance story on the simulated cell, with the experiment's pile, scanner,
// estimator, planner and outcome options (its sensor_move must be zero; the priorities
// are the grasp database's, the policy the experiment's):
//  1. "before": K attempts, true mount = the cell's calibration;
//  2. "moved": K attempts with the sensor moved by options.sensor_move, planning with the
//     cell's (now wrong) file;
//  3. the calibration routine with the moved (true) mount, solved by calibrate_hand_eye
//     with the routine's noise as the stated noise (files written when asked); or, with
//     method kScans, `scans` production scans by the moved sensor solved by
//     calibrate_from_scans, and the drift watch's verdicts (watch_scans);
//  4. "recalibrated": K attempts planning with the solved mount;
//  5. "exact": K attempts planning with the true moved mount (the reference of a perfect
//     recalibration: the same viewpoint as phase 4, so their gap is the calibration's).
// Every phase starts from the same seeded piles and random streams (common random
// numbers), so the phases differ only by the true mount and the file the planner uses;
// phase 4 with a good calibration is then close to phase 1 pick by pick. When the solver rejects the log, phase 4 is
// not run (result.calibration.status says why). Deterministic for a seed and thread count.
MaintenanceResult run_maintenance(const Cell& cell, const ObjectModel& object, const ExperimentOptions& experiment,
                                  const MaintenanceOptions& options);

}  // namespace binpick
