// Benchmarks of the learning layer, each next to a baseline measured in the same run:
//  - recording attempts durably (one transaction, one fsync each, as a cell does) and in
//    batches; baseline: the same INSERT through the raw SQLite API;
//  - learning (Eq. 1 and 3 + re-ranking) over a log of 10^6 attempts (target <= 1 s);
//    baseline: SQLite's own GROUP BY over the same file;
//  - grasp selection over Omega(p) = 263 grasps, platform 2's set (target <= 5 us per
//    choice); baseline: sorting 263 (priority, index) pairs.
// Run with --benchmark_repetitions=5 --benchmark_report_aggregates_only=true for medians.
#include <benchmark/benchmark.h>
#include <sqlite3.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include "binpick/learning/estimators.h"
#include "binpick/learning/experience_log.h"
#include "binpick/learning/selection_policy.h"
#include "binpick/learning/statistics.h"
#include "learning/random.h"

namespace {

using namespace binpick;

constexpr int kGrasps = 263;

std::string temp_dir() {
  static const std::string dir = [] {
    char tmpl[] = "/tmp/binpick_bench_XXXXXX";
    const char* d = ::mkdtemp(tmpl);
    std::string path = d ? d : "/tmp";
    static std::string cleanup;
    cleanup = "rm -rf '" + path + "'";
    std::atexit([] {
      if (std::system(cleanup.c_str()) != 0) std::fprintf(stderr, "could not clean up\n");
    });
    return path;
  }();
  return dir;
}

GraspDatabase make_db() {
  GraspDatabase db;
  db.object = "sheet";
  db.priority_levels = 3;
  for (int i = 0; i < kGrasps; ++i) {
    Grasp g;
    char id[16];
    std::snprintf(id, sizeof id, "g%03d", i);
    g.id = id;
    g.tool = "suction";
    g.priority = 1 + i % 3;
    db.grasps.push_back(g);
  }
  return db;
}

AttemptRecord make_attempt(std::mt19937_64& rng, int k) {
  AttemptRecord a;
  a.time = "2026-03-01T12:00:00.000Z";
  a.cell = "cell2";
  a.object = "sheet";
  const int g = static_cast<int>(rng() % kGrasps);
  char id[16];
  std::snprintf(id, sizeof id, "g%03d", g);
  a.grasp_id = id;
  for (int c = 0; c < 5; ++c) {
    std::snprintf(id, sizeof id, "g%03d", (g + 17 * c) % kGrasps);
    a.candidates.push_back({id, 1 + c % 3});
  }
  a.success = rng() % 100 < 80;
  a.failure_reason = a.success ? FailureReason::None : FailureReason::NoSeal;
  a.policy = "highest_priority";
  a.priority_set = k % 2 ? "updated-1" : "baseline";
  a.planning_status = a.success ? "solved" : "approach_blocked";
  a.planning_time_ms = 40.0 + static_cast<double>(rng() % 100);
  a.motion_time_s = 3.5;
  a.base_from_object.translation() = Eigen::Vector3d(0.5, 0.1, 0.2);
  a.pose_score = 0.9;
  return a;
}

void BM_RecordDurable(benchmark::State& state) {
  static int n = 0;
  const std::string path = temp_dir() + "/record" + std::to_string(n++) + ".bplog";
  auto log = ExperienceLog::open(path, ExperienceLog::Mode::Create);
  std::mt19937_64 rng(1);
  int k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(log.record(make_attempt(rng, k++)));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RecordDurable)->Unit(benchmark::kMicrosecond)->MinTime(1.0);

void BM_RecordBatch(benchmark::State& state) {
  static int n = 0;
  const std::string path = temp_dir() + "/batch" + std::to_string(n++) + ".bplog";
  auto log = ExperienceLog::open(path, ExperienceLog::Mode::Create);
  std::mt19937_64 rng(1);
  std::vector<AttemptRecord> batch;
  for (int k = 0; k < state.range(0); ++k) batch.push_back(make_attempt(rng, k));
  for (auto _ : state) benchmark::DoNotOptimize(log.record_batch(batch));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_RecordBatch)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);

