// The cell's outbox writer against a real PostgreSQL server: records arrive in order
// and once, the cell keeps recording while the server is down, and a fleet of cell
// processes (one killed, the server stopped mid-run) loses nothing and doubles nothing.
#include "binpick/learning/outbox_writer.h"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

#include "binpick/core/error.h"
#include "binpick/learning/priority_set_follower.h"
#include "learning/learning_test_util.h"
#include "learning/postgres_fixture.h"

namespace binpick {
namespace {

using test::make_attempt;
using test::TempDir;
using Mode = ExperienceLog::Mode;

class Outbox : public test::WithPostgresServer {};

OutboxOptions quick(const std::string& outbox) {
  OutboxOptions o;
  o.outbox = outbox;
  o.store.connect_timeout_s = 2;
  o.retry_s = 0.05;
  o.max_retry_s = 0.5;
  return o;
}

TEST_F(Outbox, RecordsReachTheStoreInTheOrderTheCellMadeThem) {
  TempDir dir;
  const std::string url = server().new_database("in_order");
  std::vector<std::string> made;
  {
    OutboxWriter w(url, quick(dir.file("cell.outbox")));
    for (int k = 0; k < 40; ++k) {
      std::vector<AttemptRecord> attempts = {make_attempt("g" + std::to_string(k % 3), k % 2 == 0),
                                             make_attempt("g9", false)};
      attempts[0].time = "2026-12-18T00:00:" + std::string(k < 10 ? "0" : "") + std::to_string(k) + ".000Z";
      for (AttemptRecord& a : attempts) {
        a.uid = new_record_uid();
        made.push_back(a.uid);
      }
      if (k % 3 == 0) {
        PickRecord p;
        p.status = "solved";
        p.executed = true;
        w.record_pick(p, attempts);
      } else {
        w.record_batch(attempts);
      }
    }
    ASSERT_TRUE(w.flush(60)) << w.status().last_error;
    const OutboxStatus s = w.status();
    EXPECT_EQ(s.queued_records, 0);
    EXPECT_EQ(s.sent_records, 80 + 14);  // 80 attempts and 14 picks
    EXPECT_TRUE(s.store_reachable);
  }
  auto log = ExperienceLog::open(url, Mode::ReadOnly);
  std::vector<std::string> stored;
  std::vector<std::string> times;
  log.for_each_attempt({}, [&](const AttemptRecord& a) {
    stored.push_back(a.uid);
    times.push_back(a.time);
  });
  EXPECT_EQ(stored, made);
  EXPECT_EQ(times[2], "2026-12-18T00:00:01.000Z");  // the cell's time, not the sending time
  EXPECT_EQ(log.picks().size(), 14u);
  EXPECT_EQ(log.integrity_check(), "ok");
}

TEST_F(Outbox, TheCellKeepsRecordingWhileTheServerIsDownAndNothingIsLostOrDoubled) {
  TempDir dir;
  const std::string url = server().new_database("down");
  const std::string outbox = dir.file("cell.outbox");
  {
    OutboxWriter w(url, quick(outbox));
    w.record(make_attempt("g1", true));
    ASSERT_TRUE(w.flush(30));
    server().stop();
    for (int i = 0; i < 200; ++i) w.record(make_attempt("g2", i % 2 == 0));  // returns: the server is not waited for
    EXPECT_FALSE(w.flush(1.5));
    const OutboxStatus s = w.status();
    EXPECT_EQ(s.queued_records, 200);
    EXPECT_FALSE(s.store_reachable);
    EXPECT_FALSE(s.last_error.empty());
  }
  // The writer is gone with 200 records queued; a new one on the same outbox sends them.
  server().start();
  {
    OutboxWriter w(url, quick(outbox));
    EXPECT_EQ(w.status().queued_records, 200);
    ASSERT_TRUE(w.flush(60)) << w.status().last_error;
  }
  auto log = ExperienceLog::open(url, Mode::ReadOnly);
  EXPECT_EQ(log.count(), 201);
  std::set<std::string> uids;
  log.for_each_attempt({}, [&](const AttemptRecord& a) { uids.insert(a.uid); });
  EXPECT_EQ(uids.size(), 201u);
}

TEST_F(Outbox, AStoreThatRefusesTheCellKeepsTheRecordsQueued) {
  TempDir dir;
  const std::string url = server().new_database("refuses");
  { ExperienceLog::open(url, Mode::Create).record(make_attempt("g0", true)); }
  server().sql("refuses", "UPDATE meta SET value = '3' WHERE key = 'schema_version'");
  OutboxWriter w(url, quick(dir.file("cell.outbox")));
  w.record(make_attempt("g1", true));
  EXPECT_FALSE(w.flush(1.0));
  EXPECT_NE(w.status().last_error.find("--migrate"), std::string::npos) << w.status().last_error;
  EXPECT_EQ(w.status().queued_records, 1);
  server().sql("refuses", "UPDATE meta SET value = '" + std::to_string(ExperienceLog::kSchemaVersion) +
                              "' WHERE key = 'schema_version'");
  EXPECT_TRUE(w.flush(30)) << w.status().last_error;
  EXPECT_EQ(ExperienceLog::open(url, Mode::ReadOnly).count(), 2);
}

// A message the writer cannot read back from its outbox (its text damaged, a field gone)
// would otherwise be retried for ever and hold back every record after it: it is set
// aside, unchanged and with its reason, and the records after it reach the store.
TEST_F(Outbox, AnUnreadableMessageIsSetAsideAndTheRecordsAfterItStillReachTheStore) {
  TempDir dir;
  const std::string url = server().new_database("unreadable");
  const std::string outbox = dir.file("cell.outbox");
  { ExperienceLog::open(url, Mode::Create).record(make_attempt("g0", true)); }
  // The store refuses the cell for now (a schema to migrate): everything stays queued.
  server().sql("unreadable", "UPDATE meta SET value = '3' WHERE key = 'schema_version'");
  std::vector<std::string> uids;
  {
    OutboxWriter w(url, quick(outbox));
    for (int k = 0; k < 5; ++k) {
      AttemptRecord a = make_attempt("g" + std::to_string(k), k % 2 == 0);
      a.uid = new_record_uid();
      uids.push_back(a.uid);
      if (k == 3) {
        PickRecord p;
        p.status = "solved";
        p.executed = true;
        w.record_pick(p, {a});
      } else {
        w.record(a);
      }
    }
    EXPECT_FALSE(w.flush(0.5));
    EXPECT_EQ(w.status().queued_records, 6);  // 5 attempts and a pick
  }
  // Damage two messages: the second one's text cut short, the fourth (the pick) without
  // its grasp id.
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(outbox.c_str(), &db), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(db, "UPDATE outbox SET body = substr(body, 1, 40) WHERE seq = 2", nullptr, nullptr, nullptr),
              SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(db, "UPDATE outbox SET body = replace(body, '\"grasp_id\"', '\"grasp\"') WHERE seq = 4",
                           nullptr, nullptr, nullptr),
              SQLITE_OK);
    EXPECT_EQ(sqlite3_changes(db), 1);
    sqlite3_close(db);
  }
  server().sql("unreadable", "UPDATE meta SET value = '" + std::to_string(ExperienceLog::kSchemaVersion) +
                                 "' WHERE key = 'schema_version'");
  {
    OutboxWriter w(url, quick(outbox));
    ASSERT_TRUE(w.flush(30)) << w.status().last_error;
    const OutboxStatus s = w.status();
    EXPECT_EQ(s.queued_records, 0);
    EXPECT_EQ(s.sent_records, 3);
    EXPECT_EQ(s.rejected_messages, 2);
    EXPECT_NE(s.last_rejected.find("message 4"), std::string::npos) << s.last_rejected;
    EXPECT_NE(s.last_rejected.find("grasp_id"), std::string::npos) << s.last_rejected;
  }
  auto log = ExperienceLog::open(url, Mode::ReadOnly);
  std::vector<std::string> stored;
  log.for_each_attempt({}, [&](const AttemptRecord& a) { stored.push_back(a.uid); });
  ASSERT_EQ(stored.size(), 4u);  // g0 and the three readable messages, in order
  EXPECT_EQ(std::vector<std::string>(stored.begin() + 1, stored.end()), (std::vector<std::string>{uids[0], uids[2], uids[4]}));
  EXPECT_TRUE(log.picks().empty());
  // Kept in the outbox file, unchanged, with the reason; a new writer counts them.
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open_v2(outbox.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
    sqlite3_stmt* st = nullptr;
    ASSERT_EQ(sqlite3_prepare_v2(db, "SELECT seq, records, body, error FROM outbox_rejected ORDER BY seq", -1, &st, nullptr),
              SQLITE_OK);
    ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
    EXPECT_EQ(sqlite3_column_int64(st, 0), 2);
    EXPECT_EQ(sqlite3_column_int64(st, 1), 1);
    EXPECT_EQ(std::string(reinterpret_cast<const char*>(sqlite3_column_text(st, 2))).size(), 40u);
    EXPECT_NE(std::string(reinterpret_cast<const char*>(sqlite3_column_text(st, 3))).find("message 2"), std::string::npos);
    ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
    EXPECT_EQ(sqlite3_column_int64(st, 0), 4);
    EXPECT_EQ(sqlite3_column_int64(st, 1), 2);
    EXPECT_NE(std::string(reinterpret_cast<const char*>(sqlite3_column_text(st, 2))).find(uids[3]), std::string::npos);
    EXPECT_EQ(sqlite3_step(st), SQLITE_DONE);
    sqlite3_finalize(st);
    sqlite3_close(db);
  }
  OutboxWriter again(url, quick(outbox));
  EXPECT_EQ(again.status().rejected_messages, 2);
  EXPECT_EQ(again.status().queued_records, 0);
}

