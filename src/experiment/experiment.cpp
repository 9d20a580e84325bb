#include "binpick/experiment/experiment.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <ctime>
#include <map>
#include <mutex>
#include <sstream>
#include <set>
#include <thread>
#include <tuple>

#include "binpick/calibration/calibration_file.h"
#include "binpick/calibration/pose_log.h"
#include "binpick/core/error.h"
#include "binpick/learning/estimators.h"
#include "binpick/learning/selection_policy.h"
#include "binpick/scene/scan_calibration.h"
#include "learning/random.h"

namespace binpick {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// One pick's worth of what a worker produced.
struct WorkerPick {
  ExperimentPhase phase = ExperimentPhase::kBaseline;
  std::string policy;  // of the planner that planned it
  PickRecord record;   // what the log keeps of the pick (with its priority set)
  std::vector<AttemptRecord> attempts;
  std::vector<ExperimentAttempt> summary;
  double pile_ms = 0, scan_ms = 0, estimate_ms = 0, outcome_ms = 0, total_ms = 0;
  PickTimings plan;
  std::size_t state_checks = 0;
};

// The experiment's view of an attempt as report() recorded it.
ExperimentAttempt summarize_attempt(const AttemptRecord& a, ExperimentPhase phase, bool executed) {
  ExperimentAttempt s;
  s.phase = phase;
  s.priority_set = a.priority_set;
  s.grasp_id = a.grasp_id;
  s.success = a.success;
  s.reason = a.failure_reason;
  s.executed = executed;
  s.policy = a.policy;
  return s;
}

std::vector<ExperimentAttempt> summarize_attempts(const std::vector<AttemptRecord>& attempts, int executed,
                                                  ExperimentPhase phase) {
  std::vector<ExperimentAttempt> out;
  for (size_t k = 0; k < attempts.size(); ++k) {
    out.push_back(summarize_attempt(attempts[k], phase, static_cast<int>(k) == executed));
  }
  return out;
}

// Counts of one arm, attempt by attempt and pick by pick.
struct ArmCounts {
  std::int64_t attempts = 0, successes = 0, picks = 0, picked = 0, executed = 0, executed_ok = 0;
  std::vector<ClusterCount> clusters;  // per pick with attempts: (attempts, successes)
  std::vector<double> picked_of, cycle_of;  // per pick: 1 when picked, and its cycle time (s)

  // Every pick counts, one with no attempt (nothing feasible, the budget spent) as a
  // failed pick.
  void add(const WorkerPick& pick) {
    ClusterCount c;
    for (const ExperimentAttempt& a : pick.summary) {
      ++c.attempts;
      c.successes += a.success ? 1 : 0;
      if (a.executed) {
        ++executed;
        executed_ok += a.success ? 1 : 0;
      }
    }
    attempts += c.attempts;
    successes += c.successes;
    if (!had_a_part(pick.record)) return;
    ++picks;
    picked += pick.record.success ? 1 : 0;
    picked_of.push_back(pick.record.success ? 1.0 : 0.0);
    cycle_of.push_back(pick.record.cycle_s);
    if (c.attempts > 0) clusters.push_back(c);
  }
  ArmSummary summary(const std::string& label) const {
    ArmSummary s;
    if (attempts > 0) s.per_attempt = summarize_proportion(attempts, successes, label);
    if (picks > 0) s.per_pick = summarize_proportion(picks, picked, label + " (per pick)");
    if (executed > 0) s.per_executed = summarize_proportion(executed, executed_ok, label + " (per executed grasp)");
    s.attempts_per_pick = picks > 0 ? static_cast<double>(attempts) / static_cast<double>(picks) : 0;
    double cycle = 0;
    for (double c : cycle_of) cycle += c;
    s.cycle_s = picks > 0 ? cycle / static_cast<double>(picks) : 0;
    s.picks_per_hour = ratio_estimate(picked_of, cycle_of, 3600.0);
    return s;
  }
};

// Workers picking in rounds, for planners whose policy learns online (thompson): every
// worker plans its k-th pick after all workers reported their (k-1)-th and before any
// reports its k-th, so each plan sees the same observations in every run, however the
// threads are scheduled (the posterior's updates commute). A barrier that a worker
// leaves when its share is done.
class Rounds {
 public:
  explicit Rounds(int workers) : count_(workers) {}
  void wait() {
    std::unique_lock<std::mutex> lock(mutex_);
    const std::uint64_t round = round_;
    if (++arrived_ == count_) {
      next();
      return;
    }
    cv_.wait(lock, [&] { return round_ != round; });
  }
  void leave() {
    const std::lock_guard<std::mutex> lock(mutex_);
    --count_;
    if (count_ > 0 && arrived_ == count_) next();
  }

 private:
  void next() {
    arrived_ = 0;
    ++round_;
    cv_.notify_all();
  }
  std::mutex mutex_;
  std::condition_variable cv_;
  int count_;
  int arrived_ = 0;
  std::uint64_t round_ = 0;
};

// A worker's place in the rounds for one phase (none: no rounds): wait() at a round's
// two barriers, and leave the rounds when the worker is done, however it ends.
class RoundsSeat {
 public:
  explicit RoundsSeat(Rounds* rounds) : rounds_(rounds) {}
  ~RoundsSeat() {
    if (rounds_ != nullptr) rounds_->leave();
  }
  RoundsSeat(const RoundsSeat&) = delete;
  RoundsSeat& operator=(const RoundsSeat&) = delete;
  void wait() {
    if (rounds_ != nullptr) rounds_->wait();
  }

 private:
  Rounds* rounds_;
};

// Rounds for `workers` threads when one of the planners' policies learns online.
std::unique_ptr<Rounds> rounds_for(const std::vector<PickPlanner*>& planners, int workers) {
  if (workers <= 1) return nullptr;
  for (const PickPlanner* p : planners) {
    if (selection_policy_learns_online(p->options().policy)) return std::make_unique<Rounds>(workers);
  }
  return nullptr;
}

// Shared state of one phase: the log, progress counters.
struct PhaseShared {
  std::mutex mutex;
  ExperienceLog* log = nullptr;
  const ExperimentOptions* options = nullptr;
  ExperimentProgress progress;
  Clock::time_point start;
  std::string label;
  // The phase's run value in the records ("<run>/step2/shard0of1"); empty: none.
  std::string run;
  Rounds* rounds = nullptr;  // see Rounds; null: the workers pick freely
};

// A worker's simulated cell: its own pile, scanner, estimator and random streams. It
// lives across both phases so the pile carries on as in a real cell.
class Worker {
 public:
  Worker(const Cell& cell, const ObjectModel& object, const ExperimentOptions& options, int index)
      : index_(index),
        object_(&object),
        options_(&options),
        pile_(cell, {&object}, options.pile, options.seed * 1000003ULL + static_cast<std::uint64_t>(index)),
        scanner_(cell, options.scanner),
        estimator_(options.estimator),
        rng_(options.seed * 7919ULL + static_cast<std::uint64_t>(index) + 17) {
    pile_.fill();
  }

