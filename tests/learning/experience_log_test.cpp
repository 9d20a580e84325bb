#include "binpick/learning/experience_log.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <set>
#include <random>
#include <sstream>
#include <thread>

#include "binpick/core/error.h"
#include "learning/crash_record.h"
#include "learning/crash_test.h"
#include "learning/learning_test_util.h"

namespace binpick {
namespace {

using test::make_attempt;
using test::snapshot;
using test::TempDir;
using test::expect_same;

std::string error_of(const std::string& path, ExperienceLog::Mode mode) {
  try {
    ExperienceLog::open(path, mode);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Runs SQL on a file with the raw SQLite API, to build the files binpick must refuse.
void raw_sql(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  char* err = nullptr;
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err);
  EXPECT_EQ(rc, SQLITE_OK) << (err ? err : "");
  sqlite3_free(err);
  sqlite3_close(db);
}

TEST(ExperienceLog, RecordAndReadBack) {
  TempDir dir;
  auto log = ExperienceLog::open(dir.file("a.bplog"), ExperienceLog::Mode::Create);
  EXPECT_EQ(log.schema_version(), ExperienceLog::kSchemaVersion);
  AttemptRecord a = make_attempt("g007", false);
  a.failure_reason = FailureReason::ApproachBlocked;
  a.notes = "bin nearly empty; 'quoted'";
  a.base_from_object = make_pose({0.5, -0.2, 0.1}, Eigen::Quaterniond(Eigen::AngleAxisd(1.1, Eigen::Vector3d::UnitY())));
  const std::int64_t id1 = log.record(a);
  a.time = "2026-02-02T02:02:02.000Z";
  const std::int64_t id2 = log.record(a);
  EXPECT_GT(id2, id1);
  const auto back = log.attempt(id1);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->id, id1);
  EXPECT_EQ(back->time.size(), 24u);  // filled by the log
  expect_same(*back, a);
  EXPECT_EQ(log.attempt(id2)->time, "2026-02-02T02:02:02.000Z");
  EXPECT_FALSE(log.attempt(id2 + 1));
  EXPECT_EQ(log.count(), 2);
  EXPECT_EQ(log.integrity_check(), "ok");
}

TEST(ExperienceLog, FiltersCountsAndSets) {
  TempDir dir;
  auto log = ExperienceLog::open(dir.file("a.bplog"), ExperienceLog::Mode::Create);
  std::vector<AttemptRecord> batch;
  for (int i = 0; i < 30; ++i) {
    AttemptRecord a = make_attempt(i % 3 == 0 ? "g000" : "g001", i % 2 == 0, i < 20 ? "baseline" : "updated-1");
    if (i >= 25) a.object = "bracket";
    if (i % 5 == 0) a.cell = "cell2";
    batch.push_back(a);
  }
  const auto ids = log.record_batch(batch);
  ASSERT_EQ(ids.size(), 30u);
  for (size_t i = 1; i < ids.size(); ++i) EXPECT_EQ(ids[i], ids[i - 1] + 1);
  AttemptFilter f;
  f.priority_set = "baseline";
  EXPECT_EQ(log.count(f), 20);
  f.object = "bracket";
  EXPECT_EQ(log.count(f), 0);
  AttemptFilter g;
  g.object = "bracket";
  EXPECT_EQ(log.count(g), 5);
  AttemptFilter c;
  c.cell = "cell2";
  EXPECT_EQ(log.count(c), 6);
  AttemptFilter m;
  m.min_id = ids[10];
  EXPECT_EQ(log.count(m), 20);
  EXPECT_EQ(log.priority_sets(), (std::vector<std::string>{"baseline", "updated-1"}));
  EXPECT_EQ(log.objects(), (std::vector<std::string>{"bracket", "t_part"}));
  const auto counts = log.outcome_counts();
  ASSERT_EQ(counts.size(), 2u);
  EXPECT_EQ(counts[0].grasp_id, "g000");
  EXPECT_EQ(counts[0].trials, 10);
  EXPECT_EQ(counts[0].successes, 5);  // i = 0, 6, 12, 18, 24
  EXPECT_EQ(counts[1].trials, 20);
  EXPECT_EQ(counts[1].successes, 10);
  std::vector<std::int64_t> seen;
  log.for_each_outcome(f = AttemptFilter{}, [&](const OutcomeRow& r) { seen.push_back(r.id); });
  EXPECT_EQ(seen, ids);  // id order
  EXPECT_EQ(log.attempts(g).size(), 5u);
}

TEST(ExperienceLog, InvalidRecordsAndReadOnly) {
  TempDir dir;
  const std::string path = dir.file("a.bplog");
  {
    auto log = ExperienceLog::open(path, ExperienceLog::Mode::Create);
    AttemptRecord a = make_attempt("", true);
    EXPECT_THROW(log.record(a), InputError);
    a = make_attempt("g1", true);
    a.planning_time_ms = std::nan("");
    EXPECT_THROW(log.record(a), InputError);
    a = make_attempt("g1", true);
    a.failure_reason = FailureReason::NoIk;
    EXPECT_THROW(log.record(a), InputError);
    // A batch with one bad record records nothing.
    EXPECT_THROW(log.record_batch({make_attempt("g1", true), make_attempt("", false)}), InputError);
    EXPECT_EQ(log.count(), 0);
    log.record(make_attempt("g1", true));
  }
  auto ro = ExperienceLog::open(path, ExperienceLog::Mode::ReadOnly);
  EXPECT_TRUE(ro.read_only());
  EXPECT_THROW(ro.record(make_attempt("g1", true)), InputError);
  EXPECT_THROW(ro.record_batch({make_attempt("g1", true)}), InputError);
  EXPECT_EQ(ro.count(), 1);
}

TEST(ExperienceLog, CreateNeverOverwrites) {
  TempDir dir;
  const std::string path = dir.file("a.bplog");
  { ExperienceLog::open(path, ExperienceLog::Mode::Create).record(make_attempt("g1", true)); }
  const auto before = snapshot(path);
  EXPECT_NE(error_of(path, ExperienceLog::Mode::Create).find("already exists"), std::string::npos);
  EXPECT_EQ(snapshot(path), before);
  // OpenOrCreate opens the existing log and keeps its attempts.
  EXPECT_EQ(ExperienceLog::open(path, ExperienceLog::Mode::OpenOrCreate).count(), 1);
  EXPECT_NE(error_of(dir.file("missing.bplog"), ExperienceLog::Mode::ReadOnly).find("no such"), std::string::npos);
  EXPECT_NE(error_of(dir.file("missing.bplog"), ExperienceLog::Mode::OpenExisting).find("no such"), std::string::npos);
  EXPECT_NE(error_of(dir.path(), ExperienceLog::Mode::OpenOrCreate).find("not a regular file"), std::string::npos);
}

TEST(ExperienceLog, EmptyFileBecomesANewLogOnlyWhenCreating) {
  TempDir dir;
  const std::string path = dir.file("empty.bplog");
  test::write_bytes(path, "");
  EXPECT_NE(error_of(path, ExperienceLog::Mode::ReadOnly).find("the file is empty"), std::string::npos);
  EXPECT_NE(error_of(path, ExperienceLog::Mode::OpenExisting).find("the file is empty"), std::string::npos);
  EXPECT_EQ(test::read_bytes(path), "");
  auto log = ExperienceLog::open(path, ExperienceLog::Mode::OpenOrCreate);
  log.record(make_attempt("g1", true));
  EXPECT_EQ(log.count(), 1);
}

TEST(ExperienceLog, ForeignFilesAreRefusedAndUntouched) {
  TempDir dir;
  const std::string text = dir.file("notes.txt");
  test::write_bytes(text, "grasp_id,outcome\ng1,1\n");
  std::string noise(8192, '\0');
  std::mt19937_64 rng(3);
  for (char& c : noise) c = static_cast<char>(rng());
  const std::string random = dir.file("random.bin");
  test::write_bytes(random, noise);
  const std::string other_db = dir.file("other.sqlite");
  raw_sql(other_db, "CREATE TABLE parts (name TEXT); INSERT INTO parts VALUES ('bolt');");
  const std::string no_meta = dir.file("no_meta.sqlite");
  raw_sql(no_meta, "PRAGMA application_id = " + std::to_string(ExperienceLog::kApplicationId) +
                       "; CREATE TABLE attempts (id INTEGER);");
  for (const std::string& path : {text, random, other_db, no_meta}) {
    const auto before = snapshot(path);
    for (auto mode : {ExperienceLog::Mode::ReadOnly, ExperienceLog::Mode::OpenExisting,
                      ExperienceLog::Mode::OpenOrCreate, ExperienceLog::Mode::Create}) {
      const std::string e = error_of(path, mode);
      EXPECT_FALSE(e.empty()) << path;
      EXPECT_EQ(e.rfind(path, 0), 0u) << e;  // names the file
    }
    EXPECT_EQ(snapshot(path), before) << path;
  }
  EXPECT_NE(error_of(text, ExperienceLog::Mode::ReadOnly).find("not an SQLite database"), std::string::npos);
  EXPECT_NE(error_of(other_db, ExperienceLog::Mode::OpenExisting).find("application id 0x00000000"), std::string::npos);
  EXPECT_NE(error_of(no_meta, ExperienceLog::Mode::ReadOnly).find("no meta table"), std::string::npos);
}

TEST(ExperienceLog, NewerSchemaIsRefused) {
  TempDir dir;
  const std::string path = dir.file("future.bplog");
  { ExperienceLog::open(path, ExperienceLog::Mode::Create).record(make_attempt("g1", true)); }
  raw_sql(path, "UPDATE meta SET value = '99' WHERE key = 'schema_version'");
  const auto before = snapshot(path);
  for (auto mode : {ExperienceLog::Mode::ReadOnly, ExperienceLog::Mode::OpenExisting, ExperienceLog::Mode::OpenOrCreate}) {
    const std::string e = error_of(path, mode);
    EXPECT_NE(e.find("schema version 99 is newer"), std::string::npos) << e;
  }
  EXPECT_EQ(snapshot(path), before);
}

TEST(ExperienceLog, MigratesVersionOneOnlyWhenWriting) {
  TempDir dir;
  const std::string path = dir.file("v1.bplog");
  // A version-1 file as binpick 0.1 wrote it: no index.
  raw_sql(path, "PRAGMA application_id = " + std::to_string(ExperienceLog::kApplicationId) +
                    "; PRAGMA journal_mode = WAL;"
                    "CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);"
                    "INSERT INTO meta VALUES ('schema_version', '1');"
                    "CREATE TABLE attempts (id INTEGER PRIMARY KEY AUTOINCREMENT, time TEXT NOT NULL,"
                    " cell TEXT NOT NULL DEFAULT '', object TEXT NOT NULL DEFAULT '',"
                    " base_from_object TEXT NOT NULL DEFAULT '', pose_score REAL NOT NULL DEFAULT 0,"
                    " candidates TEXT NOT NULL DEFAULT '', grasp_id TEXT NOT NULL, policy TEXT NOT NULL DEFAULT '',"
                    " priority_set TEXT NOT NULL DEFAULT '', planning_status TEXT NOT NULL DEFAULT '',"
                    " planning_time_ms REAL NOT NULL DEFAULT 0, success INTEGER NOT NULL CHECK (success IN (0, 1)),"
                    " failure_reason TEXT NOT NULL DEFAULT 'none', motion_time_s REAL NOT NULL DEFAULT 0,"
                    " notes TEXT NOT NULL DEFAULT '');"
                    "INSERT INTO attempts (time, grasp_id, success) VALUES ('2025-01-01T00:00:00Z', 'g5', 1);");
  const auto before = snapshot(path);
  {
    auto ro = ExperienceLog::open(path, ExperienceLog::Mode::ReadOnly);
    EXPECT_EQ(ro.schema_version(), 1);
    ASSERT_EQ(ro.attempts().size(), 1u);
    EXPECT_EQ(ro.attempts()[0].grasp_id, "g5");
    EXPECT_EQ(ro.attempts()[0].run, "");
    EXPECT_EQ(ro.attempts()[0].pick_id, 0);
    // A file older than runs holds none: a run filter says so rather than match nothing.
    AttemptFilter by_run;
    by_run.run = "exp";
    try {
      ro.count(by_run);
      ADD_FAILURE() << "a run filter on a schema-1 file";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("holds no runs"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(snapshot(path), before);
  {
    auto rw = ExperienceLog::open(path, ExperienceLog::Mode::OpenExisting);
    EXPECT_EQ(rw.schema_version(), ExperienceLog::kSchemaVersion);
    // The old attempt has a uid of the file's own now, distinct from new ones.
    const std::string old_uid = rw.attempts()[0].uid;
    EXPECT_FALSE(old_uid.empty());
    rw.record(make_attempt("g6", false));
    EXPECT_EQ(rw.count(), 2);
    EXPECT_NE(rw.attempts()[1].uid, old_uid);
    // The migrated file takes pick records.
    PickRecord p;
    p.status = "solved";
    p.executed = true;
    EXPECT_GT(rw.record_pick(p, {make_attempt("g7", false)}), 0);
    EXPECT_EQ(rw.count(), 3);
    EXPECT_EQ(rw.picks().size(), 1u);
    EXPECT_EQ(rw.attempts()[2].pick_id, rw.picks()[0].id);
    AttemptFilter by_run;
    by_run.run = "exp";
    EXPECT_EQ(rw.count(by_run), 0);
  }
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, "SELECT count(*) FROM sqlite_master WHERE name = 'attempts_by_set_grasp'", -1, &st,
                               nullptr),
            SQLITE_OK);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int(st, 0), 1);
  sqlite3_finalize(st);
  sqlite3_close(db);
  EXPECT_EQ(ExperienceLog::open(path, ExperienceLog::Mode::ReadOnly).schema_version(), ExperienceLog::kSchemaVersion);
}

// A record is identified by its uid: storing it again (a retry after a crash or a lost
// answer) returns its id and adds nothing.
TEST(ExperienceLog, ARetriedRecordIsStoredOnce) {
  TempDir dir;
  auto log = ExperienceLog::open(dir.file("retry.bplog"), ExperienceLog::Mode::Create);
  AttemptRecord a = make_attempt("g1", true);
  a.uid = new_record_uid();
  const std::int64_t id = log.record(a);
  EXPECT_EQ(log.record(a), id);
  std::vector<AttemptRecord> batch = {make_attempt("g2", false), a, make_attempt("g3", true)};
  batch[0].uid = new_record_uid();
  batch[2].uid = new_record_uid();
  const auto ids = log.record_batch(batch);
  EXPECT_EQ(ids[1], id);
  EXPECT_EQ(log.record_batch(batch), ids);
  EXPECT_EQ(log.count(), 3);
  log.record(make_attempt("g4", true));  // no uid: a new one per call, so two attempts
  log.record(make_attempt("g4", true));
  EXPECT_EQ(log.count(), 5);
  PickRecord p;
  p.uid = "pick-7";
  p.status = "no_feasible_grasp";
  p.reason = FailureReason::NoFeasibleGrasp;
  const std::int64_t pid = log.record_pick(p, {});
  EXPECT_EQ(log.record_pick(p, {}), pid);
  EXPECT_EQ(log.picks().size(), 1u);
  EXPECT_EQ(log.attempt(id)->uid, a.uid);
  EXPECT_EQ(log.integrity_check(), "ok");
  // uids are UUIDs (version 4), never repeated.
  std::set<std::string> seen;
  for (int i = 0; i < 1000; ++i) seen.insert(new_record_uid());
  EXPECT_EQ(seen.size(), 1000u);
  EXPECT_EQ(a.uid.size(), 36u);
  EXPECT_EQ(a.uid[14], '4');
}

// A file holds published priority sets as a server does: the newest for the cell or for
// every cell is in force.
TEST(ExperienceLog, PublishedPrioritySetsInForce) {
  TempDir dir;
  auto log = ExperienceLog::open(dir.file("sets.bplog"), ExperienceLog::Mode::Create);
  EXPECT_FALSE(log.priority_set_in_force("cell1", "t_part"));
  PublishedPrioritySet own;
  own.cell = "cell1";
  own.object = "t_part";
  own.name = "updated-1";
  own.grasps = format_grasp_database(test::make_grasp_db(3));
  const std::int64_t a = log.publish_priority_set(own);
  PublishedPrioritySet fleet = own;
  fleet.cell = "";
  fleet.name = "updated-2";
  EXPECT_EQ(log.priority_set_in_force("cell1", "t_part")->id, a);
  EXPECT_FALSE(log.priority_set_in_force("cell2", "t_part"));
  const std::int64_t b = log.publish_priority_set(fleet);
  EXPECT_GT(b, a);
  EXPECT_EQ(log.priority_set_in_force("cell1", "t_part")->name, "updated-2");
  EXPECT_EQ(log.priority_set_in_force("cell2", "t_part")->id, b);
  EXPECT_FALSE(log.priority_set_in_force("cell1", "other"));
  const auto all = log.published_priority_sets();
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].id, a);
  EXPECT_FALSE(all[0].published.empty());
  EXPECT_EQ(parse_grasp_database(all[1].grasps, "set").grasps.size(), 3u);
  PublishedPrioritySet empty = own;
  empty.grasps.clear();
  EXPECT_THROW(log.publish_priority_set(empty), InputError);
}