// Baseline: a bare INSERT of the same width through sqlite3, WAL + synchronous=FULL.
void BM_RawSqliteInsertDurable(benchmark::State& state) {
  static int n = 0;
  const std::string path = temp_dir() + "/raw" + std::to_string(n++) + ".sqlite";
  sqlite3* db = nullptr;
  sqlite3_open(path.c_str(), &db);
  sqlite3_exec(db, "PRAGMA journal_mode=WAL; PRAGMA synchronous=FULL; CREATE TABLE t (id INTEGER PRIMARY KEY, a TEXT, b TEXT, c TEXT, d INTEGER, e REAL, f TEXT)", nullptr, nullptr, nullptr);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db, "INSERT INTO t (a, b, c, d, e, f) VALUES ('g042', 'baseline', 'g042:1;g059:2;g076:3', 1, 45.0, '0.5 0.1 0.2 1 0 0 0')", -1, &st, nullptr);
  for (auto _ : state) {
    sqlite3_step(st);
    sqlite3_reset(st);
  }
  sqlite3_finalize(st);
  sqlite3_close(db);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RawSqliteInsertDurable)->Unit(benchmark::kMicrosecond)->MinTime(1.0);

// A log of 10^6 attempts, built once.
const std::string& million_log() {
  static const std::string path = [] {
    const std::string p = temp_dir() + "/million.bplog";
    auto log = ExperienceLog::open(p, ExperienceLog::Mode::Create);
    std::mt19937_64 rng(7);
    std::vector<AttemptRecord> batch;
    for (int chunk = 0; chunk < 100; ++chunk) {
      batch.clear();
      for (int k = 0; k < 10000; ++k) batch.push_back(make_attempt(rng, chunk * 10000 + k));
      log.record_batch(batch);
    }
    return p;
  }();
  return path;
}

void BM_Learn1M(benchmark::State& state) {
  const std::string& path = million_log();
  const GraspDatabase db = make_db();
  LearningOptions o;
  o.n_crit = 50;
  o.source_log = path;
  for (auto _ : state) {
    const auto log = ExperienceLog::open(path, ExperienceLog::Mode::ReadOnly);
    const LearningResult r = learn_priorities(db, log.outcome_counts(), o);
    benchmark::DoNotOptimize(r.p_mean);
    if (r.attempts != 1000000) state.SkipWithError("wrong attempt count");
  }
  state.SetItemsProcessed(state.iterations() * 1000000);
}
BENCHMARK(BM_Learn1M)->Unit(benchmark::kMillisecond)->Iterations(3);

// Baseline: the per-grasp counts by SQLite's GROUP BY alone.
void BM_SqlGroupBy1M(benchmark::State& state) {
  const std::string& path = million_log();
  for (auto _ : state) {
    sqlite3* db = nullptr;
    sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
    sqlite3_stmt* st = nullptr;
    sqlite3_prepare_v2(db, "SELECT grasp_id, count(*), sum(success) FROM attempts GROUP BY grasp_id", -1, &st, nullptr);
    long long rows = 0;
    while (sqlite3_step(st) == SQLITE_ROW) rows += sqlite3_column_int64(st, 1);
    sqlite3_finalize(st);
    sqlite3_close(db);
    if (rows != 1000000) state.SkipWithError("wrong row count");
  }
}
BENCHMARK(BM_SqlGroupBy1M)->Unit(benchmark::kMillisecond)->Iterations(3);

