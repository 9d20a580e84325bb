// The experience log on a real PostgreSQL server (tests/support/postgres_server.h): the
// same behaviour as the SQLite file, idempotent writes, refused input, older and newer
// schemas, and a server that goes away and comes back.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "binpick/core/error.h"
#include "binpick/learning/experience_log.h"
#include "learning/crash_test.h"
#include "learning/learning_test_util.h"
#include "learning/log_backend.h"
#include "learning/postgres_fixture.h"

namespace binpick {
namespace {

using test::make_attempt;
using test::TempDir;
using Mode = ExperienceLog::Mode;

class PostgresLog : public test::WithPostgresServer {};

// The same records, uids and times included, for both back ends.
void fill(ExperienceLog& log) {
  std::vector<AttemptRecord> batch;
  for (int i = 0; i < 30; ++i) {
    AttemptRecord a = make_attempt("g" + std::to_string(i % 4), i % 3 != 0, i < 15 ? "baseline" : "updated-1");
    a.uid = "u-a" + std::to_string(i);
    a.time = "2026-12-01T10:00:00.000Z";
    a.cell = i % 2 ? "cell-b" : "cell-a";
    a.object = i % 5 == 0 ? "other_part" : "t_part";
    a.planning_time_ms = 0.1 * i + 1.0 / 3.0;  // full precision must survive
    a.notes = i == 7 ? "a note with 'quotes', \"double\", a\ttab and a\nnewline; ü" : "";
    // Runs: a run's records and those under it match its filter; "rün-1x" does not
    // match "rün-1", nor "rün-1/step2" "rün-1/step4".
    const char* runs[] = {"", "rün-1/step2/shard0of2", "rün-1/step4/shard1of2", "rün-1x/step2", "rün-1"};
    a.run = runs[i % 5];
    batch.push_back(a);
  }
  log.record_batch(batch);
  PickRecord p;
  p.uid = "u-p1";
  p.time = "2026-12-01T10:00:01.000Z";
  p.cell = "cell-a";
  p.scan = "0001";
  p.object = "t_part";
  p.priority_set = "baseline";
  p.estimates = 4;
  p.candidates_tried = 2;
  p.status = "solved";
  p.executed = true;
  p.success = true;
  p.scan_s = 1.25;
  p.plan_s = 0.2;
  p.motion_s = 2.8;
  p.cycle_s = 7.125;
  p.run = "rün-1/step2/shard1of2";
  AttemptRecord f = make_attempt("g1", false);
  f.uid = "u-a-p1-0";
  f.time = p.time;
  AttemptRecord s = make_attempt("g2", true);
  s.uid = "u-a-p1-1";
  s.time = p.time;
  log.record_pick(p, {f, s});
  PickRecord empty;
  empty.uid = "u-p2";
  empty.time = "2026-12-01T10:00:02.000Z";
  empty.status = "no_object";
  empty.cycle_s = 1;
  log.record_pick(empty, {});
}

// Everything a reader can see, as text.
std::string dump(const ExperienceLog& log) {
  std::ostringstream out;
  out.precision(17);
  for (const AttemptRecord& a : log.attempts()) {
    out << a.id << "|" << a.uid << "|" << a.time << "|" << a.cell << "|" << a.object << "|"
        << format_pose(a.base_from_object) << "|" << a.pose_score << "|" << format_candidates(a.candidates) << "|"
        << a.grasp_id << "|" << a.policy << "|" << a.priority_set << "|" << a.planning_status << "|"
        << a.planning_time_ms << "|" << a.success << "|" << to_string(a.failure_reason) << "|" << a.motion_time_s
        << "|" << a.notes << "|" << a.run << "|" << a.pick_id << "\n";
  }
  for (const PickRecord& p : log.picks()) {
    out << "pick " << p.id << "|" << p.uid << "|" << p.time << "|" << p.cell << "|" << p.scan << "|" << p.object << "|"
        << p.priority_set << "|" << p.estimates << "|" << p.candidates_tried << "|" << p.attempts << "|" << p.status
        << "|" << p.executed << "|" << p.success << "|" << to_string(p.reason) << "|" << p.scan_s << "|" << p.plan_s
        << "|" << p.motion_s << "|" << p.cycle_s << "|" << p.notes << "|" << p.run << "\n";
  }
  for (const char* run : {"rün-1", "rün-1/step2", "rün-1/step4/shard1of2", "rün-1x", "rün"}) {
    AttemptFilter f;
    f.run = run;
    std::int64_t picks = 0;
    log.for_each_pick(f, [&](const PickRecord&) { ++picks; });
    out << "run " << run << ": " << log.count(f) << " attempts, " << picks << " picks\n";
    f.priority_set = "updated-1";  // with the other filters
    f.min_id = 2;
    out << "run " << run << " updated-1 from 2: " << log.count(f) << "\n";
  }
  for (const char* set : {"baseline", "updated-1"}) {
    AttemptFilter f;
    f.priority_set = set;
    f.object = "t_part";
    for (const GraspOutcomeCount& c : log.outcome_counts(f)) {
      out << set << " " << c.grasp_id << " " << c.trials << " " << c.successes << "\n";
    }
    out << set << " count " << log.count(f) << "\n";
  }
  AttemptFilter by_cell;
  by_cell.cell = "cell-b";
  by_cell.min_id = 5;
  out << "cell-b from 5: " << log.count(by_cell) << "\n";
  std::int64_t outcomes = 0;
  log.for_each_outcome(by_cell, [&](const OutcomeRow& r) { outcomes += r.success ? 1 : 0; });
  out << "cell-b successes: " << outcomes << "\n";
  const PickTotals t = log.pick_totals();
  out << "totals " << t.picks << " " << t.with_part << " " << t.picked << " " << t.cycle_s << "\n";
  for (const std::string& s : log.priority_sets()) out << "set " << s << "\n";
  for (const std::string& o : log.objects()) out << "object " << o << "\n";
  out << "integrity " << log.integrity_check() << " schema " << log.schema_version() << "\n";
  return out.str();
}

TEST_F(PostgresLog, HoldsAndReadsExactlyWhatAnSqliteFileHolds) {
  TempDir dir;
  auto file = ExperienceLog::open(dir.file("a.bplog"), Mode::Create);
  auto store = ExperienceLog::open(server().new_database("same"), Mode::Create);
  EXPECT_STREQ(store.backend(), "postgresql");
  EXPECT_STREQ(file.backend(), "sqlite");
  fill(file);
  fill(store);
  const std::string expected = dump(file);
  EXPECT_NE(expected.find("integrity ok schema " + std::to_string(ExperienceLog::kSchemaVersion)), std::string::npos)
      << expected;
  for (const char* line : {"run rün-1: 18 attempts, 1 picks\n", "run rün-1/step2: 6 attempts, 1 picks\n",
                           "run rün-1/step4/shard1of2: 6 attempts, 0 picks\n", "run rün-1x: 6 attempts, 0 picks\n",
                           "run rün: 0 attempts, 0 picks\n", "run rün-1 updated-1 from 2: 9\n"}) {
    EXPECT_NE(expected.find(line), std::string::npos) << line << expected;
  }
  EXPECT_EQ(dump(store), expected);
  // And so does a second connection, read-only.
  EXPECT_EQ(dump(ExperienceLog::open(server().url("same"), Mode::ReadOnly)), expected);
  EXPECT_EQ(store.attempt(3)->uid, "u-a2");
  EXPECT_FALSE(store.attempt(999));
}

TEST_F(PostgresLog, ARetriedBatchOrPickIsStoredOnce) {
  auto log = ExperienceLog::open(server().new_database("retry"), Mode::OpenOrCreate);
  std::vector<AttemptRecord> batch;
  for (int i = 0; i < 2500; ++i) batch.push_back(make_attempt("g" + std::to_string(i % 9), i % 2 == 0));
  for (AttemptRecord& a : batch) a.uid = new_record_uid();
  const auto ids = log.record_batch(batch);
  ASSERT_EQ(ids.size(), batch.size());
  EXPECT_EQ(std::set<std::int64_t>(ids.begin(), ids.end()).size(), batch.size());
  // The same batch again (a retry after a lost acknowledgement), and a batch that
  // overlaps it: nothing twice, every record keeps its id.
  EXPECT_EQ(log.record_batch(batch), ids);
  std::vector<AttemptRecord> overlap(batch.begin() + 2000, batch.end());
  overlap.push_back(make_attempt("g0", true));
  const auto ids2 = log.record_batch(overlap);
  EXPECT_EQ(std::vector<std::int64_t>(ids2.begin(), ids2.end() - 1), std::vector<std::int64_t>(ids.begin() + 2000, ids.end()));
  EXPECT_EQ(log.count(), 2501);
  PickRecord p;
  p.uid = "pick-1";
  p.status = "solved";
  p.executed = true;
  std::vector<AttemptRecord> tries = {make_attempt("g1", false), make_attempt("g2", false)};
  for (AttemptRecord& a : tries) a.uid = new_record_uid();
  std::vector<std::int64_t> first, again;
  const std::int64_t pid = log.record_pick(p, tries, &first);
  EXPECT_EQ(log.record_pick(p, tries, &again), pid);
  EXPECT_EQ(again, first);
  EXPECT_EQ(log.count(), 2503);
  EXPECT_EQ(log.picks().size(), 1u);
  EXPECT_EQ(log.integrity_check(), "ok");
  // A single record() fills a fresh uid each time: two calls are two attempts.
  log.record(make_attempt("g3", true));
  log.record(make_attempt("g3", true));
  EXPECT_EQ(log.count(), 2505);
}

TEST_F(PostgresLog, CellsWritingAtOnceLoseNothingAndDuplicateNothing) {
  const std::string url = server().new_database("fleet");
  constexpr int kCells = 6, kBatches = 40, kPerBatch = 25;
  std::vector<std::thread> cells;
  std::atomic<int> failures{0};
  for (int c = 0; c < kCells; ++c) {
    cells.emplace_back([&, c] {
      try {
        // Every cell opens the store as it starts; the first creates it.
        auto log = ExperienceLog::open(url, Mode::OpenOrCreate);
        for (int b = 0; b < kBatches; ++b) {
          std::vector<AttemptRecord> batch;
          for (int k = 0; k < kPerBatch; ++k) {
            AttemptRecord a = make_attempt("g" + std::to_string(k % 5), (b + k) % 2 == 0);
            a.cell = "cell" + std::to_string(c);
            batch.push_back(a);
          }
          log.record_batch(batch);
          if (b % 10 == 0) {
            PickRecord empty;  // an empty bin now and then
            empty.cell = "cell" + std::to_string(c);
            empty.status = "no_object";
            empty.cycle_s = 1;
            log.record_pick(empty, {});
          }
        }
      } catch (const std::exception& e) {
        ++failures;
        ADD_FAILURE() << e.what();
      }
    });
  }
  for (std::thread& t : cells) t.join();
  ASSERT_EQ(failures.load(), 0);
  auto log = ExperienceLog::open(url, Mode::ReadOnly);
  EXPECT_EQ(log.count(), kCells * kBatches * kPerBatch);
  for (int c = 0; c < kCells; ++c) {
    AttemptFilter f;
    f.cell = "cell" + std::to_string(c);
    EXPECT_EQ(log.count(f), kBatches * kPerBatch);
  }
  std::set<std::string> uids;
  log.for_each_attempt({}, [&](const AttemptRecord& a) { uids.insert(a.uid); });
  EXPECT_EQ(uids.size(), static_cast<size_t>(kCells * kBatches * kPerBatch));
  EXPECT_EQ(log.pick_totals().picks, kCells * 4);
  EXPECT_EQ(log.integrity_check(), "ok");
}

TEST_F(PostgresLog, ReadOnlyNeverWritesAndForeignDatabasesAreLeftAlone) {
  const std::string url = server().new_database("empty");
  try {
    ExperienceLog::open(url, Mode::ReadOnly);
    FAIL() << "an empty database opened read-only";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("holds no binpick store"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ExperienceLog::open(url, Mode::OpenExisting), InputError);
  EXPECT_EQ(server().value("empty", "SELECT count(*) FROM information_schema.tables WHERE table_schema = 'public'"),
            "0");
  { ExperienceLog::open(url, Mode::Create).record(make_attempt("g1", true)); }
  auto ro = ExperienceLog::open(url, Mode::ReadOnly);
  EXPECT_TRUE(ro.read_only());
  EXPECT_THROW(ro.record(make_attempt("g2", true)), InputError);
  EXPECT_EQ(ro.count(), 1);
  // Mode::Create never writes a new log into a store.
  EXPECT_THROW(ExperienceLog::open(url, Mode::Create), InputError);

  server().new_database("foreign_db");
  server().sql("foreign_db", "CREATE TABLE orders (id int); INSERT INTO orders VALUES (1)");
  try {
    ExperienceLog::open(server().url("foreign_db"), Mode::OpenOrCreate);
    FAIL() << "a foreign database was taken";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no binpick store"), std::string::npos) << e.what();
  }
  EXPECT_EQ(server().value("foreign_db", "SELECT count(*) FROM information_schema.tables WHERE table_schema = 'public'"),
            "1");
  // A meta table of someone else's.
  server().new_database("othermeta");
  server().sql("othermeta", "CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL)");
  try {
    ExperienceLog::open(server().url("othermeta"), Mode::OpenOrCreate);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "meta.application");
  }
}

TEST_F(PostgresLog, ANewerSchemaIsRefusedAndAnOlderOneMigratedOnlyWhenAsked) {
  const std::string newer = server().new_database("newer");
  { ExperienceLog::open(newer, Mode::Create).record(make_attempt("g1", true)); }
  server().sql("newer", "UPDATE meta SET value = '99' WHERE key = 'schema_version'");
  for (Mode m : {Mode::ReadOnly, Mode::OpenExisting}) {
    try {
      ExperienceLog::open(newer, m);
      FAIL() << "a newer schema was opened";
    } catch (const InputError& e) {
      EXPECT_EQ(e.where(), "meta.schema_version");
      EXPECT_NE(e.problem().find("newer"), std::string::npos) << e.what();
    }
  }

  // A store made by a binpick of schema version 3: the same steps, stopped at 3.
  const std::string older = server().new_database("older");
  std::string ddl;
  for (const std::string& s : log_sql::schema_steps(log_sql::Dialect::PostgreSQL, 0, 3, "unused")) ddl += s;
  ddl += "INSERT INTO meta VALUES ('schema_version', '3'), ('application', 'binpick experience log');"
         "INSERT INTO attempts (time, grasp_id, success, priority_set) VALUES ('2026-01-01T00:00:00.000Z', 'g1', 1, "
         "'baseline'), ('2026-01-01T00:00:01.000Z', 'g2', 0, 'baseline');";
  server().sql("older", ddl);
  try {
    ExperienceLog::open(older, Mode::OpenOrCreate);
    FAIL() << "an older store was written without --migrate";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "meta.schema_version");
    EXPECT_NE(e.problem().find("--migrate"), std::string::npos) << e.what();
  }
  {
    auto ro = ExperienceLog::open(older, Mode::ReadOnly);
    EXPECT_EQ(ro.schema_version(), 3);
    ASSERT_EQ(ro.count(), 2);
    EXPECT_EQ(ro.attempts()[1].grasp_id, "g2");
    EXPECT_EQ(ro.attempts()[1].uid, "");
  }
  EXPECT_EQ(server().value("older", "SELECT value FROM meta WHERE key = 'schema_version'"), "3");
  LogOpenOptions migrate;
  migrate.migrate = true;
  auto rw = ExperienceLog::open(older, Mode::OpenExisting, migrate);
  EXPECT_EQ(rw.schema_version(), ExperienceLog::kSchemaVersion);
  const auto old = rw.attempts();
  ASSERT_EQ(old.size(), 2u);
  EXPECT_FALSE(old[0].uid.empty());
  EXPECT_NE(old[0].uid, old[1].uid);
  rw.record(make_attempt("g3", true));
  EXPECT_EQ(rw.count(), 3);
  EXPECT_EQ(rw.integrity_check(), "ok");
  EXPECT_EQ(server().value("older", "SELECT value FROM meta WHERE key = 'schema_version'"),
            std::to_string(ExperienceLog::kSchemaVersion));
}

TEST_F(PostgresLog, BadUrlsWrongCredentialsAndNoServerAreClearErrors) {
  server().new_database("creds");
  const std::string dir = server().socket_dir();
  auto problem = [](const std::string& url) -> std::string {
    try {
      ExperienceLog::open(url, Mode::OpenOrCreate);
    } catch (const LogUnavailable& e) {
      return std::string("unavailable: ") + e.what();
    } catch (const InputError& e) {
      return std::string("input: ") + e.what();
    }
    return "opened";
  };
  const std::string malformed = problem("postgresql://binpick@/creds?host=" + dir + "&no_such_option=1");
  EXPECT_EQ(malformed.rfind("input: ", 0), 0u) << malformed;
  EXPECT_NE(malformed.find("malformed server URL"), std::string::npos) << malformed;

  const std::string wrong = problem("postgresql://binpick_pw:wrong@/creds?host=" + dir);
  EXPECT_EQ(wrong.rfind("input: ", 0), 0u) << wrong;
  EXPECT_NE(wrong.find("refused the credentials"), std::string::npos) << wrong;
  EXPECT_EQ(wrong.find(":wrong@"), std::string::npos) << "the password is printed: " << wrong;
  EXPECT_NE(wrong.find(":***@"), std::string::npos) << wrong;
  EXPECT_EQ(problem("postgresql://binpick_pw:right@/creds?host=" + dir).rfind("input: ", 0), 0u)
      << "binpick_pw may connect but not create tables in a database it does not own";

  const std::string missing = problem(server().url("no_such_db"));
  EXPECT_NE(missing.find("no such database"), std::string::npos) << missing;

  TempDir nowhere;
  const std::string down = problem("postgresql://binpick@/creds?host=" + nowhere.path() + "&connect_timeout=2");
  EXPECT_EQ(down.rfind("unavailable: ", 0), 0u) << down;
  EXPECT_NE(down.find("cannot reach the server"), std::string::npos) << down;

  EXPECT_EQ(printable_location("postgresql://u:secret@host:5432/db"), "postgresql://u:***@host:5432/db");
  EXPECT_EQ(printable_location("postgresql://u@host/db"), "postgresql://u@host/db");
  EXPECT_EQ(printable_location("postgresql://u@/db?host=/tmp/s&password=secret&port=5"),
            "postgresql://u@/db?host=/tmp/s&password=***&port=5");
  EXPECT_EQ(printable_location("postgresql:///db?password=x"), "postgresql:///db?password=***");
  EXPECT_EQ(printable_location("cell1.bplog"), "cell1.bplog");
  EXPECT_TRUE(is_server_location("postgres://h/db"));
  EXPECT_FALSE(is_server_location("postgresql.bplog"));
}

TEST_F(PostgresLog, AServerThatGoesAwayAndComesBackLosesNothing) {
  const std::string url = server().new_database("restart");
  auto log = ExperienceLog::open(url, Mode::OpenOrCreate);
  std::vector<AttemptRecord> batch(50, make_attempt("g1", true));
  for (AttemptRecord& a : batch) a.uid = new_record_uid();
  log.record_batch(batch);
  server().stop();
  std::vector<AttemptRecord> next(50, make_attempt("g2", false));
  for (AttemptRecord& a : next) a.uid = new_record_uid();
  EXPECT_THROW(log.record_batch(next), LogUnavailable);
  EXPECT_THROW(log.count(), LogUnavailable);
  server().start();
  // The same object reconnects; the retried batch is stored once.
  log.record_batch(next);
  log.record_batch(next);
  EXPECT_EQ(log.count(), 100);
  EXPECT_EQ(log.integrity_check(), "ok");
}

// The crash test of the SQLite file, on the server: a writer process SIGKILLed at
// random instants, also while it creates the store, never loses an attempt whose
// record() returned.
TEST_F(PostgresLog, KilledWriterNeverLosesAReturnedAttempt) {
  std::size_t promised = 0;
  test::kill_writer_rounds(server().new_database("crash"), 10, 20261218, &promised);
  EXPECT_GE(promised, 5u);
}

using CliRun = test::CliResult;
CliRun binpick_cli(const TempDir& dir, const std::string& args) { return test::run_binpick(dir, args); }

// The commands take a server URL wherever they take a log; learning over the server
// (counted there) gives what learning over the same attempts exported to CSV gives.
TEST_F(PostgresLog, CommandsTakeAServerUrlAndLearnAsFromItsExport) {
  TempDir dir;
  const std::string grasps = dir.file("t_part.grasps.yaml");
  save_grasp_database(test::make_grasp_db(6, 3), grasps);
  const std::string url = server().new_database("cli");
  {
    auto log = ExperienceLog::open(url, Mode::Create);
    std::mt19937_64 rng(7);
    std::vector<AttemptRecord> batch;
    for (int i = 0; i < 600; ++i) {
      AttemptRecord a = make_attempt("g00" + std::to_string(rng() % 6), static_cast<int>(rng() % 10) < 6 + i % 3);
      a.cell = "cell" + std::to_string(i % 3);
      if (i % 17 == 0) a.object = "other_part";  // skipped by learn, both ways
      if (i % 23 == 0) a.object = "";             // counted, both ways
      batch.push_back(a);
    }
    log.record_batch(batch);
  }
  CliRun info = binpick_cli(dir, "log info --log '" + url + "' --json");
  ASSERT_EQ(info.code, 0) << info.err;
  EXPECT_NE(info.out.find("\"backend\": \"postgresql\""), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("\"attempts\": 600"), std::string::npos) << info.out;
  const std::string csv = dir.file("export.csv");
  CliRun ex = binpick_cli(dir, "log export --log '" + url + "' --out " + csv);
  ASSERT_EQ(ex.code, 0) << ex.err;
  CliRun from_server = binpick_cli(dir, "learn --log '" + url + "' --grasps " + grasps + " --n-crit 20 --out " +
                                         dir.file("server.yaml"));
  CliRun from_csv = binpick_cli(dir, "learn --log " + csv + " --grasps " + grasps + " --n-crit 20 --out " +
                                      dir.file("csv.yaml"));
  ASSERT_EQ(from_server.code, 0) << from_server.err;
  ASSERT_EQ(from_csv.code, 0) << from_csv.err;
  EXPECT_NE(from_server.err.find("skipped 34 attempts"), std::string::npos) << from_server.err;
  EXPECT_EQ(from_server.err, from_csv.err);
  // The same ranking and estimates; only the source named and the date differ.
  auto body = [](const std::string& text) {
    std::istringstream in(text);
    std::string line, out;
    while (std::getline(in, line)) {
      if (line.find("source_log:") != std::string::npos || line.find("date:") != std::string::npos ||
          line.rfind("learned from ", 0) == 0 || line.rfind("wrote ", 0) == 0) {
        continue;
      }
      out += line + "\n";
    }
    return out;
  };
  const std::string learned = body(test::read_bytes(dir.file("server.yaml")));
  EXPECT_NE(learned.find("success_estimate"), std::string::npos) << learned;
  EXPECT_EQ(learned, body(test::read_bytes(dir.file("csv.yaml"))));
  EXPECT_EQ(body(from_server.out), body(from_csv.out));
  EXPECT_NE(from_server.out.find("learned from postgresql://binpick@/cli?host="), std::string::npos) << from_server.out;

  // Import into the server and compare on it.
  const std::string url2 = server().new_database("cli_import");
  CliRun imp = binpick_cli(dir, "log import " + csv + " --log '" + url2 + "'");
  ASSERT_EQ(imp.code, 0) << imp.err;
  EXPECT_EQ(ExperienceLog::open(url2, Mode::ReadOnly).count(), 600);

  // Refused input: exit 2, the URL named without its password.
  CliRun bad = binpick_cli(dir, "log info --log 'postgresql://binpick_pw:wrong@/cli?host=" + server().socket_dir() + "'");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("binpick_pw:***@"), std::string::npos) << bad.err;
  EXPECT_EQ(bad.err.find("wrong"), std::string::npos) << bad.err;
  CliRun malformed = binpick_cli(dir, "log info --log 'postgresql://binpick@/cli?host=" + server().socket_dir() + "&bogus=1'");
  EXPECT_EQ(malformed.code, 2);
  EXPECT_NE(malformed.err.find("malformed server URL"), std::string::npos) << malformed.err;