  // Runs picks until `attempts` attempts are logged; `planners[k]` plans with priority
  // set k (one planner: no switching).
  void run(int attempts, ExperimentPhase phase, const std::vector<PickPlanner*>& planners, const OutcomeModel& truth,
           PhaseShared& shared, std::vector<WorkerPick>* out) {
    int done = 0;
    int idle = 0;
    PlanOptions plan_options = options_->plan;
    RoundsSeat seat(shared.rounds);
    while (done < attempts) {
      const auto t_pick = Clock::now();
      WorkerPick rec;
      Look look;
      if (!look_at_pile(&idle, &look)) continue;
      rec.scan_ms = look.scan_ms;
      rec.estimate_ms = look.estimate_ms;
      const SimulatedScan& scan = look.scan;
      const std::vector<ObjectPose>& estimates = look.estimates;
      const std::vector<int>& part_of = look.part_of;
      auto t0 = Clock::now();
      // Step 4 switches at random between the priority sets, per pick.
      const size_t set = planners.size() == 1 ? 0 : std::uniform_int_distribution<size_t>(0, planners.size() - 1)(rng_);
      plan_options.motion.seed = rng_();
      plan_options.scan_id = scan_id();
      // The phase stops at exactly the attempts asked: the last pick plans no more grasps
      // (each one an attempt) than are left.
      const int left = attempts - done;
      plan_options.max_grasps = options_->plan.max_grasps > 0 ? std::min(options_->plan.max_grasps, left) : left;
      seat.wait();  // the round's plans see every report of the rounds before
      const PickPlan plan = planners[set]->plan(scan.scan, estimates, plan_options);
      seat.wait();  // and none of this round's
      rec.plan = plan.timings;
      rec.state_checks = plan.state_checks;
      rec.phase = phase;
      rec.policy = planners[set]->options().policy;
      const int part = plan.estimate_index >= 0 ? part_of[static_cast<size_t>(plan.estimate_index)] : -1;
      if (plan.attempts.empty()) {
        // No grasp of any part was feasible, or none could be planned: a failed pick
        // without attempts. The parts are left for after the pile changes (a refill
        // when none is left).
        rec.record = planners[set]->pick_record(plan, PickOutcome{});
        for (const PickCandidate& c : plan.candidates) set_aside_.insert(part_of[static_cast<size_t>(c.estimate_index)]);
        ++idle;
        rec.total_ms = ms_since(t_pick);
        log_pick(rec, shared);
        out->push_back(std::move(rec));
        continue;
      }
      idle = 0;
      PickOutcome outcome;
      if (plan.status == PlanStatus::kSolved) {
        t0 = Clock::now();
        const Grasp& grasp = object_->grasps.grasps[static_cast<size_t>(plan.grasp_index)];
        const OutcomeDecision d = truth.decide(plan.trajectory, grasp, pile_, part, rng_);
        outcome.success = d.success;
        outcome.reason = d.reason;
        outcome.notes = d.detail;
        rec.outcome_ms = ms_since(t0);
      }
      // report() fills the executed attempt; planning failures keep their reasons.
      rec.attempts = planners[set]->report(plan, outcome);
      rec.summary = summarize_attempts(rec.attempts, plan.executed_attempt, phase);
      rec.record = planners[set]->pick_record(plan, outcome);
      t0 = Clock::now();
      set_aside_tried(plan, part_of);
      after_pick(plan.status == PlanStatus::kSolved && outcome.success, part);
      rec.pile_ms = ms_since(t0);
      rec.total_ms = ms_since(t_pick);
      done += static_cast<int>(rec.attempts.size());
      log_pick(rec, shared);
      out->push_back(std::move(rec));
    }
  }

  // Paired picks on common random numbers: per pick, the same scan and estimates are
  // planned with both sets, and both plans are decided on the same true pile with the
  // same outcome draws; the pile then moves on with one of the two results: set
  // `follow`'s, or a fair coin's choice when `follow` < 0. Set k plans with `plan[k]`
  // (the pick's motion seed and scan id set). Runs `stop.pairs` pairs, or with
  // `stop.attempts_of_set1` > 0 until set 1 has made that many attempts.
  struct PairedStop {
    int pairs = 0;
    int attempts_of_set1 = 0;
  };
  // Progress goes to `shared` (its log is not used: these picks are not logged).
  void run_paired(PairedStop stop, int follow, const std::vector<PickPlanner*>& planners,
                  const std::array<PlanOptions, 2>& plan, const OutcomeModel& truth, PhaseShared& shared,
                  std::vector<std::array<WorkerPick, 2>>* out) {
    Rounds* rounds = shared.rounds;
    int idle = 0;
    int set1_attempts = 0;
    std::array<PlanOptions, 2> plan_options = plan;
    RoundsSeat seat(rounds);
    auto more = [&] {
      return stop.attempts_of_set1 > 0 ? set1_attempts < stop.attempts_of_set1 : static_cast<int>(out->size()) < stop.pairs;
    };
    while (more()) {
      Look look;
      if (!look_at_pile(&idle, &look)) continue;
      const std::vector<ObjectPose>& estimates = look.estimates;
      const std::vector<int>& part_of = look.part_of;
      const std::uint64_t motion_seed = rng_();
      for (PlanOptions& po : plan_options) {
        po.motion.seed = motion_seed;
        po.scan_id = scan_id();
      }
      const std::uint64_t outcome_seed = rng_();
      std::array<WorkerPick, 2> rec;
      std::array<int, 2> part{-1, -1};
      std::array<bool, 2> picked{false, false};
      std::vector<int> unpickable;  // the parts a set found nothing feasible for
      // Both plans first, then both reports (the rounds' order; the sets' policies are
      // apart, so it is the order of plan and report per set as well).
      std::array<PickPlan, 2> plans;
      seat.wait();
      for (size_t set = 0; set < 2; ++set) plans[set] = planners[set]->plan(look.scan.scan, estimates, plan_options[set]);
      seat.wait();
      for (size_t set = 0; set < 2; ++set) {
        const PickPlan& plan = plans[set];
        part[set] = plan.estimate_index >= 0 ? part_of[static_cast<size_t>(plan.estimate_index)] : -1;
        rec[set].phase = ExperimentPhase::kAb;
        rec[set].policy = planners[set]->options().policy;
        if (plan.attempts.empty()) {
          rec[set].record = planners[set]->pick_record(plan, PickOutcome{});
          for (const PickCandidate& c : plan.candidates) unpickable.push_back(part_of[static_cast<size_t>(c.estimate_index)]);
          continue;
        }
        PickOutcome outcome;
        if (plan.status == PlanStatus::kSolved) {
          std::mt19937_64 draws(outcome_seed);
          const Grasp& grasp = object_->grasps.grasps[static_cast<size_t>(plan.grasp_index)];
          const OutcomeDecision d = truth.decide(plan.trajectory, grasp, pile_, part[set], draws);
          outcome.success = d.success;
          outcome.reason = d.reason;
          outcome.notes = d.detail;
        }
        rec[set].attempts = planners[set]->report(plan, outcome);
        rec[set].summary = summarize_attempts(rec[set].attempts, plan.executed_attempt, ExperimentPhase::kAb);
        rec[set].record = planners[set]->pick_record(plan, outcome);
        picked[set] = plan.status == PlanStatus::kSolved && outcome.success;
      }
      if (rec[0].attempts.empty() && rec[1].attempts.empty()) {
        // Neither set has an attempt: nothing to compare; the parts are left for later.
        for (int p : part) {
          if (p >= 0) set_aside_.insert(p);
        }
        ++idle;
        continue;
      }
      idle = 0;
      // The coin is drawn whatever `follow` is, so the random streams are the same.
      const size_t coin = learning_random::uniform01(rng_) < 0.5 ? 0 : 1;
      const size_t moves = follow < 0 ? coin : static_cast<size_t>(follow);
      after_pick(picked[moves], part[moves]);
      if (!picked[moves]) set_aside_.insert(unpickable.begin(), unpickable.end());
      set1_attempts += static_cast<int>(rec[1].attempts.size());
      report_pair(rec, stop.attempts_of_set1 > 0 ? static_cast<int>(rec[1].attempts.size()) : 1, shared);
      out->push_back(std::move(rec));
    }
  }