TEST(ExperienceLog, PickRecordsAndTheirAttemptsAreOneTransactionAndGiveTheCellsFigures) {
  TempDir dir;
  const std::string path = dir.file("picks.bplog");
  auto log = ExperienceLog::open(path, ExperienceLog::Mode::Create);
  PickRecord picked;
  picked.cell = "platform1";
  picked.scan = "0001";
  picked.object = "t_part";
  picked.priority_set = "baseline";
  picked.estimates = 5;
  picked.candidates_tried = 2;
  picked.status = "solved";
  picked.executed = true;
  picked.success = true;
  picked.scan_s = 1;
  picked.plan_s = 0.2;
  picked.motion_s = 2.8;
  picked.cycle_s = 7;
  AttemptRecord ok = make_attempt("g1", true);
  std::vector<std::int64_t> ids;
  const std::int64_t id = log.record_pick(picked, {make_attempt("g2", false), ok}, &ids);
  EXPECT_EQ(ids.size(), 2u);
  PickRecord none;  // nothing feasible: a pick without attempts
  none.scan = "0002";
  none.status = "no_feasible_grasp";
  none.reason = FailureReason::NoFeasibleGrasp;
  none.cycle_s = 1.1;
  log.record_pick(none, {});
  PickRecord empty;  // an empty bin: a cycle, not a pick of a part
  empty.status = "no_object";
  empty.cycle_s = 1.0;
  log.record_pick(empty, {});
  // A bad record is refused whole: no pick and none of its attempts are written.
  PickRecord bad = picked;
  bad.executed = false;
  EXPECT_THROW(log.record_pick(bad, {make_attempt("g3", false)}), InputError);
  bad = picked;
  bad.cycle_s = std::nan("");
  EXPECT_THROW(log.record_pick(bad, {make_attempt("g3", false)}), InputError);
  EXPECT_THROW(log.record_pick(picked, {make_attempt("", false)}), InputError);
  EXPECT_EQ(log.count(), 2);

  const auto picks = log.picks();
  ASSERT_EQ(picks.size(), 3u);
  EXPECT_EQ(picks[0].id, id);
  EXPECT_EQ(picks[0].scan, "0001");
  EXPECT_EQ(picks[0].attempts, 2);
  EXPECT_EQ(picks[0].candidates_tried, 2);
  EXPECT_TRUE(picks[0].success);
  EXPECT_DOUBLE_EQ(picks[0].cycle_s, 7);
  EXPECT_FALSE(picks[0].time.empty());
  EXPECT_EQ(picks[1].reason, FailureReason::NoFeasibleGrasp);
  EXPECT_EQ(picks[1].attempts, 0);
  const PickTotals t = log.pick_totals();
  EXPECT_EQ(t.picks, 3);
  EXPECT_EQ(t.with_part, 2);
  EXPECT_EQ(t.picked, 1);
  EXPECT_DOUBLE_EQ(t.cycle_s, 9.1);
  EXPECT_DOUBLE_EQ(t.success_rate(), 0.5);
  EXPECT_NEAR(t.picks_per_hour(), 3600.0 / 9.1, 1e-9);
  AttemptFilter f;
  f.priority_set = "baseline";
  EXPECT_EQ(log.pick_totals(f).picks, 1);
  // The attempts point at their pick.
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, "SELECT count(*) FROM attempts WHERE pick_id = ?1", -1, &st, nullptr), SQLITE_OK);
  sqlite3_bind_int64(st, 1, id);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int(st, 0), 2);
  sqlite3_finalize(st);
  sqlite3_close(db);
}

