// Benchmarks of the fleet's experience store on a real PostgreSQL server (started by the
// program on a temporary folder, durable: WAL flushed at every commit), each next to the
// SQLite file measured in the same run:
//  - attempts per second from one cell, one attempt per transaction (as a cell records
//    a pick) and in batches of 1000 (a backlog, an import);
//  - from eight cells at once (threads, each its own connection) into the server, and
//    into one SQLite file for comparison;
//  - the cell's durable outbox: OutboxWriter::record per attempt (one local fsync),
//    against writing straight to the server;
//  - learning's counts over 10^7 attempts (BINPICK_BENCH_FLEET_ATTEMPTS to change):
//    GROUP BY on the server, against exporting every attempt and counting them here.
// Run with --benchmark_repetitions=5 --benchmark_report_aggregates_only=true for medians.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <string>
#include <unordered_map>

#include "binpick/learning/attempt_csv.h"
#include "binpick/learning/experience_log.h"
#include "binpick/learning/outbox_writer.h"
#include "support/postgres_server.h"

namespace {

using namespace binpick;
using Mode = ExperienceLog::Mode;

test::PostgresServer& server() {
  static test::PostgresServer s(/*durable=*/true);
  return s;
}

std::string temp_dir() {
  static const std::string dir = [] {
    char tmpl[] = "/tmp/binpick_fleet_bench_XXXXXX";
    const char* d = ::mkdtemp(tmpl);
    return std::string(d ? d : "/tmp");
  }();
  return dir;
}

std::string fresh_database() {
  static int n = 0;
  return server().new_database("bench" + std::to_string(++n));
}

std::string fresh_file() {
  static int n = 0;
  const std::string path = temp_dir() + "/bench" + std::to_string(++n) + ".bplog";
  ExperienceLog::open(path, Mode::Create);
  return path;
}

AttemptRecord attempt(int i) {
  AttemptRecord a;
  a.cell = "cell" + std::to_string(i % 8);
  a.object = "sheet";
  a.grasp_id = "g" + std::to_string(i % 263);
  a.success = i % 10 < 6;
  a.failure_reason = a.success ? FailureReason::None : FailureReason::ObjectSlipped;
  a.priority_set = "baseline";
  a.policy = "highest_priority";
  a.planning_status = "solved";
  a.planning_time_ms = 12.5;
  a.motion_time_s = 2.5;
  a.candidates = {{a.grasp_id, 1}, {"g001", 2}, {"g002", 3}};
  return a;
}

// One attempt per transaction: the rate of a cell's pick loop writing directly.
void record_one(benchmark::State& state, const std::string& location) {
  auto log = ExperienceLog::open(location, Mode::OpenExisting);
  int i = 0;
  for (auto _ : state) log.record(attempt(i++));
  state.SetItemsProcessed(state.iterations());
}
void BM_RecordOne_Sqlite(benchmark::State& state) { record_one(state, fresh_file()); }
void BM_RecordOne_Postgres(benchmark::State& state) {
  const std::string url = fresh_database();
  ExperienceLog::open(url, Mode::Create);
  record_one(state, url);
}
BENCHMARK(BM_RecordOne_Sqlite)->UseRealTime()->Unit(benchmark::kMicrosecond)->MinTime(1.0);
BENCHMARK(BM_RecordOne_Postgres)->UseRealTime()->Unit(benchmark::kMicrosecond)->MinTime(1.0);

// Batches of 1000 in one transaction.
void record_batches(benchmark::State& state, const std::string& location) {
  auto log = ExperienceLog::open(location, Mode::OpenExisting);
  std::vector<AttemptRecord> batch;
  for (int i = 0; i < 1000; ++i) batch.push_back(attempt(i));
  for (auto _ : state) log.record_batch(batch);  // fresh uids every call
  state.SetItemsProcessed(state.iterations() * 1000);
}
void BM_RecordBatch1000_Sqlite(benchmark::State& state) { record_batches(state, fresh_file()); }
void BM_RecordBatch1000_Postgres(benchmark::State& state) {
  const std::string url = fresh_database();
  ExperienceLog::open(url, Mode::Create);
  record_batches(state, url);
}
BENCHMARK(BM_RecordBatch1000_Sqlite)->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_RecordBatch1000_Postgres)->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(1.0);

