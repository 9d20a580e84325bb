// A small run of the four-step experiment, in the test suite within seconds.
#include "binpick/experiment/experiment.h"

#include <gtest/gtest.h>

#include <filesystem>

#include <cmath>
#include <map>
#include <tuple>
#include <vector>

#include "binpick/calibration/calibration_file.h"
#include "binpick/calibration/pose_log.h"
#include "binpick/core/error.h"

#include "grasping/scene_util.h"
#include "support/scratch.h"

namespace binpick {
namespace {

using testing::source;

ExperimentOptions small(std::uint64_t seed) {
  ExperimentOptions o;
  o.seed = seed;
  o.baseline_attempts = 25;
  o.ab_attempts = 25;
  o.scanner.downsample = 4;
  o.planner.bodies.self_collision_samples = 200;
  return o;
}

TEST(Experiment, SmallRunFollowsTheProtocolAndIsReproducible) {
  const Cell cell = load_cell(source("robots/platform1.cell.yaml"));
  const ObjectModel part = load_object_model(source("objects/t_part/object.yaml"));
  const auto log_path = testing::scratch_dir() / "experiment.sqlite";
  ExperienceLog log = ExperienceLog::open(log_path.string(), ExperienceLog::Mode::Create);
  const ExperimentResult a = run_experiment(cell, part, small(3), &log);

  // Step 2 logged exactly the asked-for attempts, all with the baseline set.
  int baseline_phase = 0, ab_phase = 0;
  for (const ExperimentAttempt& x : a.attempts) {
    if (x.phase == ExperimentPhase::kBaseline) {
      ++baseline_phase;
      EXPECT_EQ(x.priority_set, "baseline");
    } else {
      ++ab_phase;
    }
    EXPECT_EQ(x.success, x.reason == FailureReason::None);
    if (!x.executed) {
      EXPECT_FALSE(x.success);
    }
  }
  EXPECT_EQ(baseline_phase, 25);
  EXPECT_EQ(ab_phase, 25);
  // Step 3 produced a re-ranked set with provenance.
  EXPECT_EQ(a.updated.priority_set, "updated-1");
  ASSERT_TRUE(a.updated.provenance.has_value());
  EXPECT_EQ(a.updated.provenance->attempts, baseline_phase);
  // Step 4 switched between both sets and the statistics count them.
  EXPECT_GT(a.baseline_stats.trials, 0);
  EXPECT_GT(a.updated_stats.trials, 0);
  EXPECT_EQ(a.baseline_stats.trials + a.updated_stats.trials, ab_phase);
  int failures = 0;
  for (const auto& [reason, n] : a.failure_reasons) failures += n;
  int failed = 0;
  for (const auto& x : a.attempts) failed += x.success ? 0 : 1;
  EXPECT_EQ(failures, failed);
  // Every attempt is in the experience log.
  EXPECT_EQ(static_cast<size_t>(log.attempts().size()), a.attempts.size());
  // So is every pick: the log alone gives the updated arm's pick success rate and picks
  // per hour (the updated set is used in step 4 only).
  AttemptFilter updated;
  updated.priority_set = a.updated.priority_set;
  const PickTotals t = log.pick_totals(updated);
  EXPECT_EQ(t.with_part, a.updated_arm.per_pick.trials);
  EXPECT_EQ(t.picked, a.updated_arm.per_pick.successes);
  EXPECT_NEAR(t.success_rate(), a.updated_arm.per_pick.p_hat, 1e-12);
  EXPECT_NEAR(t.picks_per_hour(), a.updated_arm.picks_per_hour.value, 1e-6);
  std::int64_t attempts_in_picks = 0;
  for (const PickRecord& p : log.picks()) {
    attempts_in_picks += p.attempts;
    EXPECT_GE(p.cycle_s, p.scan_s + p.plan_s + p.motion_s - 1e-12);
    EXPECT_EQ(p.success, p.status == "solved" && p.reason == FailureReason::None && p.executed);
  }
  EXPECT_EQ(attempts_in_picks, log.count());
  EXPECT_GT(a.updated_arm.cycle_s, cell.cycle.scan_s);
  EXPECT_LE(a.updated_arm.picks_per_hour.ci95.lo, a.updated_arm.picks_per_hour.value);
  EXPECT_GE(a.updated_arm.picks_per_hour.ci95.hi, a.updated_arm.picks_per_hour.value);

  // Same seed, same run; another seed, another run.
  const ExperimentResult b = run_experiment(cell, part, small(3), nullptr);
  ASSERT_EQ(b.attempts.size(), a.attempts.size());
  for (size_t i = 0; i < a.attempts.size(); ++i) {
    EXPECT_EQ(b.attempts[i].grasp_id, a.attempts[i].grasp_id) << i;
    EXPECT_EQ(b.attempts[i].success, a.attempts[i].success) << i;
  }
  const ExperimentResult c = run_experiment(cell, part, small(4), nullptr);
  bool differs = c.attempts.size() != a.attempts.size();
  for (size_t i = 0; !differs && i < a.attempts.size(); ++i) differs = c.attempts[i].grasp_id != a.attempts[i].grasp_id;
  EXPECT_TRUE(differs);
}

// The views of step 4 agree with its attempts, and the paired picks are paired: as
// many as asked, reproducible, each with an attempt of both sets.
TEST(Experiment, PerPickViewsAndPairedPicksAreConsistentAndReproducible) {
  const Cell cell = load_cell(source("robots/platform1.cell.yaml"));
  const ObjectModel part = load_object_model(source("objects/t_part/object.yaml"));
  ExperimentOptions o = small(5);
  o.paired_picks = 8;
  const ExperimentResult a = run_experiment(cell, part, o, nullptr);
  EXPECT_EQ(a.baseline_arm.per_attempt.trials, a.baseline_stats.trials);
  EXPECT_EQ(a.updated_arm.per_attempt.successes, a.updated_stats.successes);
  std::map<int, int> attempts_of_pick;
  int last_pick = -1, ab_picks_baseline = 0;
  for (const ExperimentAttempt& x : a.attempts) {
    EXPECT_GE(x.pick, last_pick);  // attempts come pick by pick
    if (x.pick != last_pick && x.phase == ExperimentPhase::kAb && x.priority_set == "baseline") ++ab_picks_baseline;
    last_pick = x.pick;
    ++attempts_of_pick[x.pick];
  }
  // Every pick with an attempt is a pick; picks without one (nothing feasible) too.
  EXPECT_GE(a.baseline_arm.per_pick.trials, ab_picks_baseline);
  EXPECT_LE(a.baseline_arm.per_pick.successes, a.baseline_arm.per_pick.trials);
  EXPECT_EQ(a.baseline_arm.per_pick.successes, a.baseline_arm.per_attempt.successes);  // one success per picked part
  EXPECT_LE(a.baseline_arm.per_executed.trials, a.baseline_arm.per_attempt.trials);
  EXPECT_NEAR(a.baseline_arm.attempts_per_pick,
              double(a.baseline_arm.per_attempt.trials) / double(a.baseline_arm.per_pick.trials), 1e-12);
  EXPECT_EQ(a.paired.per_pick.pairs, 8);
  EXPECT_EQ(a.paired.baseline.per_pick.trials, 8);
  EXPECT_EQ(a.paired.updated.per_pick.trials, 8);
  EXPECT_EQ(a.paired.per_pick.both + a.paired.per_pick.only_a + a.paired.per_pick.only_b + a.paired.per_pick.neither, 8);
  EXPECT_EQ(a.timings.state_checks.size(), a.timings.total_ms.size());
  EXPECT_EQ(a.fallback, "level");
  const ExperimentResult b = run_experiment(cell, part, o, nullptr);
  EXPECT_EQ(b.paired.per_pick.only_a, a.paired.per_pick.only_a);
  EXPECT_EQ(b.paired.per_pick.only_b, a.paired.per_pick.only_b);
  EXPECT_EQ(b.paired.updated.per_attempt.trials, a.paired.updated.per_attempt.trials);
  EXPECT_EQ(b.timings.state_checks, a.timings.state_checks);
}

// The phases used to overshoot by the attempts of the picks in flight (120 + 80 asked,
// 202 logged; 403 for 300 + 100 with two threads).
TEST(Experiment, PhasesStopAtExactlyTheAttemptsAskedWithSeveralThreads) {
  const Cell cell = load_cell(source("robots/platform1.cell.yaml"));
  const ObjectModel part = load_object_model(source("objects/t_part/object.yaml"));
  ExperimentOptions o = small(8);
  o.baseline_attempts = 31;
  o.ab_attempts = 19;
  o.threads = 2;
  o.paired_picks = 0;
  const ExperimentResult r = run_experiment(cell, part, o, nullptr);
  int baseline = 0, ab = 0;
  for (const ExperimentAttempt& x : r.attempts) (x.phase == ExperimentPhase::kBaseline ? baseline : ab) += 1;
  EXPECT_EQ(baseline, 31);
  EXPECT_EQ(ab, 19);
}

// A policy that learns online (thompson) with several workers: every phase is picked in
// rounds, so the same seed gives the same attempts, paired picks and online gap however
// the threads are scheduled (three workers on fewer cores interleave differently each
// run). Without the rounds, a worker's plan saw whichever reports came first.
TEST(Experiment, OnlineLearningPolicyWithSeveralThreadsIsReproducible) {
  const Cell cell = load_cell(source("robots/platform1.cell.yaml"));
  const ObjectModel part = load_object_model(source("objects/t_part/object.yaml"));
  ExperimentOptions o = small(4);
  o.baseline_attempts = 45;
  o.ab_attempts = 30;
  o.threads = 3;
  o.policy = "thompson";
  o.paired_picks = 9;
  o.online_policy = "thompson";
  o.online_attempts = 45;
  auto attempts_of = [](const ExperimentResult& r) {
    std::vector<std::tuple<int, std::string, std::string, bool, std::string>> v;
    for (const ExperimentAttempt& x : r.attempts) {
      v.emplace_back(x.pick, x.priority_set, x.grasp_id, x.success, to_string(x.reason));
    }
    return v;
  };
  const ExperimentResult a = run_experiment(cell, part, o, nullptr);
  ASSERT_EQ(a.attempts.size(), 75u);
  for (int run = 0; run < 2; ++run) {
    const ExperimentResult b = run_experiment(cell, part, o, nullptr);
    EXPECT_EQ(attempts_of(b), attempts_of(a)) << "run " << run;
    EXPECT_EQ(b.updated.priority_set, a.updated.priority_set);
    EXPECT_EQ(b.paired.per_pick.only_a, a.paired.per_pick.only_a);
    EXPECT_EQ(b.paired.per_pick.only_b, a.paired.per_pick.only_b);
    EXPECT_EQ(b.paired.updated.per_attempt.successes, a.paired.updated.per_attempt.successes);
    EXPECT_EQ(b.online.online.per_attempt.successes, a.online.online.per_attempt.successes);
    EXPECT_EQ(b.online.online.per_attempt.trials, a.online.online.per_attempt.trials);
    EXPECT_EQ(b.online.gap, a.online.gap);
  }
}

TEST(Experiment, BadOptionsAreInputErrors) {
  ExperimentOptions o;
  o.n_crit = 0;
  EXPECT_THROW(o.validate(), InputError);
  o = ExperimentOptions{};
  o.threads = 0;
  EXPECT_THROW(o.validate(), InputError);
  // A moved sensor given twice.
  o = ExperimentOptions{};
  o.sensor_move.shift_mm.x() = 2;
  o.scanner.true_flange_from_sensor = Pose::Identity();
  EXPECT_THROW(o.validate(), InputError);
  o = ExperimentOptions{};
  o.online_policy = "highest_priority";  // the frozen baseline itself
  EXPECT_THROW(o.validate(), InputError);
  o.online_policy = "greedy";
  EXPECT_THROW(o.validate(), InputError);
  o.online_policy = "thompson";
  o.online_attempts = 0;
  EXPECT_THROW(o.validate(), InputError);
  o.online_attempts = -1;
  o.paired_picks = -2;
  EXPECT_THROW(o.validate(), InputError);
}

// Learning in production: the online policy picks from the first pick on, and every
// pick is also planned with the frozen baseline on the same pile and draws.
TEST(Experiment, OnlinePolicyRunsAgainstTheFrozenBaselineOnTheSamePiles) {
  const Cell cell = load_cell(source("robots/platform1.cell.yaml"));
  const ObjectModel part = load_object_model(source("objects/t_part/object.yaml"));
  ExperimentOptions o = small(6);
  o.paired_picks = 0;
  o.online_policy = "thompson";
  o.online_attempts = 100;
  ExperimentProgress last_online;  // the online run reports its progress as it goes
  o.progress = [&](const ExperimentProgress& p) {
    if (p.label == "online thompson") last_online = p;
  };
  const ExperimentResult r = run_experiment(cell, part, o, nullptr);
  const OnlineEvaluation& e = r.online;
  EXPECT_EQ(last_online.total, 100);
  EXPECT_EQ(last_online.done, e.attempts);
  EXPECT_EQ(last_online.other_label, "thompson");
  EXPECT_EQ(last_online.updated_trials, e.attempts);
  EXPECT_EQ(last_online.baseline_trials, e.frozen.per_attempt.trials);
  EXPECT_GE(e.attempts, 100);
  EXPECT_EQ(e.policy, "thompson");
  EXPECT_EQ(e.online.per_attempt.trials, e.attempts);
  EXPECT_GT(e.frozen.per_attempt.trials, 0);
  // One pair per pick both arms had a part for.
  const PairedTest& t = e.per_pick_paired;
  EXPECT_GT(t.pairs, 0);
  EXPECT_LE(t.pairs, std::min(e.frozen.per_pick.trials, e.online.per_pick.trials));
  EXPECT_EQ(t.both + t.only_a + t.only_b + t.neither, t.pairs);
  EXPECT_GT(t.only_a + t.only_b, 0);  // thompson explores: some picks go otherwise
  ASSERT_FALSE(e.gap.empty());
  EXPECT_EQ(e.gap.back().first, t.pairs);
  for (size_t i = 0; i + 1 < e.gap.size(); ++i) EXPECT_EQ(e.gap[i].first, 50 * static_cast<int>(i + 1));
  EXPECT_NEAR(e.final_gap, t.p_b - t.p_a, 1e-12);
  EXPECT_NEAR(e.final_gap, double(t.only_b - t.only_a) / double(t.pairs), 1e-12);
  for (const auto& [k, g] : e.gap) EXPECT_GE(g, e.worst_gap);
  // The late picks are the last ones, and with the early ones they make the whole gap.
  EXPECT_GT(e.late_picks, 0);
  EXPECT_LT(e.late_picks, t.pairs);
  const double early_picks = double(t.pairs - e.late_picks);
  const double early_gap = (e.final_gap * double(t.pairs) - e.late_gap * e.late_picks) / early_picks;
  EXPECT_NEAR(early_gap * early_picks, std::round(early_gap * early_picks), 1e-9);  // a whole count of picks
  EXPECT_LE(std::abs(early_gap), 1.0);
  // None of it is in step 2 or 4.
  for (const ExperimentAttempt& a : r.attempts) EXPECT_NE(a.policy, "thompson");
}

// The pairing is exact: an online policy that chooses as the baseline does (explore at
// rate 0) gets the baseline's outcome on every pick, so no pick differs and the gap is 0.
// Interleaved arms on different piles would differ by the noise of their picks.
TEST(Experiment, OnlinePolicyThatChoosesAsTheBaselineNeverDiffersFromIt) {
  const Cell cell = load_cell(source("robots/platform1.cell.yaml"));
  const ObjectModel part = load_object_model(source("objects/t_part/object.yaml"));
  ExperimentOptions o = small(7);
  o.paired_picks = 0;
  o.online_policy = "explore";
  o.planner.policy_options.explore_rate = 0;
  o.online_attempts = 70;
  const ExperimentResult r = run_experiment(cell, part, o, nullptr);
  const PairedTest& t = r.online.per_pick_paired;
  ASSERT_GT(t.pairs, 30);
  EXPECT_GT(t.both, 0);
  EXPECT_GT(t.neither, 0);
  EXPECT_EQ(t.only_a, 0);
  EXPECT_EQ(t.only_b, 0);
  EXPECT_EQ(r.online.worst_gap, 0.0);
  EXPECT_GT(r.online.late_picks, 0);
  EXPECT_EQ(r.online.late_gap, 0.0);
  EXPECT_EQ(r.online.frozen.per_attempt.successes, r.online.online.per_attempt.successes);
}

// relearn online: the engineer's choices until its first update, so no pick differs
// from the frozen baseline while it has not re-ranked; updating every 10 attempts (with
// step 3's N_crit, levels and fallback) it decides some picks otherwise.
TEST(Experiment, RelearnOnlineIsTheBaselineUntilItsFirstUpdate) {
  const Cell cell = load_cell(source("robots/platform1.cell.yaml"));
  const ObjectModel part = load_object_model(source("objects/t_part/object.yaml"));
  ExperimentOptions o = small(7);
  o.baseline_attempts = 10;  // the online run's piles and truth do not depend on steps 1-4
  o.ab_attempts = 10;
  o.paired_picks = 0;
  o.online_policy = "relearn";
  o.online_attempts = 50;
  o.planner.policy_options.relearn_every = 1000;
  const ExperimentResult never = run_experiment(cell, part, o, nullptr);
  const PairedTest& t = never.online.per_pick_paired;
  ASSERT_GT(t.pairs, 20);
  EXPECT_EQ(t.only_a + t.only_b, 0);
  EXPECT_EQ(never.online.frozen.per_attempt.successes, never.online.online.per_attempt.successes);
  o.planner.policy_options.relearn_every = 10;
  const ExperimentResult often = run_experiment(cell, part, o, nullptr);
  EXPECT_GT(often.online.per_pick_paired.only_a + often.online.per_pick_paired.only_b, 0);
  EXPECT_EQ(often.online.policy, "relearn");
}

int blocked(const std::map<std::string, int>& failures) {
  int n = 0;
  for (const char* k : {"approach_blocked", "retreat_blocked"}) {
    const auto it = failures.find(k);
    n += it != failures.end() ? it->second : 0;
  }
  return n;
}

// The approach A/B: the same piles planned with the straight lines alone and with the
// search. The search only adds ways where the straight lines are blocked, so it never
// has more blocked approaches and retreats than the straight lines on the same picks,
// and on platform 1 it has fewer; the result is reproducible.
TEST(Experiment, ApproachComparisonPlansTheSamePilesWithAndWithoutTheSearch) {
  const Cell cell = load_cell(source("robots/platform1.cell.yaml"));
  const ObjectModel part = load_object_model(source("objects/t_part/object.yaml"));
  ExperimentOptions o = small(3);
  o.paired_picks = 0;
  o.approach_ab_picks = 60;
  const ExperimentResult r = run_experiment(cell, part, o, nullptr);
  const ApproachComparison& c = r.approach_ab;
  const PairedTest& t = c.per_pick;
  EXPECT_EQ(t.pairs, 60);
  EXPECT_EQ(t.both + t.only_a + t.only_b + t.neither, t.pairs);
  EXPECT_GT(c.straight.per_attempt.trials, 0);
  EXPECT_GT(c.searched.per_attempt.trials, 0);
  EXPECT_LE(c.straight.per_pick.trials, 60);
  EXPECT_GT(blocked(c.straight_failures), blocked(c.searched_failures));
  EXPECT_EQ(c.straight.per_attempt.trials - c.straight.per_attempt.successes,
            [&] {
              int n = 0;
              for (const auto& [k, v] : c.straight_failures) n += v;
              return n;
            }());
  // Not part of step 4: its attempts are the run's own.
  EXPECT_EQ(r.attempts.size(), 50u);
  const ExperimentResult again = run_experiment(cell, part, o, nullptr);
  EXPECT_EQ(again.approach_ab.per_pick.only_a, t.only_a);
  EXPECT_EQ(again.approach_ab.per_pick.only_b, t.only_b);
  EXPECT_EQ(again.approach_ab.straight_failures, c.straight_failures);
  EXPECT_EQ(again.approach_ab.searched_failures, c.searched_failures);
}

// The pairing is exact: when the run itself plans on the straight lines alone, both
// arms plan alike, so every pick and every failure is the same in both.
TEST(Experiment, ApproachComparisonOfAPlannerWithoutTheSearchFindsNoDifference) {
  const Cell cell = load_cell(source("robots/platform1.cell.yaml"));
  const ObjectModel part = load_object_model(source("objects/t_part/object.yaml"));
  ExperimentOptions o = small(3);
  o.paired_picks = 0;
  o.approach_ab_picks = 40;
  o.plan.motion = o.plan.motion.straight_lines_only();
  const ExperimentResult r = run_experiment(cell, part, o, nullptr);
  const PairedTest& t = r.approach_ab.per_pick;
  ASSERT_EQ(t.pairs, 40);
  EXPECT_GT(t.both + t.neither, 0);
  EXPECT_EQ(t.only_a, 0);
  EXPECT_EQ(t.only_b, 0);
  EXPECT_GT(blocked(r.approach_ab.straight_failures), 0);
  EXPECT_EQ(r.approach_ab.straight_failures, r.approach_ab.searched_failures);
  EXPECT_EQ(r.approach_ab.straight.per_attempt.trials, r.approach_ab.searched.per_attempt.trials);
}

TEST(Experiment, ApproachComparisonOptionsAreChecked) {
  ExperimentOptions o;
  o.approach_ab_picks = -1;
  try {
    o.validate();
    ADD_FAILURE() << "a negative count was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("approach_ab_picks"), std::string::npos) << e.what();
  }
  o.approach_ab_picks = 10;
  o.shards = 2;
  o.run = "r";
  try {
    o.validate();
    ADD_FAILURE() << "a sharded run with the approach A/B was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("approach_ab_picks"), std::string::npos) << e.what();
  }
}

// The maintenance story's sizes: small enough for seconds, large enough that a sensor
// moved by 5 mm and 1.5 degrees measurably fails.
constexpr int kMaintenanceAttempts = 30;

SensorMove big_move() {
  SensorMove m;
  m.shift_mm = Eigen::Vector3d(5, -4, 0);
  m.tilt_deg = Eigen::Vector3d(1.5, 1.0, 0);
  return m;
}

MaintenanceOptions maintenance(const SensorMove& move) {
  MaintenanceOptions m;
  m.attempts = kMaintenanceAttempts;
  m.sensor_move = move;
  m.routine.stations = 16;
  m.routine.seed = 4;
  m.date = "2026-12-13T00:00:00Z";
  return m;
}

TEST(Maintenance, SuccessDropsWithTheMovedSensorAndReturnsAfterRecalibration) {
  const Cell cell = load_cell(source("robots/platform1.cell.yaml"));
  const ObjectModel part = load_object_model(source("objects/t_part/object.yaml"));
  const auto dir = testing::scratch_dir("maintenance");
  MaintenanceOptions m = maintenance(big_move());
  m.poses_path = (dir / "poses.csv").string();
  m.calibration_path = (dir / "new.calib.yaml").string();
  const MaintenanceResult r = run_maintenance(cell, part, small(5), m);

  // The file's error is the move.
  EXPECT_NEAR(r.moved_translation_mm, std::sqrt(25.0 + 16.0), 1e-9);
  EXPECT_NEAR(r.moved_rotation_deg, 1.80, 0.01);
  EXPECT_TRUE(r.true_flange_from_sensor.isApprox(cell.sensor.calibration.sensor_pose * big_move().pose()));
  for (const MaintenancePhase* p : {&r.before, &r.moved, &r.recalibrated}) {
    SCOPED_TRACE(p->name);
    EXPECT_GE(p->stats.trials, kMaintenanceAttempts);
    int failures = 0;
    for (const auto& [reason, n] : p->failure_reasons) failures += n;
    EXPECT_EQ(failures, p->stats.trials - p->stats.successes);
  }
  // Success drops: the map and the estimates land where the parts are not, and the
  // grasps miss the true parts (seed 5: before 0.60, moved 0.00, recalibrated 0.77).
  EXPECT_LT(r.moved.stats.p_hat, r.before.stats.p_hat - 0.2);
  EXPECT_LT(r.drop.p_value, 0.01);
  auto missed = [](const MaintenancePhase& p) {
    auto count = [&](const char* k) { return p.failure_reasons.count(k) ? p.failure_reasons.at(k) : 0; };
    return count("jaw_on_part") + count("object_missed") + count("object_slipped");
  };
  EXPECT_GT(missed(r.moved), missed(r.before));

  // The routine's log solves to the true mount within its noise.
  ASSERT_EQ(r.calibration.status, HandEyeStatus::Solved) << r.calibration.message;
  EXPECT_EQ(r.stations, 16);
  EXPECT_LT(r.error_translation_mm, 4.5 * r.calibration.translation_std_mm.norm());
  EXPECT_LT(r.error_rotation_deg, 4.5 * r.calibration.rotation_std_deg.norm());
  EXPECT_LT(r.error_translation_mm, 0.1 * r.moved_translation_mm);

  // Success returns: within 0.2 of the correct file's, and clearly above the moved one.
  EXPECT_GT(r.recalibrated.stats.p_hat, r.before.stats.p_hat - 0.2);
  EXPECT_LT(r.recovery.p_value, 0.01);

  // The files: the pose log `binpick calibrate` reads, and the new calibration.
  const PoseLog log = read_pose_log(m.poses_path);
  EXPECT_EQ(log.samples.size(), 16u);
  const SensorCalibration written = load_sensor_calibration(m.calibration_path);
  EXPECT_TRUE(written.sensor_pose.isApprox(r.recalibrated_flange_from_sensor, 1e-9));
  EXPECT_EQ(written.method, "ceres-se3");
  std::filesystem::remove_all(dir);
}

TEST(Maintenance, WithoutAMoveTheMovedPhaseRepeatsTheFirstAndRunsAreReproducible) {
  const Cell cell = load_cell(source("robots/platform1.cell.yaml"));
  const ObjectModel part = load_object_model(source("objects/t_part/object.yaml"));
  MaintenanceOptions m = maintenance(SensorMove{});
  m.attempts = 8;
  const MaintenanceResult a = run_maintenance(cell, part, small(6), m);
  // Same seeded piles, same mount, same file: the same picks.
  EXPECT_EQ(a.moved.stats.trials, a.before.stats.trials);
  EXPECT_EQ(a.moved.stats.successes, a.before.stats.successes);
  EXPECT_EQ(a.moved.failure_reasons, a.before.failure_reasons);
  EXPECT_EQ(a.moved_translation_mm, 0);
  const MaintenanceResult b = run_maintenance(cell, part, small(6), m);
  EXPECT_EQ(b.recalibrated.stats.successes, a.recalibrated.stats.successes);
  EXPECT_EQ(b.recalibrated.stats.trials, a.recalibrated.stats.trials);
  EXPECT_TRUE(b.recalibrated_flange_from_sensor.isApprox(a.recalibrated_flange_from_sensor, 1e-12));
}

TEST(Maintenance, AMovedSensorLowersTheExperimentsSuccess) {
  const Cell cell = load_cell(source("robots/platform1.cell.yaml"));
  const ObjectModel part = load_object_model(source("objects/t_part/object.yaml"));
  ExperimentOptions o = small(7);
  o.baseline_attempts = 20;
  o.ab_attempts = 12;
  const ExperimentResult good = run_experiment(cell, part, o, nullptr);
  o.sensor_move = big_move();
  const ExperimentResult moved = run_experiment(cell, part, o, nullptr);
  EXPECT_LT(moved.learning_batch.p_hat, good.learning_batch.p_hat - 0.2);
}

TEST(Maintenance, BadOptionsAreInputErrors) {
  EXPECT_THROW(parse_sensor_move("1,2,3", "--miscalibrate"), InputError);
  EXPECT_THROW(parse_sensor_move("1,2,3,4,5,6,7", "--miscalibrate"), InputError);
  EXPECT_THROW(parse_sensor_move("1,2,x,0,0,0", "--miscalibrate"), InputError);
  EXPECT_THROW(parse_sensor_move("1,2,3,0,0,", "--miscalibrate"), InputError);
  EXPECT_THROW(parse_sensor_move("1,2,3,0,0,nan", "--miscalibrate"), InputError);
  EXPECT_THROW(parse_sensor_move("500,0,0,0,0,0", "--miscalibrate"), InputError);
  EXPECT_THROW(parse_sensor_move("0,0,0,45,0,0", "--miscalibrate"), InputError);
  const SensorMove ok = parse_sensor_move(" 1.5, -2,0, 0.5,0 ,-1", "--miscalibrate");
  EXPECT_EQ(ok.shift_mm, Eigen::Vector3d(1.5, -2, 0));
  EXPECT_EQ(ok.tilt_deg, Eigen::Vector3d(0.5, 0, -1));
  try {
    parse_sensor_move("1,2", "--miscalibrate");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--miscalibrate"), std::string::npos) << e.what();
  }

  const Cell cell = load_cell(source("robots/platform1.cell.yaml"));
  const ObjectModel part = load_object_model(source("objects/t_part/object.yaml"));
  MaintenanceOptions m = maintenance(big_move());
  m.attempts = 0;
  EXPECT_THROW(run_maintenance(cell, part, small(1), m), InputError);
  m = maintenance(big_move());
  m.routine.stations = 1;
  EXPECT_THROW(run_maintenance(cell, part, small(1), m), InputError);
  // The run starts from the correct mount; the move belongs to the maintenance options.
  ExperimentOptions o = small(1);
  o.sensor_move = big_move();
  EXPECT_THROW(run_maintenance(cell, part, o, maintenance(big_move())), InputError);
}

}  // namespace
}  // namespace binpick