 private:
  // One scan of the pile and the estimates of the parts not set aside.
  struct Look {
    SimulatedScan scan;
    std::vector<ObjectPose> estimates;
    std::vector<int> part_of;  // the true part of each estimate
    double scan_ms = 0, estimate_ms = 0;
  };
  // Scans the pile; false when there was nothing left to try (or too many picks in a
  // row produced no attempt) and the operator refilled the bin instead.
  bool look_at_pile(int* idle, Look* look) {
    auto t0 = Clock::now();
    look->scan = scanner_.scan(pile_, rng_);
    ++scans_;
    look->scan_ms = ms_since(t0);
    t0 = Clock::now();
    const std::vector<EstimateRecord> found = estimator_.estimate(pile_.parts(), look->scan, rng_);
    look->estimate_ms = ms_since(t0);
    // Parts whose pick failed since the pile last changed are left for later.
    for (size_t i = 0; i < found.size(); ++i) {
      if (set_aside_.count(found[i].part_id) != 0) continue;
      look->estimates.push_back(look->scan.scan.estimates[i]);
      look->part_of.push_back(found[i].part_id);
    }
    if (!look->estimates.empty() && *idle <= 50) return true;
    pile_.fill();
    set_aside_.clear();
    *idle = 0;
    return false;
  }
  // The simulated scan's id in the pick records: the worker and its scan count.
  std::string scan_id() const { return "worker" + std::to_string(index_) + "/" + std::to_string(scans_); }
  // The pick and its attempts into the log (one transaction), and the progress. A run's
  // records carry it, with uids derived from the run and the pick's scan (the worker and
  // its scan count): the same run made again stores nothing twice.
  void log_pick(WorkerPick& rec, PhaseShared& shared) {
    if (!shared.run.empty()) {
      const std::string key = shared.run + "|" + rec.record.scan + "|";
      rec.record.run = shared.run;
      rec.record.uid = derived_record_uid(key + "p");
      for (size_t k = 0; k < rec.attempts.size(); ++k) {
        rec.attempts[k].run = shared.run;
        rec.attempts[k].uid = derived_record_uid(key + "a" + std::to_string(k));
      }
    }
    std::lock_guard<std::mutex> lock(shared.mutex);
    if (shared.log != nullptr) shared.log->record_pick(rec.record, rec.attempts);
    ExperimentProgress& p = shared.progress;
    for (const ExperimentAttempt& s : rec.summary) {
      ++p.done;
      const bool base = s.priority_set == object_->grasps.priority_set;
      (base ? p.baseline_trials : p.updated_trials) += 1;
      (base ? p.baseline_successes : p.updated_successes) += s.success ? 1 : 0;
    }
    publish_progress(shared);
  }
  // The progress as it stands, timed and labelled, to the caller's callback (shared.mutex held).
  static void publish_progress(PhaseShared& shared) {
    ExperimentProgress& p = shared.progress;
    p.elapsed_s = std::chrono::duration<double>(Clock::now() - shared.start).count();
    p.label = shared.label;
    if (shared.options->progress) shared.options->progress(p);
  }
  // A paired pick into the progress: `done` advances by `units` (a pair, or set 1's
  // attempts), the two sets' attempts count as baseline and updated.
  void report_pair(const std::array<WorkerPick, 2>& rec, int units, PhaseShared& shared) {
    std::lock_guard<std::mutex> lock(shared.mutex);
    ExperimentProgress& p = shared.progress;
    p.done += units;
    for (size_t set = 0; set < 2; ++set) {
      for (const ExperimentAttempt& s : rec[set].summary) {
        (set == 0 ? p.baseline_trials : p.updated_trials) += 1;
        (set == 0 ? p.baseline_successes : p.updated_successes) += s.success ? 1 : 0;
      }
    }
    publish_progress(shared);
  }
  // The parts of the candidates planned and not picked are left until the pile changes
  // (the executed one is after_pick's).
  void set_aside_tried(const PickPlan& plan, const std::vector<int>& part_of) {
    for (const PickCandidate& c : plan.candidates) {
      if (c.rank >= 0 && c.estimate_index != plan.estimate_index) set_aside_.insert(part_of[static_cast<size_t>(c.estimate_index)]);
    }
  }
  // A picked part leaves the bin (the pile re-settles and every part is worth a try
  // again); a part whose pick failed is set aside until the pile changes.
  void after_pick(bool picked, int part) {
    if (picked) {
      pile_.remove(part);
      set_aside_.clear();
    } else if (part >= 0) {
      set_aside_.insert(part);
    }
  }