// The A/B statistics of one priority set (500 000 attempts) with 10 lags.
void BM_CompareSets1M(benchmark::State& state) {
  const std::string& path = million_log();
  for (auto _ : state) {
    const auto log = ExperienceLog::open(path, ExperienceLog::Mode::ReadOnly);
    std::vector<bool> a, b;
    AttemptFilter f;
    f.priority_set = "baseline";
    log.for_each_outcome(f, [&](const OutcomeRow& r) { a.push_back(r.success); });
    f.priority_set = "updated-1";
    log.for_each_outcome(f, [&](const OutcomeRow& r) { b.push_back(r.success); });
    const auto sa = summarize_proportion(static_cast<std::int64_t>(a.size()), std::count(a.begin(), a.end(), true), "a");
    const auto sb = summarize_proportion(static_cast<std::int64_t>(b.size()), std::count(b.begin(), b.end(), true), "b");
    benchmark::DoNotOptimize(two_proportion_z_test(sa, sb).z);
    benchmark::DoNotOptimize(ljung_box(a, 10).q);
    benchmark::DoNotOptimize(ljung_box(b, 10).q);
  }
}
BENCHMARK(BM_CompareSets1M)->Unit(benchmark::kMillisecond)->Iterations(3);

std::vector<SelectionCandidate> all_candidates(const GraspDatabase& db) {
  std::vector<SelectionCandidate> c;
  for (int i = 0; i < kGrasps; ++i) c.push_back({i, db.grasps[static_cast<size_t>(i)].priority});
  return c;
}

void BM_PolicyOrder(benchmark::State& state, const char* name) {
  const GraspDatabase db = make_db();
  const auto policy = make_selection_policy(name, db);
  const auto c = all_candidates(db);
  const SelectionContext ctx(c);
  std::mt19937_64 rng(3);
  for (auto _ : state) benchmark::DoNotOptimize(policy->order(ctx, rng));
  state.SetItemsProcessed(state.iterations());
}

void BM_PolicyChoose(benchmark::State& state, const char* name) {
  const GraspDatabase db = make_db();
  const auto policy = make_selection_policy(name, db);
  const auto c = all_candidates(db);
  const SelectionContext ctx(c);
  std::mt19937_64 rng(3);
  for (auto _ : state) benchmark::DoNotOptimize(policy->choose(ctx, rng));
  state.SetItemsProcessed(state.iterations());
}

// Thompson with the confidence guard (0.7, greedy, level prior), as in the README's
// online runs: untried (no candidate is credibly better: the baseline's order), and after
// the engineer's first choice failed 20 times and a level-1 peer succeeded 15 of 20 (the
// credible ones go first).
void BM_ThompsonGuardedChoose(benchmark::State& state) {
  const GraspDatabase db = make_db();
  SelectionPolicyOptions o;
  o.guard_margin = 0;
  o.level_prior = true;
  o.guard_confidence = 0.7;
  const auto policy = make_selection_policy("thompson", db, o);
  const auto c = all_candidates(db);
  const SelectionContext ctx(c);
  std::mt19937_64 rng(3);
  const int first = policy->choose(ctx, rng);
  if (state.range(0) == 1) {
    int peer = -1;
    for (const SelectionCandidate& s : c) {
      if (s.grasp != first && s.priority == db.grasps[static_cast<size_t>(first)].priority) peer = s.grasp;
    }
    for (int k = 0; k < 20; ++k) {
      policy->observe(first, false);
      policy->observe(peer, k % 4 != 0);
    }
  }
  for (auto _ : state) benchmark::DoNotOptimize(policy->choose(ctx, rng));
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(state.range(0) == 1 ? "after evidence" : "untried");
}
BENCHMARK(BM_ThompsonGuardedChoose)->Arg(0)->Arg(1);

