#include "binpick/learning/outbox_writer.h"

#include <fcntl.h>
#include <sqlite3.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "binpick/core/error.h"
#include "learning/log_backend.h"

namespace binpick {
namespace {

using nlohmann::json;

// PRAGMA application_id of an outbox ("BPOB"): not an experience log, and never taken
// for one.
constexpr std::int32_t kOutboxApplicationId = 0x42504F42;

json to_json(const AttemptRecord& a) {
  return json{{"uid", a.uid},
              {"time", a.time},
              {"cell", a.cell},
              {"object", a.object},
              {"base_from_object", format_pose(a.base_from_object)},
              {"pose_score", a.pose_score},
              {"candidates", format_candidates(a.candidates)},
              {"grasp_id", a.grasp_id},
              {"policy", a.policy},
              {"priority_set", a.priority_set},
              {"planning_status", a.planning_status},
              {"planning_time_ms", a.planning_time_ms},
              {"success", a.success},
              {"failure_reason", to_string(a.failure_reason)},
              {"motion_time_s", a.motion_time_s},
              {"notes", a.notes},
              {"run", a.run}};
}

json to_json(const PickRecord& p) {
  return json{{"uid", p.uid},         {"time", p.time},
              {"cell", p.cell},       {"scan", p.scan},
              {"object", p.object},   {"priority_set", p.priority_set},
              {"estimates", p.estimates}, {"candidates_tried", p.candidates_tried},
              {"status", p.status},   {"executed", p.executed},
              {"success", p.success}, {"reason", to_string(p.reason)},
              {"scan_s", p.scan_s},   {"plan_s", p.plan_s},
              {"motion_s", p.motion_s}, {"cycle_s", p.cycle_s},
              {"notes", p.notes},
              {"run", p.run}};
}

FailureReason reason_of(const json& j, const char* key, const std::string& where) {
  const auto r = failure_reason_from_string(j.at(key).get<std::string>());
  if (!r) throw InputError(where, key, "unknown failure reason '" + j.at(key).get<std::string>() + "'");
  return *r;
}

AttemptRecord attempt_from_json(const json& j, const std::string& where) {
  AttemptRecord a;
  a.uid = j.at("uid").get<std::string>();
  a.time = j.at("time").get<std::string>();
  a.cell = j.at("cell").get<std::string>();
  a.object = j.at("object").get<std::string>();
  a.base_from_object = parse_pose(j.at("base_from_object").get<std::string>(), where + ": base_from_object");
  a.pose_score = j.at("pose_score").get<double>();
  auto candidates = parse_candidates(j.at("candidates").get<std::string>());
  if (!candidates) throw InputError(where, "candidates", "malformed");
  a.candidates = std::move(*candidates);
  a.grasp_id = j.at("grasp_id").get<std::string>();
  a.policy = j.at("policy").get<std::string>();
  a.priority_set = j.at("priority_set").get<std::string>();
  a.planning_status = j.at("planning_status").get<std::string>();
  a.planning_time_ms = j.at("planning_time_ms").get<double>();
  a.success = j.at("success").get<bool>();
  a.failure_reason = reason_of(j, "failure_reason", where);
  a.motion_time_s = j.at("motion_time_s").get<double>();
  a.notes = j.at("notes").get<std::string>();
  a.run = j.value("run", std::string());  // outboxes written before runs existed have none
  return a;
}

PickRecord pick_from_json(const json& j, const std::string& where) {
  PickRecord p;
  p.uid = j.at("uid").get<std::string>();
  p.time = j.at("time").get<std::string>();
  p.cell = j.at("cell").get<std::string>();
  p.scan = j.at("scan").get<std::string>();
  p.object = j.at("object").get<std::string>();
  p.priority_set = j.at("priority_set").get<std::string>();
  p.estimates = j.at("estimates").get<int>();
  p.candidates_tried = j.at("candidates_tried").get<int>();
  p.status = j.at("status").get<std::string>();
  p.executed = j.at("executed").get<bool>();
  p.success = j.at("success").get<bool>();
  p.reason = reason_of(j, "reason", where);
  p.scan_s = j.at("scan_s").get<double>();
  p.plan_s = j.at("plan_s").get<double>();
  p.motion_s = j.at("motion_s").get<double>();
  p.cycle_s = j.at("cycle_s").get<double>();
  p.notes = j.at("notes").get<std::string>();
  p.run = j.value("run", std::string());
  return p;
}

// One queued message: a pick with its attempts, or attempts without a pick.
struct Message {
  std::int64_t seq = 0;
  std::optional<PickRecord> pick;
  std::vector<AttemptRecord> attempts;
};

}  // namespace

struct OutboxWriter::State {
  std::string store, path;
  OutboxOptions options;
  int lock_fd = -1;
  sqlite3* db = nullptr;
  // db is used by the caller's thread (queueing) and the sender (reading, removing).
  mutable std::mutex db_mutex;
  std::mutex wake_mutex;
  std::condition_variable wake;
  bool stop = false;
  std::thread sender;
  mutable std::mutex status_mutex;
  OutboxStatus status;
  std::int64_t queued = 0;  // records in the outbox (under db_mutex)