// Eight cells at once, each recording picks of 4 attempts (one transaction each).
std::string eight_cells_location;
void eight_cells(benchmark::State& state) {
  auto log = ExperienceLog::open(eight_cells_location, Mode::OpenExisting);
  std::vector<AttemptRecord> pick;
  for (int i = 0; i < 4; ++i) pick.push_back(attempt(state.thread_index() * 4 + i));
  for (auto _ : state) log.record_batch(pick);
  state.SetItemsProcessed(state.iterations() * 4);
}
// The store is made by a Setup hook, before the eight threads start together.
void make_eight_cells_file(const benchmark::State&) { eight_cells_location = fresh_file(); }
void make_eight_cells_db(const benchmark::State&) {
  eight_cells_location = fresh_database();
  ExperienceLog::open(eight_cells_location, Mode::Create);
}
void BM_EightCells(benchmark::State& state) { eight_cells(state); }
BENCHMARK(BM_EightCells)->Name("BM_EightCells_Sqlite")->Setup(make_eight_cells_file)->Threads(8)->UseRealTime()
    ->UseRealTime()->Unit(benchmark::kMicrosecond)->MinTime(1.0);
BENCHMARK(BM_EightCells)->Name("BM_EightCells_Postgres")->Setup(make_eight_cells_db)->Threads(8)->UseRealTime()
    ->UseRealTime()->Unit(benchmark::kMicrosecond)->MinTime(1.0);

// The outbox: what record() costs the cell (a local fsync); the sender runs meanwhile on
// its own thread and is waited for after the timed loop.
void BM_OutboxRecordOne(benchmark::State& state) {
  const std::string url = fresh_database();
  ExperienceLog::open(url, Mode::Create);
  static int n = 0;
  OutboxOptions o;
  o.outbox = temp_dir() + "/cell" + std::to_string(++n) + ".outbox";
  OutboxWriter w(url, o);
  int i = 0;
  for (auto _ : state) w.record(attempt(i++));
  state.SetItemsProcessed(state.iterations());
  if (!w.flush(600)) state.SkipWithError("the outbox did not empty");
}
BENCHMARK(BM_OutboxRecordOne)->UseRealTime()->Unit(benchmark::kMicrosecond)->MinTime(1.0);

// Learning's counts over a large store: made once, by the server (generate_series).
std::int64_t fleet_attempts() {
  const char* env = std::getenv("BINPICK_BENCH_FLEET_ATTEMPTS");
  return env ? std::atoll(env) : 10000000;
}
const std::string& big_store() {
  static const std::string url = [] {
    const std::string u = server().new_database("big");
    ExperienceLog::open(u, Mode::Create);
    server().sql("big",
                 "INSERT INTO attempts (uid, time, cell, object, grasp_id, success, priority_set, failure_reason) "
                 "SELECT 'u' || g, '2026-12-18T00:00:00.000Z', 'cell' || (g % 8), 'sheet', 'g' || (g % 263), "
                 "CASE WHEN (g::bigint * 7919) % 10 < 6 THEN 1 ELSE 0 END, 'baseline', "
                 "CASE WHEN (g::bigint * 7919) % 10 < 6 THEN 'none' ELSE 'object_slipped' END FROM generate_series(1, " +
                     std::to_string(fleet_attempts()) + ") g; ANALYZE attempts");
    return u;
  }();
  return url;
}

void BM_LearnCountsOnServer(benchmark::State& state) {
  const auto log = ExperienceLog::open(big_store(), Mode::ReadOnly);
  for (auto _ : state) benchmark::DoNotOptimize(log.outcome_counts({}));
  state.SetItemsProcessed(state.iterations() * fleet_attempts());
}
void BM_LearnCountsViaExport(benchmark::State& state) {
  const auto log = ExperienceLog::open(big_store(), Mode::ReadOnly);
  for (auto _ : state) {
    // What learning from an export costs: every attempt as a CSV row, then counted.
    std::ostringstream csv;
    std::unordered_map<std::string, std::pair<std::int64_t, std::int64_t>> counts;
    log.for_each_attempt({}, [&](const AttemptRecord& a) {
      write_attempt_csv_row(csv, a);
      auto& c = counts[a.grasp_id];
      ++c.first;
      c.second += a.success ? 1 : 0;
      if (csv.tellp() > (1 << 24)) csv.str("");
    });
    benchmark::DoNotOptimize(counts);
  }
  state.SetItemsProcessed(state.iterations() * fleet_attempts());
}
BENCHMARK(BM_LearnCountsOnServer)->UseRealTime()->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_LearnCountsViaExport)->UseRealTime()->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