// relearn's update: one observe() that completes its 50 attempts and re-runs Eq. (3)
// (learn_priorities) over the 263 grasps, against an observe() between updates.
void BM_RelearnObserve(benchmark::State& state) {
  const GraspDatabase db = make_db();
  SelectionPolicyOptions o;
  o.relearn_every = state.range(0) == 1 ? 1 : 1 << 30;
  const auto policy = make_selection_policy("relearn", db, o);
  int k = 0;
  for (auto _ : state) {
    policy->observe(k % kGrasps, k % 3 != 0);
    ++k;
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(state.range(0) == 1 ? "with the update" : "between updates");
}
BENCHMARK(BM_RelearnObserve)->Arg(0)->Arg(1);

// Baseline: copy and sort 263 (priority, index) pairs.
void BM_SortBaseline263(benchmark::State& state) {
  const GraspDatabase db = make_db();
  const auto c = all_candidates(db);
  for (auto _ : state) {
    std::vector<std::pair<int, int>> v(c.size());
    for (size_t i = 0; i < c.size(); ++i) v[i] = {c[i].priority, c[i].grasp};
    std::sort(v.begin(), v.end());
    benchmark::DoNotOptimize(v.data());
  }
}
BENCHMARK(BM_SortBaseline263);

// Thompson's Beta draws for 263 posteriors: the gamma-ratio sampler against the
// tabulated quantiles that choose() uses, in the same run.
std::vector<std::pair<double, double>> posteriors() {
  std::vector<std::pair<double, double>> ab;
  std::mt19937_64 rng(9);
  for (int i = 0; i < kGrasps; ++i) {
    const double m = 0.4 + 0.4 * learning_random::uniform01(rng);
    ab.push_back({1 + 10 * m + double(rng() % 40), 1 + 10 * (1 - m) + double(rng() % 40)});
  }
  return ab;
}

void BM_BetaGammaRatio263(benchmark::State& state) {
  const auto ab = posteriors();
  std::mt19937_64 rng(3);
  for (auto _ : state) {
    learning_random::NormalPairs normal;
    double best = 0;
    for (const auto& [a, b] : ab) best = std::max(best, learning_random::beta_variate(a, b, rng, normal));
    benchmark::DoNotOptimize(best);
  }
}
BENCHMARK(BM_BetaGammaRatio263);

void BM_BetaQuantiles263(benchmark::State& state) {
  const auto ab = posteriors();
  std::vector<learning_random::BetaQuantiles> tables(ab.size());
  for (size_t i = 0; i < ab.size(); ++i) tables[i].build(ab[i].first, ab[i].second);
  std::mt19937_64 rng(3);
  for (auto _ : state) {
    double best = 0;
    for (const auto& t : tables) best = std::max(best, t.draw(rng));
    benchmark::DoNotOptimize(best);
  }
}
BENCHMARK(BM_BetaQuantiles263);

void BM_BetaQuantilesBuild(benchmark::State& state) {
  learning_random::BetaQuantiles t;
  for (auto _ : state) {
    t.build(37.5, 22.5);
    benchmark::DoNotOptimize(t);
  }
}
BENCHMARK(BM_BetaQuantilesBuild);

BENCHMARK_CAPTURE(BM_PolicyOrder, highest_priority, "highest_priority");
BENCHMARK_CAPTURE(BM_PolicyOrder, weighted_random, "weighted_random");
BENCHMARK_CAPTURE(BM_PolicyOrder, explore, "explore");
BENCHMARK_CAPTURE(BM_PolicyOrder, thompson, "thompson");
BENCHMARK_CAPTURE(BM_PolicyOrder, relearn, "relearn");
BENCHMARK_CAPTURE(BM_PolicyOrder, cycle_time, "cycle_time");
BENCHMARK_CAPTURE(BM_PolicyChoose, highest_priority, "highest_priority");
BENCHMARK_CAPTURE(BM_PolicyChoose, weighted_random, "weighted_random");
BENCHMARK_CAPTURE(BM_PolicyChoose, explore, "explore");
BENCHMARK_CAPTURE(BM_PolicyChoose, thompson, "thompson");
BENCHMARK_CAPTURE(BM_PolicyChoose, relearn, "relearn");
BENCHMARK_CAPTURE(BM_PolicyChoose, cycle_time, "cycle_time");

}  // namespace

BENCHMARK_MAIN();