TEST(ExperienceLog, DamagedFileGivesAClearErrorAndIsUntouched) {
  TempDir dir;
  const std::string path = dir.file("damaged.bplog");
  {
    auto log = ExperienceLog::open(path, ExperienceLog::Mode::Create);
    std::vector<AttemptRecord> batch;
    for (int i = 0; i < 3000; ++i) batch.push_back(test::crash_record(0, i));
    log.record_batch(batch);
  }
  std::string bytes = test::read_bytes(path);
  ASSERT_GT(bytes.size(), 100000u);
  // Garbage over the middle of the file: b-tree pages of the attempts table.
  for (size_t i = bytes.size() / 3; i < 2 * bytes.size() / 3; ++i) bytes[i] = '\xff';
  test::write_bytes(path, bytes);
  const auto before = snapshot(path);
  std::string message;
  try {
    auto log = ExperienceLog::open(path, ExperienceLog::Mode::ReadOnly);
    log.outcome_counts();
  } catch (const InputError& e) {
    message = e.what();
  }
  EXPECT_NE(message.find("damaged"), std::string::npos) << message;
  EXPECT_EQ(message.rfind(path, 0), 0u);
  try {
    auto log = ExperienceLog::open(path, ExperienceLog::Mode::OpenExisting);
    EXPECT_NE(log.integrity_check(), "ok");
  } catch (const InputError&) {
  }
  EXPECT_EQ(test::read_bytes(path), before.bytes);
  // A damaged header is not even an SQLite file any more.
  std::string header = bytes;
  for (size_t i = 0; i < 16; ++i) header[i] = 'X';
  test::write_bytes(path, header);
  EXPECT_NE(error_of(path, ExperienceLog::Mode::OpenOrCreate).find("not an SQLite database"), std::string::npos);
  EXPECT_EQ(test::read_bytes(path), header);
}