TEST_F(Outbox, OnlyAnOutboxIsTakenAndOnlyByOneWriter) {
  TempDir dir;
  const std::string url = server().new_database("files");
  const std::string log_file = dir.file("cell.bplog");
  { ExperienceLog::open(log_file, Mode::Create).record(make_attempt("g1", true)); }
  const auto before = test::snapshot(log_file);
  EXPECT_THROW(OutboxWriter(url, quick(log_file)), InputError);
  EXPECT_EQ(test::snapshot(log_file), before);
  test::write_bytes(dir.file("notes.txt"), "not a database at all, just some text that is long enough\n");
  EXPECT_THROW(OutboxWriter(url, quick(dir.file("notes.txt"))), InputError);
  OutboxWriter first(url, quick(dir.file("a.outbox")));
  try {
    OutboxWriter second(url, quick(dir.file("a.outbox")));
    FAIL() << "two writers on one outbox";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("in use by another writer"), std::string::npos) << e.what();
  }
  EXPECT_THROW(OutboxWriter(dir.file("store.bplog"), quick(dir.file("b.outbox"))), InputError);
  AttemptRecord bad = make_attempt("", true);
  EXPECT_THROW(first.record(bad), InputError);
  EXPECT_EQ(first.status().queued_records, 0);
}

// A cell follows the set in force for it: each newly published one once, the fleet's
// when it is newer than the cell's own, and the one it has while the server is down.
TEST_F(Outbox, TheCellFollowsTheSetInForceAndKeepsItsOwnWhenTheServerIsDown) {
  const std::string url = server().new_database("follow");
  { ExperienceLog::open(url, Mode::Create); }
  PrioritySetFollower follow(url, "cell7");
  EXPECT_FALSE(follow.newer("t_part"));  // nothing published
  EXPECT_EQ(follow.error(), "");
  auto publish = [&](const std::string& cell, const std::string& name) {
    GraspDatabase db = test::make_grasp_db(3);
    db.priority_set = name;
    PublishedPrioritySet p;
    p.cell = cell;
    p.object = db.object;
    p.name = name;
    p.grasps = format_grasp_database(db);
    return ExperienceLog::open(url, Mode::OpenExisting).publish_priority_set(p);
  };
  const std::int64_t own = publish("cell7", "updated-1");
  publish("cell8", "updated-1-cell8");  // another cell's: not this one's business
  auto got = follow.newer("t_part");
  ASSERT_TRUE(got);
  EXPECT_EQ(got->priority_set, "updated-1");
  EXPECT_EQ(follow.in_force("t_part"), own);
  EXPECT_FALSE(follow.newer("t_part"));  // the same set: nothing new
  const std::int64_t fleet = publish("", "updated-2");
  got = follow.newer("t_part");
  ASSERT_TRUE(got);
  EXPECT_EQ(got->priority_set, "updated-2");
  EXPECT_EQ(follow.in_force("t_part"), fleet);
  server().stop();
  EXPECT_FALSE(follow.newer("t_part"));
  EXPECT_NE(follow.error(), "");
  EXPECT_EQ(follow.in_force("t_part"), fleet);  // the cell keeps what it has
  server().start();
  publish("cell7", "updated-3");
  got = follow.newer("t_part");
  ASSERT_TRUE(got) << follow.error();
  EXPECT_EQ(got->priority_set, "updated-3");
}