  int index_;
  int scans_ = 0;
  const ObjectModel* object_;
  const ExperimentOptions* options_;
  PileSimulator pile_;
  SimulatedScanner scanner_;
  PoseEstimatorModel estimator_;
  std::mt19937_64 rng_;
  std::set<int> set_aside_;
};

// A worker's share of a phase's attempts: the run's `total` workers split them evenly,
// the first ones taking one more.
int worker_share(int attempts, int total_workers, int worker) {
  return attempts / total_workers + (worker < attempts % total_workers ? 1 : 0);
}

// A shard's share: its `threads` workers' shares of a run of shards * threads workers.
int shard_share(int attempts, int shard, int threads, int shards) {
  int n = 0;
  for (int w = shard * threads; w < (shard + 1) * threads; ++w) n += worker_share(attempts, shards * threads, w);
  return n;
}

// Runs one phase over this process's workers (global indices first_worker, ... of a run
// of total_workers) and merges their picks in worker order, each worker's picks in time
// order, trimmed to each worker's share of `attempts`.
std::vector<WorkerPick> run_phase(std::vector<std::unique_ptr<Worker>>& workers, int attempts, ExperimentPhase phase,
                                  const std::vector<PickPlanner*>& planners, const OutcomeModel& outcome,
                                  PhaseShared& shared, int first_worker = 0, int total_workers = 0) {
  const int n = static_cast<int>(workers.size());
  if (total_workers <= 0) total_workers = n;
  const std::unique_ptr<Rounds> rounds = rounds_for(planners, n);
  shared.rounds = rounds.get();
  std::vector<std::vector<WorkerPick>> per(workers.size());
  std::vector<std::thread> threads;
  for (int w = 0; w < n; ++w) {
    const int share = worker_share(attempts, total_workers, first_worker + w);
    if (n == 1) {
      workers[0]->run(share, phase, planners, outcome, shared, &per[0]);
    } else {
      threads.emplace_back([&, w, share] { workers[static_cast<size_t>(w)]->run(share, phase, planners, outcome, shared, &per[static_cast<size_t>(w)]); });
    }
  }
  for (auto& t : threads) t.join();
  shared.rounds = nullptr;
  std::vector<WorkerPick> merged;
  for (auto& v : per) {
    for (auto& r : v) merged.push_back(std::move(r));
  }
  return merged;
}

// Paired picks of every worker, each in a thread of its own (in rounds when a policy
// learns online); `stop(w)` is worker w's share. The pairs come back in time order: the
// k-th of every worker before any worker's (k+1)-th, the rounds' order.
std::vector<std::array<WorkerPick, 2>> run_paired_phase(std::vector<std::unique_ptr<Worker>>& workers,
                                                        const std::function<Worker::PairedStop(int)>& stop, int follow,
                                                        const std::vector<PickPlanner*>& planners,
                                                        const std::array<PlanOptions, 2>& plan,
                                                        const OutcomeModel& outcome, PhaseShared& shared) {
  const int n = static_cast<int>(workers.size());
  const std::unique_ptr<Rounds> rounds = rounds_for(planners, n);
  shared.rounds = rounds.get();
  std::vector<std::vector<std::array<WorkerPick, 2>>> per(workers.size());
  std::vector<std::thread> threads;
  for (int w = 0; w < n; ++w) {
    threads.emplace_back([&, w] {
      workers[static_cast<size_t>(w)]->run_paired(stop(w), follow, planners, plan, outcome, shared,
                                                  &per[static_cast<size_t>(w)]);
    });
  }
  for (auto& t : threads) t.join();
  shared.rounds = nullptr;
  std::vector<std::array<WorkerPick, 2>> merged;
  size_t longest = 0;
  for (const auto& v : per) longest = std::max(longest, v.size());
  for (size_t k = 0; k < longest; ++k) {
    for (auto& v : per) {
      if (k < v.size()) merged.push_back(std::move(v[k]));
    }
  }
  return merged;
}

// The phase's success rate and failure reasons over its attempts.
MaintenancePhase summarize_phase(const std::string& name, const std::vector<WorkerPick>& picks, double wall_s) {
  MaintenancePhase m;
  m.name = name;
  std::int64_t trials = 0, successes = 0;
  for (const WorkerPick& p : picks) {
    for (const ExperimentAttempt& a : p.summary) {
      ++trials;
      successes += a.success ? 1 : 0;
      if (!a.success) ++m.failure_reasons[to_string(a.reason)];
    }
  }
  m.picks = static_cast<int>(picks.size());
  m.stats = summarize_proportion(trials, successes, name);
  m.wall_s = wall_s;
  return m;
}

// Eq. (4) when defined (pooled proportion strictly between 0 and 1), else the default.
ZTest z_test_if_defined(const ProportionSummary& a, const ProportionSummary& b) {
  const std::int64_t n = a.trials + b.trials, k = a.successes + b.successes;
  if (a.trials == 0 || b.trials == 0 || k == 0 || k == n) return ZTest{};
  return two_proportion_z_test(a, b);
}

ClusteredZTest clustered_if_defined(const ArmCounts& a, const ArmCounts& b) {
  try {
    return clustered_z_test(a.clusters, b.clusters);
  } catch (const InputError&) {
    return ClusteredZTest{};  // fewer than two picks, or no variance: no test
  }
}

// An evaluation after step 4 on piles of its own: what it pairs and how its progress
// reads (pair_on_fresh_piles).
struct FreshPiles {
  std::uint64_t salt = 0;  // the workers are seeded with the run's seed ^ salt: new piles for every arm
  std::string label, other_label;  // ExperimentProgress's
  ExperimentPhase phase = ExperimentPhase::kBaseline;
  int total = 0;           // pairs, or with `attempts` set 1's attempts
  bool attempts = false;
  int follow = -1;         // the set whose result the pile moves on with; -1: a fair coin
};

// Paired picks (Worker::run_paired) of options.threads fresh workers, set k planned
// with planners[k] and plan[k].
std::vector<std::array<WorkerPick, 2>> pair_on_fresh_piles(const Cell& cell, const ObjectModel& object,
                                                           const ExperimentOptions& options, const FreshPiles& f,
                                                           const std::vector<PickPlanner*>& planners,
                                                           const std::array<PlanOptions, 2>& plan,
                                                           const OutcomeModel& outcome) {
  ExperimentOptions run = options;
  run.seed = options.seed ^ f.salt;
  const int n = options.threads;
  std::vector<std::unique_ptr<Worker>> workers;
  for (int w = 0; w < n; ++w) workers.push_back(std::make_unique<Worker>(cell, object, run, w));
  PhaseShared shared;
  shared.options = &options;
  shared.start = Clock::now();
  shared.progress.total = f.total;
  shared.progress.phase = f.phase;
  shared.label = f.label;
  shared.progress.other_label = f.other_label;
  const auto stop = [&](int w) {
    const int share = worker_share(f.total, n, w);
    return f.attempts ? Worker::PairedStop{0, share} : Worker::PairedStop{share, 0};
  };
  return run_paired_phase(workers, stop, f.follow, planners, plan, outcome, shared);
}

// The paired evaluation after step 4 on common random numbers, on fresh piles.
PairedEvaluation run_paired_evaluation(const Cell& cell, const ObjectModel& object, const ExperimentOptions& options,
                                       const std::vector<PickPlanner*>& planners, const OutcomeModel& outcome,
                                       const std::string& updated_set) {
  FreshPiles f;
  f.salt = 0x5DEECE66DULL;
  f.label = "paired picks";
  f.other_label = updated_set;
  f.phase = ExperimentPhase::kAb;
  f.total = options.paired_picks;
  const std::vector<std::array<WorkerPick, 2>> pairs =
      pair_on_fresh_piles(cell, object, options, f, planners, {options.plan, options.plan}, outcome);
  ArmCounts pb, pu;
  std::vector<std::pair<bool, bool>> pick_pairs;  // picked: the pick record's success (as ArmCounts counts it)
  for (const auto& pair : pairs) {
    pb.add(pair[0]);
    pu.add(pair[1]);
    pick_pairs.emplace_back(pair[0].record.success, pair[1].record.success);
  }
  PairedEvaluation e;
  e.per_pick = mcnemar_test(pick_pairs);
  e.baseline = pb.summary("baseline (paired)");
  e.updated = pu.summary(updated_set + " (paired)");
  return e;
}

// Learning in production: the online policy, from scratch on fresh piles, against the
// frozen baseline on common random numbers. Every pick is planned with both, both plans
// are decided on the same true pile with the same outcome draws, and the pile moves on
// with the online policy's result: it is what production runs, the baseline is what the
// cell would have done on the same pile. The policy learns from its own outcomes only.
OnlineEvaluation run_online_evaluation(const Cell& cell, const ObjectModel& object, const ExperimentOptions& options,
                                       const PickPlannerOptions& popts, const OutcomeModel& outcome) {
  PickPlannerOptions frozen_options = popts, online_options = popts;
  frozen_options.policy = "highest_priority";
  online_options.policy = options.online_policy;
  PickPlanner frozen(cell, {object}, frozen_options);
  PickPlanner online(cell, {object}, online_options);
  const std::vector<PickPlanner*> planners{&frozen, &online};
  const int attempts = options.online_attempts > 0 ? options.online_attempts : options.baseline_attempts;
  FreshPiles f;
  f.salt = 0x2545F4914F6CDD1DULL;
  f.label = "online " + options.online_policy;
  f.other_label = options.online_policy;
  f.total = attempts;
  f.attempts = true;
  f.follow = 1;
  const std::vector<std::array<WorkerPick, 2>> pairs =
      pair_on_fresh_piles(cell, object, options, f, planners, {options.plan, options.plan}, outcome);
  OnlineEvaluation ev;
  ev.policy = options.online_policy;
  ArmCounts fa, oa;
  std::vector<std::pair<bool, bool>> pick_pairs;
  std::int64_t difference = 0;  // online minus frozen successful picks so far
  // The picks after the online policy's first third of its attempts.
  std::int64_t late_pairs = 0, late_difference = 0;
  auto checkpoint = [&] {
    ev.gap.emplace_back(static_cast<int>(pick_pairs.size()), double(difference) / double(pick_pairs.size()));
  };
  for (const std::array<WorkerPick, 2>& pair : pairs) {
    fa.add(pair[0]);
    oa.add(pair[1]);
    const bool late = 3 * ev.attempts >= attempts;  // a third made before this pick
    ev.attempts += static_cast<int>(pair[1].summary.size());
    if (!had_a_part(pair[0].record) || !had_a_part(pair[1].record)) continue;
    pick_pairs.emplace_back(pair[0].record.success, pair[1].record.success);
    const int d = int(pair[1].record.success) - int(pair[0].record.success);
    difference += d;
    if (late) {
      ++late_pairs;
      late_difference += d;
    }
    if (pick_pairs.size() % 50 == 0) checkpoint();
  }
  if (pick_pairs.size() % 50 != 0) checkpoint();  // the last, unless it fell on one
  ev.frozen = fa.summary("baseline (frozen)");
  ev.online = oa.summary(options.online_policy);
  ev.z_per_attempt = z_test_if_defined(ev.frozen.per_attempt, ev.online.per_attempt);
  ev.z_per_pick = z_test_if_defined(ev.frozen.per_pick, ev.online.per_pick);
  if (!pick_pairs.empty()) ev.per_pick_paired = mcnemar_test(pick_pairs);
  ev.late_picks = static_cast<int>(late_pairs);
  if (late_pairs > 0) ev.late_gap = double(late_difference) / double(late_pairs);
  for (const auto& [k, g] : ev.gap) ev.worst_gap = std::min(ev.worst_gap, g);
  if (!ev.gap.empty()) ev.final_gap = ev.gap.back().second;
  return ev;
}

// The approach planning on common random numbers, on fresh piles: both arms plan with
// the baseline priorities and policy, set 0 on the straight lines alone.
ApproachComparison run_approach_comparison(const Cell& cell, const ObjectModel& object, const ExperimentOptions& options,
                                           const PickPlannerOptions& popts, const OutcomeModel& outcome) {
  PickPlanner straight(cell, {object}, popts), searched(cell, {object}, popts);
  PlanOptions straight_plan = options.plan;
  straight_plan.motion = options.plan.motion.straight_lines_only();
  FreshPiles f;
  f.salt = 0x9E3779B97F4A7C15ULL;
  f.label = "approach A/B";
  f.other_label = "searched";
  f.phase = ExperimentPhase::kAb;
  f.total = options.approach_ab_picks;
  const std::vector<std::array<WorkerPick, 2>> pairs =
      pair_on_fresh_piles(cell, object, options, f, {&straight, &searched}, {straight_plan, options.plan}, outcome);
  ApproachComparison c;
  ArmCounts sa, pa;
  std::vector<std::pair<bool, bool>> pick_pairs;
  const auto count_failures = [](const WorkerPick& pick, std::map<std::string, int>* failures) {
    for (const ExperimentAttempt& a : pick.summary) {
      if (!a.success) ++(*failures)[to_string(a.reason)];
    }
  };
  for (const auto& pair : pairs) {
    sa.add(pair[0]);
    pa.add(pair[1]);
    pick_pairs.emplace_back(pair[0].record.success, pair[1].record.success);
    count_failures(pair[0], &c.straight_failures);
    count_failures(pair[1], &c.searched_failures);
  }
  c.per_pick = mcnemar_test(pick_pairs);
  c.straight = sa.summary("straight lines");
  c.searched = pa.summary("searched");
  c.z_per_pick = z_test_if_defined(c.straight.per_pick, c.searched.per_pick);
  c.z_per_attempt = z_test_if_defined(c.straight.per_attempt, c.searched.per_attempt);
  return c;
}

void pose_difference(const Pose& a, const Pose& b, double* translation_mm, double* rotation_deg) {
  *translation_mm = (a.translation() - b.translation()).norm() * 1000.0;
  *rotation_deg = Eigen::AngleAxisd(a.rotation().transpose() * b.rotation()).angle() * 180.0 / M_PI;
}

std::string utc_now() {
  char buf[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return buf;
}

// Step 3: Eq. (3) over the learning batch's counts (and per pose class from its
// records when asked); the batch's success into the result.
LearningResult learn_step3(const ObjectModel& object, const ExperimentOptions& options,
                           const std::vector<GraspOutcomeCount>& counts, const std::vector<AttemptRecord>& batch,
                           const std::string& source, ExperimentResult* result) {
  std::int64_t trials = 0, successes = 0;
  for (const GraspOutcomeCount& c : counts) {
    trials += c.trials;
    successes += c.successes;
  }
  LearningOptions lopts;
  lopts.n_crit = options.n_crit;
  lopts.levels = options.levels;
  lopts.fallback = options.fallback;
  lopts.source_log = source;
  std::vector<GraspClassCount> per_class;
  if (options.per_class) per_class = class_counts(batch);
  LearningResult learned = learn_priorities(object.grasps, counts, lopts, options.per_class ? &per_class : nullptr);
  result->updated = learned.updated;
  result->learning_batch = summarize_proportion(trials, successes, "learning batch");
  return learned;
}

// The step-2 records of the whole run in the store: waits until every shard's are in
// (the run's step-2 attempt count), then returns their counts and, for per-class
// learning, the records.
std::vector<GraspOutcomeCount> run_step2_from_store(const ExperienceLog& log, const ExperimentOptions& options,
                                                    PhaseShared& shared, std::vector<AttemptRecord>* batch) {
  AttemptFilter step2;
  step2.run = options.run + "/step2";
  const auto t0 = Clock::now();
  for (;;) {
    const std::int64_t have = log.count(step2);
    if (have == options.baseline_attempts) break;
    if (have > options.baseline_attempts) {
      throw InputError(log.path(), "run '" + options.run + "'",
                       "the store holds " + std::to_string(have) + " step-2 attempts of this run, more than its " +
                           std::to_string(options.baseline_attempts) +
                           ": another experiment was run under the same run id");
    }
    const double waited = std::chrono::duration<double>(Clock::now() - t0).count();
    if (waited > options.shard_wait_s) {
      throw InputError(log.path(), "run '" + options.run + "'",
                       "waited " + std::to_string(static_cast<int>(waited)) + " s for the other shards' step 2: the store holds " +
                           std::to_string(have) + " of its " + std::to_string(options.baseline_attempts) + " attempts");
    }
    if (options.progress) {
      ExperimentProgress p = shared.progress;
      p.label = "waiting for the other shards' step 2 (" + std::to_string(have) + " of " +
                std::to_string(options.baseline_attempts) + " attempts in the store)";
      p.elapsed_s = std::chrono::duration<double>(Clock::now() - shared.start).count();
      options.progress(p);
    }
    // Polls often at first, then every 5 s: a hundred waiting shards stay light on the store.
    std::this_thread::sleep_for(std::chrono::duration<double>(std::min(5.0, 0.2 + waited / 20)));
  }
  if (options.per_class) log.for_each_attempt(step2, [&](const AttemptRecord& a) { batch->push_back(a); });
  return log.outcome_counts(step2);
}

// Steps 2 and 4's picks (in worker order, step 2 first) into the result: the attempts,
// the arms and their comparison, the failure reasons and the stage times. A shard's
// own picks may leave an arm empty (its comparison stays undefined); the whole run's
// may not.
void summarize_picks(const std::vector<WorkerPick>& picks, bool whole_run, ExperimentResult* result) {
  std::vector<bool> ab_outcomes;
  ArmCounts base_arm, updated_arm;
  int pick_index = 0;
  for (const WorkerPick& p : picks) {
    if (p.phase == ExperimentPhase::kAb) {
      (p.record.priority_set == result->baseline.priority_set ? base_arm : updated_arm).add(p);
    }
    for (const ExperimentAttempt& s : p.summary) {
      ExperimentAttempt a = s;
      a.index = static_cast<int>(result->attempts.size());
      a.pick = pick_index;
      result->attempts.push_back(a);
      if (!s.success) ++result->failure_reasons[to_string(s.reason)];
      if (s.phase == ExperimentPhase::kAb) ab_outcomes.push_back(s.success);
    }
    if (!result->merged) {
      StageTimes& t = result->timings;
      t.pile_ms.push_back(p.pile_ms);
      t.scan_ms.push_back(p.scan_ms);
      t.estimate_ms.push_back(p.estimate_ms);
      t.map_ms.push_back(p.plan.map_ms);
      t.filter_ms.push_back(p.plan.filter_ms);
      t.plan_ms.push_back(p.plan.plan_ms);
      t.validate_ms.push_back(p.plan.validate_ms);
      t.outcome_ms.push_back(p.outcome_ms);
      t.total_ms.push_back(p.total_ms);
      t.state_checks.push_back(static_cast<double>(p.state_checks));
    }
    ++pick_index;
  }
  result->picks = pick_index;
  if (whole_run && (base_arm.attempts == 0 || updated_arm.attempts == 0)) {
    throw InputError("experiment", "ab_attempts", "too few A/B attempts: one priority set was never used");
  }
  result->baseline_arm = base_arm.summary("baseline");
  result->updated_arm = updated_arm.summary(result->updated.priority_set);
  result->baseline_stats = result->baseline_arm.per_attempt;
  result->updated_stats = result->updated_arm.per_attempt;
  result->z_test = z_test_if_defined(result->baseline_stats, result->updated_stats);
  const int lags = std::min<int>(10, static_cast<int>(ab_outcomes.size()) - 1);
  if (lags >= 1) result->autocorrelation = ljung_box(ab_outcomes, lags);
  result->z_per_pick = z_test_if_defined(result->baseline_arm.per_pick, result->updated_arm.per_pick);
  result->z_per_executed = z_test_if_defined(result->baseline_arm.per_executed, result->updated_arm.per_executed);
  result->clustered = clustered_if_defined(base_arm, updated_arm);
}

// What run_experiment and merge_experiment both start from.
ExperimentResult new_result(const ObjectModel& object, const Cell& cell, const ExperimentOptions& options) {
  ExperimentResult result;
  result.cell = cell.name;
  result.object = object.name;
  result.policy = options.policy;
  result.seed = options.seed;
  result.n_crit = options.n_crit;
  result.fallback = to_string(options.fallback);
  result.baseline = object.grasps;
  result.run = options.run;
  result.shard = options.shard;
  result.shards = options.shards;
  return result;
}

// A run value "<run>/step<2|4>/shard<K>of<N>" split; false when it is not one.
bool parse_shard_run(const std::string& value, const std::string& run, int* step, int* shard, int* shards) {
  if (value.compare(0, run.size() + 1, run + "/") != 0) return false;
  const std::string rest = value.substr(run.size() + 1);
  char tail = 0;
  return std::sscanf(rest.c_str(), "step%d/shard%dof%d%c", step, shard, shards, &tail) == 3 &&
         (*step == 2 || *step == 4) && value == shard_run_value(run, *step, *shard, *shards);
}

// The true mount for `move` on a cell with a hand-mounted sensor.
Pose moved_mount(const Cell& cell, const SensorMove& move, const char* source) {
  if (cell.sensor.calibration.mount != SensorMount::Hand) {
    throw InputError(source, "sensor_move", "cell '" + cell.name + "' has no hand-mounted sensor to move");
  }
  return cell.sensor.calibration.sensor_pose * move.pose();
}

}  // namespace

PlanOptions experiment_plan_options() {
  PlanOptions p;
  p.check_budget = 60000;
  p.grasp_check_budget = 15000;
  p.budget_ms = 10000;
  p.grasp_budget_ms = 2500;
  return p;
}

Pose SensorMove::pose() const {
  constexpr double kDeg = M_PI / 180.0;
  Pose p = Pose::Identity();
  p.linear() = (Eigen::AngleAxisd(tilt_deg.z() * kDeg, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(tilt_deg.y() * kDeg, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(tilt_deg.x() * kDeg, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  p.translation() = shift_mm * 1e-3;
  return p;
}

SensorMove parse_sensor_move(const std::string& text, const std::string& source) {
  const std::string want = "expected \"dx_mm,dy_mm,dz_mm,rx_deg,ry_deg,rz_deg\" (six numbers), got '" + text + "'";
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    size_t used = 0;
    double x = 0;
    try {
      x = std::stod(item, &used);
    } catch (const std::exception&) {
      throw InputError(source, "", want);
    }
    while (used < item.size() && std::isspace(static_cast<unsigned char>(item[used]))) ++used;
    if (used != item.size() || !std::isfinite(x)) throw InputError(source, "", want);
    v.push_back(x);
  }
  if (v.size() != 6 || (!text.empty() && text.back() == ',')) throw InputError(source, "", want);
  SensorMove m;
  m.shift_mm = Eigen::Vector3d(v[0], v[1], v[2]);
  m.tilt_deg = Eigen::Vector3d(v[3], v[4], v[5]);
  if (m.shift_mm.cwiseAbs().maxCoeff() > 100) throw InputError(source, "", "shifts must be within 100 mm, got '" + text + "'");
  if (m.tilt_deg.cwiseAbs().maxCoeff() > 30) throw InputError(source, "", "tilts must be within 30 degrees, got '" + text + "'");
  return m;
}

void ExperimentOptions::validate() const {
  if (baseline_attempts < -1 || baseline_attempts == 0) {
    throw InputError("experiment options", "baseline_attempts", "must be positive");
  }
  if (ab_attempts < -1 || ab_attempts == 0) throw InputError("experiment options", "ab_attempts", "must be positive");
  if (!(n_crit > 0)) throw InputError("experiment options", "n_crit", "must be > 0");
  if (threads < 1 || threads > 64) throw InputError("experiment options", "threads", "must be in [1, 64]");
  if (shards < 1 || shards > 100000) throw InputError("experiment options", "shards", "must be in [1, 100000]");
  if (shard < 0 || shard >= shards) {
    throw InputError("experiment options", "shard", "must be in [0, shards - 1] (shards are numbered from 0)");
  }
  if (shards > 1 && run.empty()) throw InputError("experiment options", "run", "a sharded run needs a run id");
  if (shards > 1 && selection_policy_learns_online(policy)) {
    // Its posterior learns from every pick of the process's workers (in rounds), so a
    // shard's picks would depend on its own workers only, not on the whole run's.
    throw InputError("experiment options", "policy",
                     policy + " learns online across the workers of one process, which shards cannot reproduce: "
                     "run it unsharded");
  }
  if (shards > 1 && (paired_picks != 0 || !online_policy.empty() || approach_ab_picks != 0)) {
    throw InputError("experiment options",
                     paired_picks != 0 ? "paired_picks" : !online_policy.empty() ? "online_policy" : "approach_ab_picks",
                     "the paired, online and approach evaluations are not logged, so a sharded run cannot merge "
                     "them: run them unsharded");
  }
  if (!(shard_wait_s >= 0)) throw InputError("experiment options", "shard_wait_s", "must be >= 0");
  if (levels < 0) throw InputError("experiment options", "levels", "must be >= 0");
  if (paired_picks < -1) throw InputError("experiment options", "paired_picks", "must be >= 0 (or -1: automatic)");
  if (approach_ab_picks < 0) throw InputError("experiment options", "approach_ab_picks", "must be >= 0");
  if (!online_policy.empty()) {
    const std::vector<std::string> names = selection_policy_names();
    if (std::find(names.begin(), names.end(), online_policy) == names.end()) {
      throw InputError("experiment options", "online_policy", "unknown selection policy '" + online_policy + "'");
    }
    if (online_policy == "highest_priority") {
      throw InputError("experiment options", "online_policy",
                       "highest_priority is the frozen baseline the online policy is compared with");
    }
  }
  if (online_attempts < -1 || online_attempts == 0) {
    throw InputError("experiment options", "online_attempts", "must be positive (or -1: as many as step 2)");
  }
  if (!sensor_move.shift_mm.allFinite() || !sensor_move.tilt_deg.allFinite()) {
    throw InputError("experiment options", "sensor_move", "must be finite");
  }
  if (!sensor_move.is_zero() && scanner.true_flange_from_sensor) {
    throw InputError("experiment options", "sensor_move",
                     "give either sensor_move or scanner.true_flange_from_sensor, not both");
  }
}

void MaintenanceOptions::validate() const {
  if (attempts < 1 || attempts > 1000000) throw InputError("maintenance options", "attempts", "must be in [1, 1000000]");
  if (!sensor_move.shift_mm.allFinite() || !sensor_move.tilt_deg.allFinite()) {
    throw InputError("maintenance options", "sensor_move", "must be finite");
  }
  routine.validate();
  if (scans < 1 || scans > 100000) throw InputError("maintenance options", "scans", "must be in [1, 100000]");
  if (watch_scans < 0 || watch_scans > 1000000) {
    throw InputError("maintenance options", "watch_scans", "must be in [0, 1000000]");
  }
}

int paper_platform(const Cell& cell) {
  for (int k : {1, 2}) {
    const std::string name = "platform" + std::to_string(k);
    if (cell.name == name || cell.name.rfind(name + "_", 0) == 0) return k;
  }
  return 0;
}

void apply_paper_defaults(const Cell& cell, ExperimentOptions* o) {
  const bool p1 = paper_platform(cell) == 1, p2 = paper_platform(cell) == 2;
  if (o->baseline_attempts < 0) o->baseline_attempts = p1 ? 1029 : p2 ? 3063 : 1000;
  if (o->ab_attempts < 0) o->ab_attempts = p1 ? 918 : p2 ? 2256 : 1000;
  if (o->paired_picks < 0) o->paired_picks = std::min(400, o->ab_attempts / 2);
}

std::string shard_run_value(const std::string& run, int step, int shard, int shards) {
  return run + "/step" + std::to_string(step) + "/shard" + std::to_string(shard) + "of" + std::to_string(shards);
}

ExperimentResult run_experiment(const Cell& cell, const ObjectModel& object, const ExperimentOptions& given,
                                ExperienceLog* log) {
  ExperimentOptions options = given;
  apply_paper_defaults(cell, &options);
  options.validate();
  if (options.shards > 1 && log == nullptr) {
    throw InputError("experiment options", "shards", "a sharded run needs a log the shards share");
  }
  if (!options.sensor_move.is_zero()) {
    options.scanner.true_flange_from_sensor = moved_mount(cell, options.sensor_move, "experiment options");
  }
  const auto t_start = Clock::now();
  ExperimentResult result = new_result(object, cell, options);

  PickPlannerOptions popts = options.planner;
  popts.policy = options.policy;
  // A policy that re-learns in production (relearn) updates as step 3 does.
  popts.policy_options.relearn.n_crit = options.n_crit;
  popts.policy_options.relearn.levels = options.levels;
  popts.policy_options.relearn.fallback = options.fallback;
  PickPlanner baseline_planner(cell, {object}, popts);
  const RobotBodies& robot = baseline_planner.robot();
  const OutcomeModel outcome(cell, robot, object, options.outcome);

  // This process's workers: all of an unsharded run's, or one shard's share of the run's.
  const int first_worker = options.shard * options.threads, total_workers = options.shards * options.threads;
  std::vector<std::unique_ptr<Worker>> workers;
  for (int w = 0; w < options.threads; ++w) {
    workers.push_back(std::make_unique<Worker>(cell, object, options, first_worker + w));
  }

  PhaseShared shared;
  shared.log = log;
  shared.options = &options;
  shared.start = t_start;
  shared.progress.total = shard_share(options.baseline_attempts, options.shard, options.threads, options.shards) +
                          shard_share(options.ab_attempts, options.shard, options.threads, options.shards);
  const auto run_value = [&](int step) {
    return options.run.empty() ? std::string() : shard_run_value(options.run, step, options.shard, options.shards);
  };

  // Step 2: the learning batch with the baseline priorities.
  shared.progress.phase = ExperimentPhase::kBaseline;
  shared.run = run_value(2);
  std::vector<WorkerPick> picks = run_phase(workers, options.baseline_attempts, ExperimentPhase::kBaseline,
                                            {&baseline_planner}, outcome, shared, first_worker, total_workers);

  // Step 3: Eq. (3) over the batch: this process's picks, or a shard's run's in the store.
  std::vector<GraspOutcomeCount> counts;
  std::vector<AttemptRecord> batch;
  if (options.shards > 1) {
    counts = run_step2_from_store(*log, options, shared, &batch);
  } else {
    std::map<std::string, GraspOutcomeCount> by_grasp;
    for (const WorkerPick& p : picks) {
      for (const AttemptRecord& a : p.attempts) {
        GraspOutcomeCount& c = by_grasp[a.grasp_id];
        c.grasp_id = a.grasp_id;
        ++c.trials;
        c.successes += a.success ? 1 : 0;
      }
      if (options.per_class) batch.insert(batch.end(), p.attempts.begin(), p.attempts.end());
    }
    for (auto& [id, c] : by_grasp) counts.push_back(c);
  }
  const LearningResult learned =
      learn_step3(object, options, counts, batch, log != nullptr ? log->path() : "experiment", &result);

  // Step 4: interleaved A/B.
  ObjectModel updated_object = object;
  updated_object.grasps = learned.updated;
  PickPlanner updated_planner(cell, {updated_object}, popts);
  shared.progress.phase = ExperimentPhase::kAb;
  shared.progress.baseline_trials = shared.progress.baseline_successes = 0;
  shared.run = run_value(4);
  // One hidden truth judges both arms: the outcome model of the grasps, whatever their
  // priorities.
  std::vector<WorkerPick> ab = run_phase(workers, options.ab_attempts, ExperimentPhase::kAb,
                                         {&baseline_planner, &updated_planner}, outcome, shared, first_worker,
                                         total_workers);
  for (auto& p : ab) picks.push_back(std::move(p));

  summarize_picks(picks, /*whole_run=*/options.shards == 1, &result);
  if (options.paired_picks > 0) {
    result.paired = run_paired_evaluation(cell, object, options, {&baseline_planner, &updated_planner}, outcome,
                                          result.updated.priority_set);
  }
  if (!options.online_policy.empty()) result.online = run_online_evaluation(cell, object, options, popts, outcome);
  if (options.approach_ab_picks > 0) {
    result.approach_ab = run_approach_comparison(cell, object, options, popts, outcome);
  }
  result.wall_s = std::chrono::duration<double>(Clock::now() - t_start).count();
  return result;
}

ExperimentResult merge_experiment(const Cell& cell, const ObjectModel& object, const ExperimentOptions& given,
                                  const ExperienceLog& log) {
  ExperimentOptions options = given;
  options.paired_picks = 0;  // not logged: not part of a merged run
  options.online_policy.clear();
  options.approach_ab_picks = 0;
  apply_paper_defaults(cell, &options);
  options.shard = 0;
  options.validate();
  if (options.run.empty()) throw InputError("experiment options", "run", "merging needs the run id of the shards");
  const auto t_start = Clock::now();
  ExperimentResult result = new_result(object, cell, options);
  result.merged = true;
  const std::string& source = log.path();
  const int total_workers = options.shards * options.threads;

  // The run's picks, keyed by (step, worker, scan count): the order one process running
  // every worker merges them in.
  struct Placed {
    int step = 0, shard = 0, worker = 0, scan = 0;
    WorkerPick pick;
  };
  std::vector<Placed> placed;
  AttemptFilter of_run;
  of_run.run = options.run;
  // The attempts first, then the picks: a pick and its attempts are stored in one
  // transaction, so while shards still write, every attempt read has its pick in the
  // second read, and a pick stored in between shows as one whose attempts are missing
  // (the run is not complete yet) rather than as damage.
  std::map<std::int64_t, std::vector<ExperimentAttempt>> attempts_of;  // pick id -> attempts in order
  log.for_each_attempt(of_run, [&](const AttemptRecord& a) {
    attempts_of[a.pick_id].push_back(summarize_attempt(a, ExperimentPhase::kBaseline, false));
  });
  log.for_each_pick(of_run, [&](const PickRecord& p) {
    Placed x;
    const std::string where = "pick " + std::to_string(p.id);
    int shards = 0;
    if (!parse_shard_run(p.run, options.run, &x.step, &x.shard, &shards) || shards != options.shards) {
      throw InputError(source, where,
                       "run '" + p.run + "' is not a step of run '" + options.run + "' in " +
                           std::to_string(options.shards) + " shards (was the run made with another --shards?)");
    }
    char tail = 0;
    if (std::sscanf(p.scan.c_str(), "worker%d/%d%c", &x.worker, &x.scan, &tail) != 2 ||
        x.worker / options.threads != x.shard || x.worker >= total_workers) {
      throw InputError(source, where,
                       "scan '" + p.scan + "' is not a scan of a worker of shard " + std::to_string(x.shard) + " with " +
                           std::to_string(options.threads) + " threads (was the run made with another --threads?)");
    }
    x.pick.phase = x.step == 2 ? ExperimentPhase::kBaseline : ExperimentPhase::kAb;
    x.pick.record = p;
    const auto it = attempts_of.find(p.id);
    if (it != attempts_of.end()) {
      x.pick.summary = std::move(it->second);
      attempts_of.erase(it);
      for (ExperimentAttempt& s : x.pick.summary) s.phase = x.pick.phase;
    }
    placed.push_back(std::move(x));
  });
  if (!attempts_of.empty()) {
    throw InputError(source, "run '" + options.run + "'",
                     std::to_string(attempts_of.size()) + " of its picks' attempts have no pick of the run (pick id " +
                         std::to_string(attempts_of.begin()->first) + "): the store is damaged");
  }
  if (placed.empty()) {
    throw InputError(source, "run '" + options.run + "'",
                     "the store holds no records of this run; the run id (printed by every shard) hashes the "
                     "experiment's options, --shards and --threads: give the merge the shards' own");
  }

  // Complete? Every shard's share of both steps (a pick whose attempts are not all in
  // the store is still being written).
  std::map<std::pair<int, int>, std::int64_t> have;  // (step, shard) -> attempts
  for (Placed& x : placed) {
    if (static_cast<int>(x.pick.summary.size()) != x.pick.record.attempts) continue;
    // The executed grasp is a pick's last attempt (PickPlan::executed_attempt).
    if (x.pick.record.executed && !x.pick.summary.empty()) x.pick.summary.back().executed = true;
    have[{x.step, x.shard}] += x.pick.record.attempts;
  }
  std::string short_shards;
  for (int step : {2, 4}) {
    const int attempts = step == 2 ? options.baseline_attempts : options.ab_attempts;
    for (int k = 0; k < options.shards; ++k) {
      const std::int64_t want = shard_share(attempts, k, options.threads, options.shards);
      const std::int64_t got = have.count({step, k}) ? have[{step, k}] : 0;
      if (got != want) {
        short_shards += (short_shards.empty() ? "" : ", ") + std::string("shard ") + std::to_string(k) + " step " +
                        std::to_string(step) + " holds " + std::to_string(got) + " of " + std::to_string(want);
      }
    }
  }
  if (!short_shards.empty()) {
    throw InputError(source, "run '" + options.run + "'",
                     "the run is not complete in the store (" + short_shards +
                         " attempts): wait for the shards still running, or run the missing ones again (a "
                         "re-run stores nothing twice)");
  }
  std::sort(placed.begin(), placed.end(), [](const Placed& a, const Placed& b) {
    return std::tie(a.step, a.worker, a.scan) < std::tie(b.step, b.worker, b.scan);
  });

  // Step 3 again, from the store's step-2 counts (what every shard learned from).
  PhaseShared shared;
  shared.options = &options;
  shared.start = t_start;
  std::vector<AttemptRecord> batch;
  options.shard_wait_s = 0;
  learn_step3(object, options, run_step2_from_store(log, options, shared, &batch), batch, source, &result);

  std::vector<WorkerPick> picks;
  picks.reserve(placed.size());
  for (Placed& x : placed) picks.push_back(std::move(x.pick));
  summarize_picks(picks, /*whole_run=*/true, &result);
  result.wall_s = std::chrono::duration<double>(Clock::now() - t_start).count();
  return result;
}

const char* to_string(RecalibrationMethod method) {
  return method == RecalibrationMethod::kScans ? "scans" : "target";
}

RecalibrationMethod recalibration_method_from_string(const std::string& name) {
  if (name == "target") return RecalibrationMethod::kTarget;
  if (name == "scans") return RecalibrationMethod::kScans;
  throw InputError("--method", "", "must be 'target' or 'scans', got '" + name + "'");
}

namespace {

// Step 3 without a target: production scans of the experiment's piles by the moved
// sensor (a part picked between scans), the bin registered in each and the mount solved
// (scene/scan_calibration.h); and the drift watch over watch_scans of the unmoved sensor,
// then the moved sensor's scans until it flags.
void recalibrate_from_scans(const Cell& cell, const ObjectModel& object, const ExperimentOptions& options,
                            const MaintenanceOptions& mo, MaintenanceResult* result) {
  PileSimulator pile(cell, {&object}, options.pile, options.seed * 7919ULL + 11);
  pile.fill();
  ScannerOptions unmoved_options = options.scanner;
  unmoved_options.true_flange_from_sensor.reset();
  ScannerOptions moved_options = options.scanner;
  moved_options.true_flange_from_sensor = result->true_flange_from_sensor;
  const SimulatedScanner unmoved(cell, unmoved_options);
  const SimulatedScanner moved(cell, moved_options);
  std::mt19937_64 rng(options.seed * 104729ULL + 3);
  const auto next_scan = [&](const SimulatedScanner& scanner) {
    Scan s = scanner.scan(pile, rng).scan;
    if (!pile.parts().empty()) pile.remove(pile.parts().front().id);
    return s;
  };
  DriftWatch watch(cell.bin, cell.static_geometry, cell.sensor.calibration.sensor_pose);
  for (int k = 0; k < mo.watch_scans; ++k) {
    if (watch.add(next_scan(unmoved), "quiet" + std::to_string(k)).moved) ++result->watch_false_alarms;
  }
  result->watch_quiet_scans = mo.watch_scans;
  std::vector<Scan> scans;
  std::vector<std::string> ids;
  for (int k = 0; k < mo.scans; ++k) {
    scans.push_back(next_scan(moved));
    ids.push_back("scan" + std::to_string(k + 1));
    const DriftCheck c = watch.add(scans.back(), ids.back());
    if (c.moved && result->watch_flagged_after < 0) {
      result->watch_flagged_after = k + 1;
      result->watch_sentence = c.sentence;
    }
  }
  const ScanCalibrationResult r =
      calibrate_from_scans(scans, ids, cell.bin, cell.static_geometry, cell.sensor.calibration.sensor_pose);
  result->scans = r.scans;
  result->scans_used = r.scans_used;
  result->base_from_target = cell.bin.base_from_bin;
  result->calibration = r.calibration;
}

}  // namespace

MaintenanceResult run_maintenance(const Cell& cell, const ObjectModel& object, const ExperimentOptions& given,
                                  const MaintenanceOptions& mo) {
  ExperimentOptions options = given;
  options.baseline_attempts = options.ab_attempts = mo.attempts;  // unused; keeps validate() happy
  options.validate();
  mo.validate();
  if (!options.sensor_move.is_zero() || options.scanner.true_flange_from_sensor) {
    throw InputError("experiment options", "sensor_move",
                     "a maintenance run starts with the correct mount: give the move in the maintenance options");
  }
  const auto t_start = Clock::now();

  MaintenanceResult result;
  result.cell = cell.name;
  result.object = object.name;
  result.policy = options.policy;
  result.seed = options.seed;
  result.file_flange_from_sensor = cell.sensor.calibration.sensor_pose;
  result.true_flange_from_sensor = moved_mount(cell, mo.sensor_move, "maintenance options");
  pose_difference(result.file_flange_from_sensor, result.true_flange_from_sensor, &result.moved_translation_mm,
                  &result.moved_rotation_deg);

  PickPlannerOptions popts = options.planner;
  popts.policy = options.policy;
  PickPlanner file_planner(cell, {object}, popts);
  const OutcomeModel outcome(cell, file_planner.robot(), object, options.outcome);

  PhaseShared shared;
  shared.options = &options;
  shared.start = t_start;
  shared.progress.total = 4 * mo.attempts;
  // Every phase starts from the same seeded piles and random streams (common random
  // numbers), so the phases differ by the sensor mount and the file alone.
  auto run = [&](const char* name, PickPlanner& planner, const ScannerOptions& scanner) {
    const auto t0 = Clock::now();
    ExperimentOptions phase_options = options;
    phase_options.scanner = scanner;
    std::vector<std::unique_ptr<Worker>> workers;
    for (int w = 0; w < options.threads; ++w) workers.push_back(std::make_unique<Worker>(cell, object, phase_options, w));
    shared.label = name;
    shared.progress.baseline_trials = shared.progress.baseline_successes = 0;
    shared.progress.updated_trials = shared.progress.updated_successes = 0;
    const std::vector<WorkerPick> picks =
        run_phase(workers, mo.attempts, ExperimentPhase::kBaseline, {&planner}, outcome, shared);
    return summarize_phase(name, picks, std::chrono::duration<double>(Clock::now() - t0).count());
  };

  // 1. The correct file.
  result.before = run("before", file_planner, options.scanner);

  // 2. Maintenance moved the sensor; the cell still plans with its file.
  ScannerOptions moved_scanner = options.scanner;
  moved_scanner.true_flange_from_sensor = result.true_flange_from_sensor;
  result.moved = run("moved", file_planner, moved_scanner);

  // 3. Recalibration of the moved sensor: the calibration routine with a target, or the
  //    production scans the cell takes anyway.
  const auto t_routine = Clock::now();
  result.method = to_string(mo.method);
  if (mo.method == RecalibrationMethod::kScans) {
    recalibrate_from_scans(cell, object, options, mo, &result);
  } else {
    const CalibrationRoutineResult routine = run_calibration_routine(cell, result.true_flange_from_sensor, mo.routine);
    result.base_from_target = routine.base_from_target;
    result.stations = static_cast<int>(routine.stations.size());
    result.candidates = routine.candidates;
    result.routine_outlier_ids = routine.outlier_ids;
    if (!mo.poses_path.empty()) write_pose_log(routine.samples, mo.poses_path);
    HandEyeOptions solver;
    // The stated noise: the measurement's, plus what the flange's reporting error does to
    // the predicted target pose (its rotation swings the target by the viewing distance).
    const double lever_m = mo.routine.max_distance_m;
    const double r_deg = std::max(0.01, std::hypot(mo.routine.rotation_noise_deg, mo.routine.robot_rotation_noise_deg));
    const double t_mm = std::max(0.05, std::hypot(mo.routine.translation_noise_mm, mo.routine.robot_translation_noise_mm,
                                                  mo.routine.robot_rotation_noise_deg * M_PI / 180.0 * lever_m * 1000.0));
    solver.rotation_noise_deg = Eigen::Vector3d::Constant(r_deg);
    solver.translation_noise_mm = Eigen::Vector3d::Constant(t_mm);
    solver.refit_without_outliers = true;
    result.calibration = calibrate_hand_eye(routine.samples, SensorMount::Hand, solver);
  }
  result.routine_s = std::chrono::duration<double>(Clock::now() - t_routine).count();

  if (result.calibration.status == HandEyeStatus::Solved) {
    result.recalibrated_flange_from_sensor = result.calibration.sensor_pose;
    pose_difference(result.recalibrated_flange_from_sensor, result.true_flange_from_sensor,
                    &result.error_translation_mm, &result.error_rotation_deg);
    Cell recalibrated = cell;
    SensorCalibration& c = recalibrated.sensor.calibration;
    c.mount = SensorMount::Hand;
    c.sensor_pose = result.calibration.sensor_pose;
    c.target_pose = result.calibration.target_pose;
    const bool scans = mo.method == RecalibrationMethod::kScans;
    c.method = scans ? "bin-registration ceres-se3" : "ceres-se3";
    c.source = scans ? "simulated production scans"
                     : (mo.poses_path.empty() ? "simulated calibration routine" : mo.poses_path);
    c.date = mo.date.empty() ? utc_now() : mo.date;
    c.figures.clear();
    c.figures[scans ? "scans" : "poses"] = static_cast<double>(scans ? result.scans : result.stations);
    c.figures["poses_used"] = result.calibration.poses_used;
    c.figures["outliers"] = static_cast<double>(result.calibration.outlier_ids.size());
    c.figures["residual_rms_rotation_deg"] = result.calibration.stats.rms_rotation_deg;
    c.figures["residual_rms_translation_mm"] = result.calibration.stats.rms_translation_mm;
    c.figures["residual_scale"] = result.calibration.residual_scale;
    if (!mo.calibration_path.empty()) {
      save_sensor_calibration(c, mo.calibration_path);
      recalibrated.sensor.calibration_path = mo.calibration_path;
    }
    // 4. Planning with the new file.
    PickPlanner recalibrated_planner(recalibrated, {object}, popts);
    result.recalibrated = run("recalibrated", recalibrated_planner, moved_scanner);
  } else {
    result.recalibrated.name = "recalibrated";
  }

  // 5. The reference of a recalibration: the moved sensor with its exact mount in the
  //    file. Same viewpoint as phases 2 and 4, so the gap to phase 4 is the recalibration's
  //    error alone (phase 1 sees the piles from elsewhere).
  Cell exact = cell;
  exact.sensor.calibration.sensor_pose = result.true_flange_from_sensor;
  PickPlanner exact_planner(exact, {object}, popts);
  result.exact = run("exact", exact_planner, moved_scanner);

  result.drop = z_test_if_defined(result.moved.stats, result.before.stats);
  result.recovery = z_test_if_defined(result.moved.stats, result.recalibrated.stats);
  result.residual = z_test_if_defined(result.before.stats, result.recalibrated.stats);
  result.gap = z_test_if_defined(result.exact.stats, result.recalibrated.stats);
  result.wall_s = std::chrono::duration<double>(Clock::now() - t_start).count();
  return result;
}

}  // namespace binpick