  // Also when the constructor throws half way (a foreign file): the connection and the
  // lock are released.
  ~State() {
    if (db) sqlite3_close_v2(db);
    if (lock_fd >= 0) ::close(lock_fd);  // releases the flock
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(path, "", what + ": " + (db ? sqlite3_errmsg(db) : "cannot open"));
  }
  void exec(const char* sql, const std::string& what) const {
    if (sqlite3_exec(db, sql, nullptr, nullptr, nullptr) != SQLITE_OK) fail(what);
  }

  void open() {
    lock_fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (lock_fd < 0) throw InputError(path, "", "cannot open the outbox for writing");
    if (::flock(lock_fd, LOCK_EX | LOCK_NB) != 0) {
      throw InputError(path, "", "the outbox is in use by another writer (one outbox per cell process)");
    }
    if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOMUTEX, nullptr) != SQLITE_OK) {
      fail("cannot open the outbox");
    }
    sqlite3_busy_timeout(db, 10000);
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(db, "PRAGMA application_id", -1, &st, nullptr) != SQLITE_OK) {
      fail("not an SQLite file, so not a binpick outbox");
    }
    const std::int64_t app = sqlite3_step(st) == SQLITE_ROW ? sqlite3_column_int64(st, 0) : -1;
    sqlite3_finalize(st);
    std::int64_t pages = -1;
    if (sqlite3_prepare_v2(db, "PRAGMA page_count", -1, &st, nullptr) == SQLITE_OK && sqlite3_step(st) == SQLITE_ROW) {
      pages = sqlite3_column_int64(st, 0);
    }
    sqlite3_finalize(st);
    if (app == 0 && pages == 0) {
      const std::string create = "BEGIN IMMEDIATE; PRAGMA application_id = " + std::to_string(kOutboxApplicationId) +
                                 "; CREATE TABLE outbox (seq INTEGER PRIMARY KEY AUTOINCREMENT, records INTEGER NOT "
                                 "NULL, body TEXT NOT NULL); COMMIT;";
      exec(create.c_str(), "creating the outbox");
    } else if (app != kOutboxApplicationId) {
      throw InputError(path, "", "not a binpick outbox (an experience log or a foreign file?); it was left untouched");
    }
    std::string mode;
    if (sqlite3_prepare_v2(db, "PRAGMA journal_mode = WAL", -1, &st, nullptr) == SQLITE_OK &&
        sqlite3_step(st) == SQLITE_ROW) {
      mode = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
    }
    sqlite3_finalize(st);
    if (mode != "wal") fail("cannot use WAL mode for the outbox");
    exec("PRAGMA synchronous = FULL", "opening the outbox");
    exec("CREATE TABLE IF NOT EXISTS outbox_rejected (seq INTEGER PRIMARY KEY, records INTEGER NOT NULL, body TEXT, "
         "error TEXT NOT NULL, time TEXT NOT NULL)",
         "opening the outbox");
    if (sqlite3_prepare_v2(db, "SELECT count(*) FROM outbox_rejected", -1, &st, nullptr) != SQLITE_OK ||
        sqlite3_step(st) != SQLITE_ROW) {
      sqlite3_finalize(st);
      fail("reading the outbox");
    }
    status.rejected_messages = sqlite3_column_int64(st, 0);
    sqlite3_finalize(st);
    if (sqlite3_prepare_v2(db, "SELECT coalesce(sum(records), 0) FROM outbox", -1, &st, nullptr) != SQLITE_OK ||
        sqlite3_step(st) != SQLITE_ROW) {
      sqlite3_finalize(st);
      fail("reading the outbox");
    }
    queued = sqlite3_column_int64(st, 0);
    sqlite3_finalize(st);
    status.queued_records = queued;
  }

  void enqueue(const json& body, std::int64_t records) {
    const std::string text = body.dump();
    {
      std::lock_guard<std::mutex> lock(db_mutex);
      sqlite3_stmt* st = nullptr;
      if (sqlite3_prepare_v2(db, "INSERT INTO outbox (records, body) VALUES (?1, ?2)", -1, &st, nullptr) != SQLITE_OK) {
        fail("queueing");
      }
      sqlite3_bind_int64(st, 1, records);
      sqlite3_bind_text(st, 2, text.c_str(), static_cast<int>(text.size()), SQLITE_TRANSIENT);
      const int rc = sqlite3_step(st);
      sqlite3_finalize(st);
      if (rc != SQLITE_DONE) fail("queueing");  // one autocommit statement: durable now
      queued += records;
      std::lock_guard<std::mutex> s(status_mutex);
      status.queued_records = queued;
    }
    { std::lock_guard<std::mutex> lock(wake_mutex); }  // the sender is waiting or will see `queued`
    wake.notify_one();
  }

  // The oldest messages, up to about max_batch attempts (at least one message when any
  // is readable). A message that cannot be read back (damaged text, a field missing or
  // of the wrong type) would block every later one for good: it is moved, unchanged and
  // with the reason, to the outbox's outbox_rejected table (never sent, never deleted;
  // OutboxStatus::rejected_messages), and the messages after it go on.
  std::vector<Message> oldest() {
    std::lock_guard<std::mutex> lock(db_mutex);
    std::vector<Message> out;
    struct Rejected {
      std::int64_t seq, records;
      std::string error;
    };
    std::vector<Rejected> rejected;
    {
      struct Statement {
        sqlite3_stmt* st = nullptr;
        ~Statement() { sqlite3_finalize(st); }
      } q;
      if (sqlite3_prepare_v2(db, "SELECT seq, records, body FROM outbox ORDER BY seq LIMIT 1000", -1, &q.st, nullptr) !=
          SQLITE_OK) {
        fail("reading the outbox");
      }
      std::int64_t attempts = 0;
      int rc = SQLITE_ROW;
      while ((rc = sqlite3_step(q.st)) == SQLITE_ROW) {
        Message m;
        m.seq = sqlite3_column_int64(q.st, 0);
        const std::string where = path + ": message " + std::to_string(m.seq);
        try {
          const unsigned char* text = sqlite3_column_text(q.st, 2);
          if (text == nullptr) throw InputError(where, "body", "empty");
          const json body = json::parse(reinterpret_cast<const char*>(text));
          if (!body.at("pick").is_null()) m.pick = pick_from_json(body.at("pick"), where);
          for (const json& a : body.at("attempts")) m.attempts.push_back(attempt_from_json(a, where));
        } catch (const std::exception& e) {
          const std::string why = e.what();
          rejected.push_back({m.seq, sqlite3_column_int64(q.st, 1),
                              why.rfind(where, 0) == 0 ? why : where + ": " + why});
          continue;
        }
        attempts += static_cast<std::int64_t>(m.attempts.size());
        out.push_back(std::move(m));
        if (attempts >= options.max_batch) break;
      }
      if (rc != SQLITE_ROW && rc != SQLITE_DONE) fail("reading the outbox");
    }
    for (const Rejected& r : rejected) set_aside(r.seq, r.records, r.error);
    return out;
  }

  // Moves message `seq` from the outbox to outbox_rejected with `error`, in one
  // transaction (under db_mutex).
  void set_aside(std::int64_t seq, std::int64_t records, const std::string& error) {
    exec("BEGIN IMMEDIATE", "setting aside an unreadable message");
    sqlite3_stmt* st = nullptr;
    const char* sql =
        "INSERT INTO outbox_rejected (seq, records, body, error, time) SELECT seq, records, body, ?2, ?3 FROM outbox "
        "WHERE seq = ?1";
    bool ok = sqlite3_prepare_v2(db, sql, -1, &st, nullptr) == SQLITE_OK;
    const std::string now = utc_now_iso8601();
    if (ok) {
      sqlite3_bind_int64(st, 1, seq);
      sqlite3_bind_text(st, 2, error.c_str(), static_cast<int>(error.size()), SQLITE_TRANSIENT);
      sqlite3_bind_text(st, 3, now.c_str(), static_cast<int>(now.size()), SQLITE_TRANSIENT);
      ok = sqlite3_step(st) == SQLITE_DONE;
    }
    sqlite3_finalize(st);
    const std::string remove = "DELETE FROM outbox WHERE seq = " + std::to_string(seq);
    ok = ok && sqlite3_exec(db, remove.c_str(), nullptr, nullptr, nullptr) == SQLITE_OK;
    if (!ok || sqlite3_exec(db, "COMMIT", nullptr, nullptr, nullptr) != SQLITE_OK) {
      const std::string why = sqlite3_errmsg(db);
      sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
      throw InputError(path, "", "setting aside unreadable message " + std::to_string(seq) + ": " + why);
    }
    queued -= records;
    std::lock_guard<std::mutex> s(status_mutex);
    status.queued_records = queued;
    ++status.rejected_messages;
    status.last_rejected = error;
  }

  void remove_up_to(std::int64_t seq, std::int64_t records) {
    std::lock_guard<std::mutex> lock(db_mutex);
    const std::string sql = "DELETE FROM outbox WHERE seq <= " + std::to_string(seq);
    exec(sql.c_str(), "removing sent records");
    queued -= records;
    std::lock_guard<std::mutex> s(status_mutex);
    status.queued_records = queued;
    status.sent_records += records;
  }

  void note(bool reachable, const std::string& error) {
    std::lock_guard<std::mutex> s(status_mutex);
    status.store_reachable = reachable;
    status.last_error = error;
  }

  // Waits `seconds` or until stopped; true when stopped.
  bool pause(double seconds) {
    std::unique_lock<std::mutex> lock(wake_mutex);
    wake.wait_for(lock, std::chrono::duration<double>(seconds), [&] { return stop; });
    return stop;
  }

  void send_loop() {
    std::optional<ExperienceLog> log;
    double backoff = options.retry_s;
    for (;;) {
      {
        std::lock_guard<std::mutex> lock(wake_mutex);
        if (stop) return;
      }
      try {
        std::vector<Message> batch = oldest();
        if (batch.empty()) {
          std::unique_lock<std::mutex> lock(wake_mutex);
          wake.wait_for(lock, std::chrono::seconds(1), [&] {
            std::lock_guard<std::mutex> q(db_mutex);
            return stop || queued > 0;
          });
          continue;
        }
        if (!log) log.emplace(ExperienceLog::open(store, ExperienceLog::Mode::OpenOrCreate, options.store));
        // In order: consecutive attempt messages as one batch, each pick on its own.
        std::vector<AttemptRecord> run;
        std::int64_t sent_seq = 0, sent_records = 0, run_records = 0, run_seq = 0;
        auto send_run = [&] {
          if (run.empty()) return;
          log->record_batch(run);
          sent_seq = run_seq;
          sent_records += run_records;
          run.clear();
          run_records = 0;
        };
        for (const Message& m : batch) {
          if (m.pick) {
            send_run();
            log->record_pick(*m.pick, m.attempts);
            sent_seq = m.seq;
            sent_records += 1 + static_cast<std::int64_t>(m.attempts.size());
          } else {
            run.insert(run.end(), m.attempts.begin(), m.attempts.end());
            run_seq = m.seq;
            run_records += static_cast<std::int64_t>(m.attempts.size());
          }
        }
        send_run();
        remove_up_to(sent_seq, sent_records);
        note(true, "");
        backoff = options.retry_s;
      } catch (const std::exception& e) {
        // The store is down or refused (LogUnavailable, InputError): the records stay
        // queued; reconnect after a pause. What was stored before the failure is
        // removed from the outbox on the next round, when the store skips it by uid.
        log.reset();
        note(false, e.what());
        if (pause(backoff)) return;
        backoff = std::min(options.max_retry_s, backoff * 2);
      }
    }
  }
};