// A cell process and what it printed.
struct Cell {
  pid_t pid = -1;
  int out = -1;
  std::string text;
  std::mutex mutex;
  std::thread reader;
  // The attempts promised (the last number printed) and whether it flushed.
  int promised() {
    std::lock_guard<std::mutex> lock(mutex);
    int n = 0;
    size_t end = text.rfind('\n');
    while (end != std::string::npos && end > 0) {
      const size_t start = text.rfind('\n', end - 1);
      const std::string line = text.substr(start == std::string::npos ? 0 : start + 1,
                                           end - (start == std::string::npos ? 0 : start + 1));
      if (line != "flushed") {
        n = std::atoi(line.c_str());
        break;
      }
      end = start;
    }
    return n;
  }
};

void start(Cell& c, const std::vector<std::string>& args) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  c.pid = ::fork();
  ASSERT_GE(c.pid, 0);
  if (c.pid == 0) {
    ::dup2(fds[1], 1);
    ::close(fds[0]);
    ::close(fds[1]);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(BINPICK_FLEET_CELL));
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(BINPICK_FLEET_CELL, argv.data());
    ::_exit(127);
  }
  ::close(fds[1]);
  c.out = fds[0];
  c.text.clear();
  c.reader = std::thread([&c] {
    char buf[4096];
    ssize_t n;
    while ((n = ::read(c.out, buf, sizeof buf)) > 0) {
      std::lock_guard<std::mutex> lock(c.mutex);
      c.text.append(buf, static_cast<size_t>(n));
    }
  });
}