TEST(ExperienceLog, ReadingNeverChangesTheFile) {
  TempDir dir;
  const std::string path = dir.file("a.bplog");
  {
    auto log = ExperienceLog::open(path, ExperienceLog::Mode::Create);
    for (int i = 0; i < 50; ++i) log.record(make_attempt("g00" + std::to_string(i % 4), i % 3 != 0));
  }
  const auto before = snapshot(path);
  {
    auto log = ExperienceLog::open(path, ExperienceLog::Mode::ReadOnly);
    log.attempts();
    log.outcome_counts();
    log.priority_sets();
    EXPECT_EQ(log.integrity_check(), "ok");
  }
  EXPECT_EQ(snapshot(path), before);
}

TEST(ExperienceLog, ReadersRunWhileACellWrites) {
  TempDir dir;
  const std::string path = dir.file("a.bplog");
  auto writer = ExperienceLog::open(path, ExperienceLog::Mode::Create);
  writer.record(make_attempt("g1", true));
  std::atomic<bool> done{false};
  std::atomic<int> reads{0};
  std::string reader_error;
  std::thread reader([&] {
    try {
      std::int64_t last = 0;
      while (!done) {
        auto log = ExperienceLog::open(path, ExperienceLog::Mode::ReadOnly);
        const std::int64_t n = log.count();
        if (n < last) reader_error = "count went backwards";
        last = n;
        log.outcome_counts();
        ++reads;
      }
    } catch (const std::exception& e) {
      reader_error = e.what();
    }
  });
  for (int i = 0; i < 200; ++i) writer.record_batch({make_attempt("g1", true), make_attempt("g2", false)});
  while (reads < 3) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  done = true;
  reader.join();
  EXPECT_EQ(reader_error, "");
  EXPECT_EQ(writer.count(), 401);
}