OutboxWriter::OutboxWriter(const std::string& store, const OutboxOptions& options)
    : state_(std::make_unique<State>()) {
  if (!is_server_location(store)) {
    throw InputError(store, "", "an outbox writer sends to a server (postgresql://...); write to a file directly");
  }
  if (options.outbox.empty()) throw InputError("outbox", "", "give the cell's outbox file");
  if (options.max_batch < 1) throw InputError("outbox", "max_batch", "must be >= 1");
  state_->store = store;
  state_->path = options.outbox;
  state_->options = options;
  state_->open();
  state_->sender = std::thread([s = state_.get()] { s->send_loop(); });
}

OutboxWriter::~OutboxWriter() {
  {
    std::lock_guard<std::mutex> lock(state_->wake_mutex);
    state_->stop = true;
  }
  state_->wake.notify_all();
  if (state_->sender.joinable()) state_->sender.join();
}

void OutboxWriter::record(const AttemptRecord& attempt) { record_batch({attempt}); }

void OutboxWriter::record_batch(const std::vector<AttemptRecord>& attempts) {
  if (attempts.empty()) return;
  const std::vector<AttemptRecord> rows = log_sql::ready(attempts, state_->path, utc_now_iso8601());
  json body{{"pick", nullptr}, {"attempts", json::array()}};
  for (const AttemptRecord& a : rows) body["attempts"].push_back(to_json(a));
  state_->enqueue(body, static_cast<std::int64_t>(rows.size()));
}

void OutboxWriter::record_pick(const PickRecord& pick, const std::vector<AttemptRecord>& attempts) {
  const std::string now = utc_now_iso8601();
  const std::vector<AttemptRecord> rows = log_sql::ready(attempts, state_->path, now);
  const PickRecord p = log_sql::ready(pick, rows.size(), state_->path, now);
  json body{{"pick", to_json(p)}, {"attempts", json::array()}};
  for (const AttemptRecord& a : rows) body["attempts"].push_back(to_json(a));
  state_->enqueue(body, 1 + static_cast<std::int64_t>(rows.size()));
}

bool OutboxWriter::flush(double timeout_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    {
      std::lock_guard<std::mutex> lock(state_->db_mutex);
      if (state_->queued == 0) return true;
    }
    if (std::chrono::steady_clock::now() >= until) return false;
    state_->wake.notify_one();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

OutboxStatus OutboxWriter::status() const {
  std::lock_guard<std::mutex> s(state_->status_mutex);
  return state_->status;
}

}  // namespace binpick