  // An older store: writing needs --migrate (or log migrate), reading does not.
  server().sql("cli_import", "UPDATE meta SET value = '3' WHERE key = 'schema_version'");
  CliRun old = binpick_cli(dir, "log import " + csv + " --log '" + url2 + "'");
  EXPECT_EQ(old.code, 2);
  EXPECT_NE(old.err.find("--migrate"), std::string::npos) << old.err;
  EXPECT_EQ(binpick_cli(dir, "log info --log '" + url2 + "'").code, 0);
  // A newer one: refused even for reading, exit 2, naming the key.
  server().sql("cli_import", "UPDATE meta SET value = '99' WHERE key = 'schema_version'");
  CliRun newer = binpick_cli(dir, "log info --log '" + url2 + "'");
  EXPECT_EQ(newer.code, 2);
  EXPECT_NE(newer.err.find("meta.schema_version"), std::string::npos) << newer.err;
  EXPECT_NE(newer.err.find("newer than this binpick supports"), std::string::npos) << newer.err;

  // log migrate takes a store of schema 3 to this version, once.
  server().new_database("cli_v3");
  std::string ddl;
  for (const std::string& step : log_sql::schema_steps(log_sql::Dialect::PostgreSQL, 0, 3, "unused")) ddl += step;
  server().sql("cli_v3", ddl + "INSERT INTO meta VALUES ('schema_version', '3'), ('application', 'binpick experience log');");
  const std::string v3 = server().url("cli_v3");
  CliRun migrated = binpick_cli(dir, "log migrate --log '" + v3 + "'");
  ASSERT_EQ(migrated.code, 0) << migrated.err;
  EXPECT_NE(migrated.out.find("migrated from schema version 3 to " + std::to_string(ExperienceLog::kSchemaVersion)),
            std::string::npos)
      << migrated.out;
  CliRun again = binpick_cli(dir, "log migrate --log '" + v3 + "'");
  EXPECT_EQ(again.code, 0);
  EXPECT_NE(again.out.find("nothing to migrate"), std::string::npos) << again.out;
}