// The durability promise, tested the hard way: a writer process is killed with SIGKILL
// at random (seeded) instants, 25 times (half of them before it has promised anything), appending to the same log each time. After
// every kill the log must open, pass PRAGMA integrity_check, and hold every attempt
// whose record() had returned, field for field.
TEST(ExperienceLogCrash, KilledWriterNeverLosesAReturnedAttempt) {
  TempDir dir;
  std::size_t promised = 0;
  test::kill_writer_rounds(dir.file("crash.bplog"), 25, 20260301, &promised);
  EXPECT_GE(promised, 12u);
  RecordProperty("promised_attempts", static_cast<int>(promised));
}

// A process killed inside a rollback-journal transaction (where a log's creation runs)
// leaves the file and a hot journal. Readers used to refuse it ("attempt to write a
// readonly database") and Create refused it as existing; SQLite must roll it back first.
TEST(ExperienceLogCrash, HotJournalFromAKilledCreationIsRolledBack) {
  TempDir dir;
  const std::string path = dir.file("killed.bplog");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    sqlite3* db = nullptr;
    if (sqlite3_open(path.c_str(), &db) != SQLITE_OK) ::_exit(1);
    // A transaction large enough to spill pages into the file before its commit.
    sqlite3_exec(db, "PRAGMA cache_size = 10; BEGIN IMMEDIATE; CREATE TABLE t (x BLOB);", nullptr, nullptr, nullptr);
    for (int i = 0; i < 200; ++i) sqlite3_exec(db, "INSERT INTO t VALUES (randomblob(4000))", nullptr, nullptr, nullptr);
    ::kill(::getpid(), SIGKILL);
    ::_exit(2);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the writer was not killed";
  struct stat st {};
  ASSERT_EQ(::stat((path + "-journal").c_str(), &st), 0) << "no hot journal left";
  ASSERT_GT(st.st_size, 0);
  try {
    ExperienceLog::open(path, ExperienceLog::Mode::ReadOnly);
    ADD_FAILURE() << "an empty file opened as a log";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the file is empty"), std::string::npos) << e.what();
  }
  // The creation is simply done again.
  ExperienceLog log = ExperienceLog::open(path, ExperienceLog::Mode::Create);
  log.record(test::crash_record(0, 1));
  EXPECT_EQ(log.count(), 1);
  EXPECT_EQ(log.integrity_check(), "ok");
}