int finish(Cell& c) {
  int status = 0;
  ::waitpid(c.pid, &status, 0);
  c.reader.join();
  ::close(c.out);
  return status;
}

// Eight cell processes write 10^5 attempts at once; one is SIGKILLed mid-run and
// restarted on its outbox; the server is stopped for 5 s mid-run. Afterwards the store
// holds every attempt a cell promised, exactly once, and nothing a cell did not make.
TEST_F(Outbox, AFleetOfCellsLosesNothingAndDoublesNothingThroughACrashAndAnOutage) {
  TempDir dir;
  const std::string url = server().new_database("fleet");
  { ExperienceLog::open(url, Mode::Create); }
  constexpr int kCells = 8, kPerCell = 12500, kBatch = 25, kVictim = 3;
  std::vector<std::unique_ptr<Cell>> cells;
  auto args = [&](int c, int run, int count) {
    return std::vector<std::string>{url, dir.file("cell" + std::to_string(c) + ".outbox"), std::to_string(c),
                                    std::to_string(run), std::to_string(count), std::to_string(kBatch)};
  };
  for (int c = 0; c < kCells; ++c) {
    cells.push_back(std::make_unique<Cell>());
    start(*cells.back(), args(c, 0, kPerCell));
  }
  auto wait_for = [&](Cell& c, int n) {
    for (int i = 0; i < 6000 && c.promised() < n; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  };
  // Kill the victim mid-run.
  wait_for(*cells[kVictim], 2000);
  ::kill(cells[kVictim]->pid, SIGKILL);
  const int status = finish(*cells[kVictim]);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the victim ended by itself: " << status;
  const int promised_before_kill = cells[kVictim]->promised();
  ASSERT_GT(promised_before_kill, 0);
  ASSERT_LT(promised_before_kill, kPerCell);
  // The server goes away for 5 s; the cells keep recording into their outboxes.
  wait_for(*cells[0], 4000);
  server().stop();
  int during = 0;
  for (int c = 0; c < kCells; ++c) {
    if (c != kVictim) during -= cells[c]->promised();
  }
  std::this_thread::sleep_for(std::chrono::seconds(5));
  for (int c = 0; c < kCells; ++c) {
    if (c != kVictim) during += cells[c]->promised();
  }
  server().start();
  // The victim comes back on its outbox and makes the rest of its attempts (run 1).
  const int rest = kPerCell - promised_before_kill;
  auto victim = std::make_unique<Cell>();
  start(*victim, args(kVictim, 1, rest));
  for (int c = 0; c < kCells; ++c) {
    if (c == kVictim) continue;
    const int st = finish(*cells[c]);
    EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << "cell " << c << " status " << st;
    EXPECT_EQ(cells[c]->promised(), kPerCell);
  }
  const int vst = finish(*victim);
  EXPECT_TRUE(WIFEXITED(vst) && WEXITSTATUS(vst) == 0) << "victim status " << vst;
  EXPECT_GT(during, 0) << "no cell recorded while the server was down";

  auto log = ExperienceLog::open(url, Mode::ReadOnly);
  std::map<std::string, int> seen;
  log.for_each_attempt({}, [&](const AttemptRecord& a) { ++seen[a.uid]; });
  std::int64_t extra_in_flight = 0;
  for (int c = 0; c < kCells; ++c) {
    const std::string prefix = "c" + std::to_string(c) + "-r";
    const int run0 = c == kVictim ? promised_before_kill : kPerCell;
    for (int s = 0; s < run0; ++s) {
      ASSERT_EQ(seen.count(prefix + "0-s" + std::to_string(s)), 1u) << "lost: " << prefix << "0-s" << s;
    }
    if (c == kVictim) {
      for (int s = 0; s < rest; ++s) ASSERT_EQ(seen.count(prefix + "1-s" + std::to_string(s)), 1u) << "lost run 1";
      // The batch being queued when the kill came may have made it into the outbox
      // before the cell could say so; then it is in the store, whole.
      for (int s = run0; s < run0 + kBatch; ++s) extra_in_flight += seen.count(prefix + "0-s" + std::to_string(s));
      EXPECT_TRUE(extra_in_flight == 0 || extra_in_flight == kBatch) << extra_in_flight;
    }
  }
  EXPECT_EQ(static_cast<std::int64_t>(seen.size()), kCells * kPerCell + extra_in_flight)
      << "the store holds attempts no cell made";
  EXPECT_EQ(log.count(), static_cast<std::int64_t>(seen.size())) << "an attempt is stored twice";
  EXPECT_EQ(log.integrity_check(), "ok");
  RecordProperty("attempts", static_cast<int>(seen.size()));
  RecordProperty("recorded_while_down", during);
}

}  // namespace
}  // namespace binpick