// A sharded experiment on the server: a local pool of 2 shards of 2 workers gives, once
// merged, what one process of 4 workers gives; shards started by hand (as a job array
// starts them) merge to the same; a merge before the run is complete names the missing
// shard; bad shard arguments exit 2.
TEST_F(PostgresLog, ShardedExperimentsMergeToTheUnshardedRun) {
  TempDir dir;
  const std::string common = std::string("experiment --cell ") + BINPICK_SOURCE_DIR +
                             "/robots/platform1.cell.yaml --baseline-attempts 24 --ab-attempts 26 --seed 3 --paired 0 --json"
                             " --budget-ms 1e7 --grasp-budget-ms 1e7";  // only the deterministic budgets decide
  auto results = [](const std::string& json) {
    // The figures that do not depend on the split: everything but times and names.
    std::istringstream in(json);
    std::string line, out;
    while (std::getline(in, line)) {
      for (const char* key : {"\"successes\"", "\"trials\"", "\"z\"", "\"p_value\"", "\"attempts\"", "\"picks\"",
                              "\"no_", "\"approach_blocked\"", "\"object_"}) {
        if (line.find(key) != std::string::npos) out += line + "\n";
      }
    }
    return out;
  };
  const std::string one = server().new_database("exp_one");
  CliRun whole = binpick_cli(dir, common + " --threads 4 --quiet --log '" + one + "'");
  ASSERT_EQ(whole.code, 0) << whole.err;
  const std::string pooled = server().new_database("exp_pool");
  CliRun pool = binpick_cli(dir, common + " --threads 2 --shards 2 --log '" + pooled + "'");
  ASSERT_EQ(pool.code, 0) << pool.err;
  EXPECT_NE(pool.out.find("\"merged\": true"), std::string::npos) << pool.out;
  EXPECT_NE(results(whole.out).find("\"trials\""), std::string::npos) << whole.out;
  EXPECT_EQ(results(pool.out), results(whole.out));

  // By hand: shard 1 first (it waits for shard 0's step 2), a merge meanwhile refused.
  const std::string by_hand = server().new_database("exp_hand");
  const std::string shard1 = common + " --threads 2 --quiet --log '" + by_hand + "' --shard 1/2 --shard-wait 120";
  const std::string out1 = dir.file("shard1.out");
  const std::string cmd = std::string("'") + BINPICK_EXE + "' " + shard1 + " > '" + out1 + "' 2>&1 &";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  auto stored = [&] {
    try {
      return ExperienceLog::open(server().url("exp_hand"), Mode::ReadOnly).count();
    } catch (const InputError&) {
      return std::int64_t{0};  // the shard has not made the store yet
    }
  };
  for (int i = 0; i < 600 && stored() == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  CliRun early = binpick_cli(dir, common + " --threads 2 --merge --shards 2 --log '" + by_hand + "'");
  EXPECT_EQ(early.code, 2) << early.out;
  EXPECT_NE(early.err.find("shard 0 step 2 holds 0 of 12"), std::string::npos) << early.err;
  CliRun shard0 = binpick_cli(dir, common + " --threads 2 --quiet --log '" + by_hand + "' --shard 0/2");
  ASSERT_EQ(shard0.code, 0) << shard0.err;
  EXPECT_NE(shard0.out.find("\"shard\": 0"), std::string::npos) << shard0.out;
  CliRun merged;
  for (int i = 0; i < 600; ++i) {
    merged = binpick_cli(dir, common + " --threads 2 --merge --shards 2 --log '" + by_hand + "'");
    if (merged.code == 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_EQ(merged.code, 0) << merged.err << test::read_bytes(out1);
  EXPECT_EQ(results(merged.out), results(whole.out));
  // One split, one run id, on every machine; another split, another id.
  const auto run_of = [](const std::string& json) { return nlohmann::json::parse(json).value("run", ""); };
  EXPECT_EQ(run_of(merged.out), run_of(pool.out));
  EXPECT_NE(run_of(merged.out), run_of(whole.out));

  for (const char* bad : {"--shard 2/2", "--shard 1", "--shard -1/2", "--shard 0/2 --merge", "--shards 3 --shard 0/2"}) {
    CliRun r = binpick_cli(dir, common + " --log '" + by_hand + "' " + bad);
    EXPECT_EQ(r.code, 2) << bad << r.err;
    EXPECT_NE(r.err.find("--shard"), std::string::npos) << bad << r.err;
  }
  CliRun no_store = binpick_cli(dir, common + " --shard 0/2");
  EXPECT_EQ(no_store.code, 2);
  EXPECT_NE(no_store.err.find("--log"), std::string::npos) << no_store.err;
}

// Three cells on one store: two share a grasp's truth, the third does not. Learning
// tells them apart, publishes per cell and pooled, and the status shows what each cell
// runs.
TEST_F(PostgresLog, TheFleetLearnsPerCellOrPooledAndPublishesWhatEachCellRuns) {
  TempDir dir;
  const std::string grasps = dir.file("t_part.grasps.yaml");
  save_grasp_database(test::make_grasp_db(4, 2), grasps);
  const std::string url = server().new_database("fleet_learn");
  {
    auto log = ExperienceLog::open(url, Mode::Create);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(0, 1);
    std::vector<AttemptRecord> batch;
    for (const char* cell : {"north", "south", "west"}) {
      for (int i = 0; i < 1200; ++i) {
        const int g = i % 4;
        // g001 holds well in north and south, badly in west (its bin is steeper, say).
        const double p = g == 1 ? (std::string(cell) == "west" ? 0.2 : 0.85) : 0.4 + 0.1 * g;
        AttemptRecord a = make_attempt("g00" + std::to_string(g), u(rng) < p);
        a.cell = cell;
        batch.push_back(a);
      }
      PickRecord pick;
      pick.cell = cell;
      pick.status = "solved";
      pick.executed = true;
      pick.success = true;
      pick.cycle_s = 7.2;
      log.record_pick(pick, {});
    }
    log.record_batch(batch);
  }
  const std::string learn = "learn --log '" + url + "' --grasps " + grasps + " --n-crit 30 ";
  // North and south agree: pooling them is justified.
  CliRun two = binpick_cli(dir, learn + "--cells north,south --pooled --json");
  ASSERT_EQ(two.code, 0) << two.err;
  const nlohmann::json j2 = nlohmann::json::parse(two.out);
  EXPECT_TRUE(j2["agreement"]["pooling_justified"].get<bool>()) << j2["agreement"].dump(2);
  ASSERT_EQ(j2["sets"].size(), 1u);
  EXPECT_EQ(j2["sets"][0]["attempts"], 2400);
  // With west, the cells disagree on g001 and only there.
  CliRun three = binpick_cli(dir, learn + "--publish --json");
  ASSERT_EQ(three.code, 0) << three.err;
  const nlohmann::json j3 = nlohmann::json::parse(three.out);
  EXPECT_FALSE(j3["agreement"]["pooling_justified"].get<bool>());
  EXPECT_EQ(j3["agreement"]["cells_disagree_on"], nlohmann::json::array({"g001"}));
  ASSERT_EQ(j3["sets"].size(), 3u);  // one per cell
  ASSERT_EQ(j3["published"].size(), 3u);
  auto rank_of = [](const nlohmann::json& set, const std::string& id) {
    for (const auto& g : set["grasps"]) {
      if (g["id"] == id) return g["priority_new"].get<int>();
    }
    return -1;
  };
  // north ranks g001 first, west last.
  EXPECT_EQ(rank_of(j3["sets"][0], "g001"), 1) << j3["sets"][0].dump(2);
  EXPECT_EQ(j3["sets"][2]["cell"], "west");
  EXPECT_GT(rank_of(j3["sets"][2], "g001"), 1);
  {
    const auto log = ExperienceLog::open(url, Mode::ReadOnly);
    const auto west = log.priority_set_in_force("west", "t_part");
    ASSERT_TRUE(west);
    EXPECT_EQ(west->cell, "west");
    const GraspDatabase db = parse_grasp_database(west->grasps, "published set");
    EXPECT_EQ(db.priority_set, "updated-1");
    EXPECT_GT(db.find("g001")->priority, 1);
    EXPECT_NE(west->provenance.find("\"cells_disagree_on\":[\"g001\"]"), std::string::npos) << west->provenance;
    EXPECT_FALSE(log.priority_set_in_force("east", "t_part"));
    EXPECT_FALSE(log.priority_set_in_force("west", "other_part"));
  }
  // A pooled set over every cell is the fleet's, newer than each cell's own.
  CliRun pooled = binpick_cli(dir, learn + "--pooled --publish");
  ASSERT_EQ(pooled.code, 0) << pooled.err;
  EXPECT_NE(pooled.out.find("the cells disagree on 1 grasps (g001)"), std::string::npos) << pooled.out;
  EXPECT_NE(pooled.out.find("for every cell"), std::string::npos) << pooled.out;
  const auto log = ExperienceLog::open(url, Mode::ReadOnly);
  const auto fleet = log.priority_set_in_force("west", "t_part");
  ASSERT_TRUE(fleet);
  EXPECT_EQ(fleet->cell, "");
  EXPECT_EQ(log.published_priority_sets().size(), 4u);
  EXPECT_EQ(log.priority_set_in_force("a_new_cell", "t_part")->id, fleet->id);

  CliRun status = binpick_cli(dir, "fleet status --log '" + url + "' --json");
  ASSERT_EQ(status.code, 0) << status.err;
  const nlohmann::json js = nlohmann::json::parse(status.out);
  ASSERT_EQ(js["cells"].size(), 3u);
  const auto& north = js["cells"][0];
  EXPECT_EQ(north["cell"], "north");
  EXPECT_EQ(north["attempts"], 1200);
  EXPECT_EQ(north["picks_with_a_part"], 1);
  EXPECT_EQ(north["priority_sets_in_force"]["t_part"]["id"], fleet->id);
  const double rate = north["success_rate"].get<double>();
  EXPECT_LT(north["success_rate_ci95"][0].get<double>(), rate);
  EXPECT_GT(north["success_rate_ci95"][1].get<double>(), rate);
  CliRun text = binpick_cli(dir, "fleet status --log '" + url + "'");
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("3 cells, 4 priority sets published"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("the fleet's"), std::string::npos) << text.out;

  // Bad input: an unknown cell, --out with several sets.
  CliRun unknown = binpick_cli(dir, learn + "--cells north,nowhere");
  EXPECT_EQ(unknown.code, 2);
  EXPECT_NE(unknown.err.find("no attempts of cell 'nowhere'"), std::string::npos) << unknown.err;
  CliRun many = binpick_cli(dir, learn + "--cells north,south --out " + dir.file("x.yaml"));
  EXPECT_EQ(many.code, 2);
  EXPECT_NE(many.err.find("one set per cell"), std::string::npos) << many.err;
}

}  // namespace
}  // namespace binpick