// A log archived without its -shm into a folder the reader may not write (checked as a
// user other than root, who may write anywhere).
TEST(ExperienceLog, ReadOnlyFolderWithoutShmIsReadable) {
  TempDir dir;
  const std::string path = dir.file("archived.bplog");
  {
    ExperienceLog log = ExperienceLog::open(path, ExperienceLog::Mode::Create);
    log.record(test::crash_record(0, 1));
    log.record(test::crash_record(0, 2));
  }
  struct stat st {};
  ASSERT_NE(::stat((path + "-shm").c_str(), &st), 0) << "a closed log leaves no -shm";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::chmod(path.c_str(), 0444);
    ::chmod(dir.path().c_str(), 0555);
    if (::getuid() == 0 && (::setgid(65534) != 0 || ::setuid(65534) != 0)) ::_exit(3);
    try {
      const ExperienceLog log = ExperienceLog::open(path, ExperienceLog::Mode::ReadOnly);
      ::_exit(log.count() == 2 && log.attempts().size() == 2 ? 0 : 4);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s\n", e.what());
      ::_exit(5);
    }
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ::chmod(dir.path().c_str(), 0755);
  ASSERT_TRUE(WIFEXITED(status));
  if (WEXITSTATUS(status) == 3) GTEST_SKIP() << "cannot drop root to check a read-only folder";
  EXPECT_EQ(WEXITSTATUS(status), 0) << "the log could not be read from a read-only folder";
}

}  // namespace
}  // namespace binpick
