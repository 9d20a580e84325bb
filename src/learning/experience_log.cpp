#include "binpick/learning/experience_log.h"

#include <sqlite3.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <unordered_map>

#include "binpick/core/error.h"
#include "core/input_file.h"

namespace binpick {
namespace {

constexpr int kBusyTimeoutMs = 10000;

// Schema version 1: the attempts table and the meta table.
constexpr const char* kSchemaV1 = R"sql(
CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE attempts (
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  time TEXT NOT NULL,
  cell TEXT NOT NULL DEFAULT '',
  object TEXT NOT NULL DEFAULT '',
  base_from_object TEXT NOT NULL DEFAULT '',
  pose_score REAL NOT NULL DEFAULT 0,
  candidates TEXT NOT NULL DEFAULT '',
  grasp_id TEXT NOT NULL,
  policy TEXT NOT NULL DEFAULT '',
  priority_set TEXT NOT NULL DEFAULT '',
  planning_status TEXT NOT NULL DEFAULT '',
  planning_time_ms REAL NOT NULL DEFAULT 0,
  success INTEGER NOT NULL CHECK (success IN (0, 1)),
  failure_reason TEXT NOT NULL DEFAULT 'none',
  motion_time_s REAL NOT NULL DEFAULT 0,
  notes TEXT NOT NULL DEFAULT ''
);
)sql";

// Migrations: kMigrations[v - 1] takes a file from version v to v + 1.
// v1 -> v2: an index for the per-priority-set queries of learning and A/B statistics.
// v2 -> v3: pick records, and each attempt's pick.
constexpr const char* kMigrations[] = {
    "CREATE INDEX IF NOT EXISTS attempts_by_set_grasp ON attempts (priority_set, grasp_id);",
    R"sql(
CREATE TABLE picks (
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  time TEXT NOT NULL,
  cell TEXT NOT NULL DEFAULT '',
  scan TEXT NOT NULL DEFAULT '',
  object TEXT NOT NULL DEFAULT '',
  priority_set TEXT NOT NULL DEFAULT '',
  estimates INTEGER NOT NULL DEFAULT 0,
  candidates_tried INTEGER NOT NULL DEFAULT 0,
  attempts INTEGER NOT NULL DEFAULT 0,
  status TEXT NOT NULL,
  executed INTEGER NOT NULL CHECK (executed IN (0, 1)),
  success INTEGER NOT NULL CHECK (success IN (0, 1)),
  reason TEXT NOT NULL DEFAULT 'none',
  scan_s REAL NOT NULL DEFAULT 0,
  plan_s REAL NOT NULL DEFAULT 0,
  motion_s REAL NOT NULL DEFAULT 0,
  cycle_s REAL NOT NULL DEFAULT 0,
  notes TEXT NOT NULL DEFAULT ''
);
ALTER TABLE attempts ADD COLUMN pick_id INTEGER REFERENCES picks (id);
)sql",
};
static_assert(std::size(kMigrations) == ExperienceLog::kSchemaVersion - 1, "one migration per version step");

constexpr const char* kAttemptColumns =
    "id, time, cell, object, base_from_object, pose_score, candidates, grasp_id, policy, priority_set, "
    "planning_status, planning_time_ms, success, failure_reason, motion_time_s, notes";

bool file_exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

long long file_size(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 ? static_cast<long long>(st.st_size) : -1;
}

bool is_regular_file(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string text_column(sqlite3_stmt* st, int col) {
  const unsigned char* p = sqlite3_column_text(st, col);
  return p ? std::string(reinterpret_cast<const char*>(p), static_cast<size_t>(sqlite3_column_bytes(st, col)))
           : std::string();
}

std::string_view view_column(sqlite3_stmt* st, int col) {
  const unsigned char* p = sqlite3_column_text(st, col);
  return p ? std::string_view(reinterpret_cast<const char*>(p), static_cast<size_t>(sqlite3_column_bytes(st, col)))
           : std::string_view();
}

}  // namespace

struct ExperienceLog::Impl {
  std::string path;
  sqlite3* db = nullptr;
  bool read_only = false;
  int schema_version = 0;
  sqlite3_stmt* insert = nullptr;

  ~Impl() {
    if (insert) sqlite3_finalize(insert);
    if (db) sqlite3_close_v2(db);
  }

  // SQLite errors on a log are problems with that file (damaged, foreign, locked, disk
  // full), so they are reported as InputError naming it; misuse would be a bug.
  [[noreturn]] void fail(int rc, const std::string& what) const {
    std::string msg = db ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
    const int primary = rc & 0xff;
    if (primary == SQLITE_MISUSE || primary == SQLITE_RANGE) {
      throw std::logic_error(path + ": " + what + ": " + msg);
    }
    if (primary == SQLITE_NOTADB) {
      throw InputError(path, "", "not an SQLite database, so not a binpick experience log (" + msg + ")");
    }
    if (primary == SQLITE_CORRUPT) {
      throw InputError(path, "", "the experience log is damaged (" + msg + "); it was left untouched");
    }
    throw InputError(path, "", what + ": " + msg);
  }

  void exec(const char* sql, const std::string& what) const {
    char* err = nullptr;
    const int rc = sqlite3_exec(db, sql, nullptr, nullptr, &err);
    if (err) sqlite3_free(err);
    if (rc != SQLITE_OK) fail(rc, what);
  }

  sqlite3_stmt* prepare(const std::string& sql, const std::string& what) const {
    sqlite3_stmt* st = nullptr;
    const int rc = sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr);
    if (rc != SQLITE_OK) fail(rc, what);
    return st;
  }

  std::int64_t single_int(const char* sql, const std::string& what) const {
    sqlite3_stmt* st = prepare(sql, what);
    const int rc = sqlite3_step(st);
    std::int64_t v = 0;
    if (rc == SQLITE_ROW) v = sqlite3_column_int64(st, 0);
    sqlite3_finalize(st);
    if (rc != SQLITE_ROW && rc != SQLITE_DONE) fail(rc, what);
    return v;
  }
};

namespace {

// RAII for a prepared statement.
struct Statement {
  const ExperienceLog::Impl& impl;
  sqlite3_stmt* st;
  Statement(const ExperienceLog::Impl& i, const std::string& sql, const std::string& what)
      : impl(i), st(i.prepare(sql, what)) {}
  ~Statement() { sqlite3_finalize(st); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
};

// WHERE clause and its parameters for a filter (built per query so that SQLite can use
// the priority-set index).
struct Where {
  std::string sql;
  std::vector<std::string> texts;
  std::int64_t min_id = 0;
};

// With `use_index` false the columns are written "+column", which keeps SQLite from
// using the (priority_set, grasp_id) index: the streaming queries read a large share
// of the rows in id order, and a table scan in rowid order beats index lookups plus a
// sort by id (10x on a 10^6-attempt log).
Where make_where(const AttemptFilter& f, bool use_index = false) {
  Where w;
  w.sql = " WHERE id >= ?1";
  w.min_id = f.min_id;
  auto add = [&](const std::optional<std::string>& v, const char* column) {
    if (!v) return;
    w.texts.push_back(*v);
    w.sql += std::string(" AND ") + (use_index ? "" : "+") + column + " = ?" + std::to_string(w.texts.size() + 1);
  };
  add(f.priority_set, "priority_set");
  add(f.object, "object");
  add(f.cell, "cell");
  return w;
}

void bind_where(sqlite3_stmt* st, const Where& w) {
  sqlite3_bind_int64(st, 1, w.min_id);
  for (size_t i = 0; i < w.texts.size(); ++i) {
    sqlite3_bind_text(st, static_cast<int>(i + 2), w.texts[i].c_str(), static_cast<int>(w.texts[i].size()),
                      SQLITE_TRANSIENT);
  }
}

void validate(const AttemptRecord& a, const std::string& path) {
  const std::string where = "attempt for grasp '" + a.grasp_id + "'";
  if (a.grasp_id.empty()) throw InputError(path, "attempt", "grasp_id must not be empty");
  if (!std::isfinite(a.pose_score) || !std::isfinite(a.planning_time_ms) || !std::isfinite(a.motion_time_s)) {
    throw InputError(path, where, "pose_score, planning_time_ms and motion_time_s must be finite");
  }
  if (!a.base_from_object.matrix().allFinite()) throw InputError(path, where, "base_from_object must be finite");
  if (a.success && a.failure_reason != FailureReason::None) {
    throw InputError(path, where, "a successful attempt cannot have a failure reason");
  }
}

AttemptRecord read_record(sqlite3_stmt* st, const std::string& path) {
  AttemptRecord a;
  a.id = sqlite3_column_int64(st, 0);
  a.time = text_column(st, 1);
  a.cell = text_column(st, 2);
  a.object = text_column(st, 3);
  const std::string where = "attempt " + std::to_string(a.id);
  const std::string pose = text_column(st, 4);
  if (!pose.empty()) a.base_from_object = parse_pose(pose, path + ": " + where + ": base_from_object");
  a.pose_score = sqlite3_column_double(st, 5);
  auto candidates = parse_candidates(view_column(st, 6));
  if (!candidates) throw InputError(path, where, "malformed candidates '" + text_column(st, 6) + "'");
  a.candidates = std::move(*candidates);
  a.grasp_id = text_column(st, 7);
  a.policy = text_column(st, 8);
  a.priority_set = text_column(st, 9);
  a.planning_status = text_column(st, 10);
  a.planning_time_ms = sqlite3_column_double(st, 11);
  a.success = sqlite3_column_int(st, 12) != 0;
  const std::string reason = text_column(st, 13);
  auto r = failure_reason_from_string(reason);
  if (!r) throw InputError(path, where, "unknown failure reason '" + reason + "'");
  a.failure_reason = *r;
  a.motion_time_s = sqlite3_column_double(st, 14);
  a.notes = text_column(st, 15);
  return a;
}

void check_binpick_file(ExperienceLog::Impl& impl) {
  // The first read of a foreign file fails with SQLITE_NOTADB; an empty file reads as
  // an empty database with application id 0.
  const std::int64_t app_id = impl.single_int("PRAGMA application_id", "reading the application id");
  if (app_id == 0 && impl.single_int("PRAGMA page_count", "reading the file") == 0) {
    throw InputError(impl.path, "", "the file is empty: no experience log was ever completed in it (a creation cut "
                                    "short leaves nothing); it holds no attempts");
  }
  if (app_id != ExperienceLog::kApplicationId) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "not a binpick experience log (SQLite application id 0x%08llx, expected 0x%08x)",
                  static_cast<unsigned long long>(static_cast<std::uint32_t>(app_id)),
                  static_cast<unsigned>(ExperienceLog::kApplicationId));
    throw InputError(impl.path, "", buf);
  }
  if (impl.single_int("SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = 'meta'",
                      "reading the schema") == 0) {
    throw InputError(impl.path, "meta", "binpick application id but no meta table: the log is damaged");
  }
  Statement st(impl, "SELECT value FROM meta WHERE key = 'schema_version'", "reading the schema version");
  const int rc = sqlite3_step(st.st);
  if (rc != SQLITE_ROW) {
    if (rc != SQLITE_DONE) impl.fail(rc, "reading the schema version");
    throw InputError(impl.path, "meta.schema_version", "missing: the log is damaged");
  }
  const std::string text = text_column(st.st, 0);
  int version = 0;
  try {
    size_t used = 0;
    version = std::stoi(text, &used);
    if (used != text.size()) version = 0;
  } catch (const std::exception&) {
    version = 0;
  }
  if (version < 1) throw InputError(impl.path, "meta.schema_version", "invalid value '" + text + "'");
  if (version > ExperienceLog::kSchemaVersion) {
    throw InputError(impl.path, "meta.schema_version",
                     "schema version " + std::to_string(version) + " is newer than this binpick supports (" +
                         std::to_string(ExperienceLog::kSchemaVersion) + "); use a newer binpick to read it");
  }
  impl.schema_version = version;
}

void configure_writer(ExperienceLog::Impl& impl) {
  // journal_mode is persistent in the file; synchronous=FULL makes every commit fsync
  // the WAL before returning (see the header for why not NORMAL).
  Statement st(impl, "PRAGMA journal_mode = WAL", "switching to WAL mode");
  const int rc = sqlite3_step(st.st);
  if (rc != SQLITE_ROW) impl.fail(rc, "switching to WAL mode");
  if (text_column(st.st, 0) != "wal") {
    throw InputError(impl.path, "", "cannot use WAL mode on this file system (got journal mode '" +
                                        text_column(st.st, 0) + "')");
  }
  impl.exec("PRAGMA synchronous = FULL", "setting synchronous mode");
}

void create_schema(ExperienceLog::Impl& impl) {
  char pragma[80];
  std::snprintf(pragma, sizeof pragma, "PRAGMA application_id = %d", ExperienceLog::kApplicationId);
  impl.exec("BEGIN IMMEDIATE", "creating the log");
  try {
    impl.exec(pragma, "setting the application id");
    impl.exec(kSchemaV1, "creating the schema");
    for (const char* m : kMigrations) impl.exec(m, "creating the schema");
    Statement st(impl, "INSERT INTO meta (key, value) VALUES ('schema_version', ?1), ('created', ?2)",
                 "creating the meta table");
    const std::string version = std::to_string(ExperienceLog::kSchemaVersion);
    const std::string now = utc_now_iso8601();
    sqlite3_bind_text(st.st, 1, version.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(st.st, 2, now.c_str(), -1, SQLITE_TRANSIENT);
    const int rc = sqlite3_step(st.st);
    if (rc != SQLITE_DONE) impl.fail(rc, "creating the meta table");
    impl.exec("COMMIT", "creating the log");
  } catch (...) {
    sqlite3_exec(impl.db, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  impl.schema_version = ExperienceLog::kSchemaVersion;
}

void migrate(ExperienceLog::Impl& impl) {
  if (impl.schema_version >= ExperienceLog::kSchemaVersion) return;
  impl.exec("BEGIN IMMEDIATE", "migrating the schema");
  try {
    for (int v = impl.schema_version; v < ExperienceLog::kSchemaVersion; ++v) {
      impl.exec(kMigrations[v - 1], "migrating the schema to version " + std::to_string(v + 1));
    }
    const std::string sql = "UPDATE meta SET value = '" + std::to_string(ExperienceLog::kSchemaVersion) +
                            "' WHERE key = 'schema_version'";
    impl.exec(sql.c_str(), "migrating the schema");
    impl.exec("COMMIT", "migrating the schema");
  } catch (...) {
    sqlite3_exec(impl.db, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  impl.schema_version = ExperienceLog::kSchemaVersion;
}

}  // namespace

ExperienceLog::ExperienceLog(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ExperienceLog::ExperienceLog(ExperienceLog&&) noexcept = default;
ExperienceLog& ExperienceLog::operator=(ExperienceLog&&) noexcept = default;
ExperienceLog::~ExperienceLog() = default;

namespace {

// A process killed inside a transaction in rollback-journal mode (the log's creation runs
// before it switches to WAL) leaves a hot journal next to the file: the next connection
// that may write rolls it back. A read-only connection cannot, and SQLite refuses the
// file, so a reader first lets a writable connection roll it back (nothing is lost: the
// journal holds the pages as they were before the unfinished transaction).
// Whether the first read works; a read-only connection to a WAL file without its -shm
// in a folder it may not write fails here (SQLITE_CANTOPEN, or SQLITE_READONLY_*).
bool readable(sqlite3* db) {
  const int rc = sqlite3_exec(db, "PRAGMA schema_version", nullptr, nullptr, nullptr);
  const int primary = rc & 0xff;
  return !(primary == SQLITE_CANTOPEN || primary == SQLITE_READONLY);
}

// file:PATH?immutable=1, with the characters a URI gives meaning to escaped.
std::string immutable_uri(const std::string& path) {
  std::string uri = "file:";
  for (unsigned char c : path) {
    if (c == '%' || c == '?' || c == '#' || c < 0x20 || c >= 0x7f) {
      char buf[4];
      std::snprintf(buf, sizeof buf, "%%%02X", c);
      uri += buf;
    } else {
      uri += static_cast<char>(c);
    }
  }
  return uri + "?immutable=1";
}

void roll_back_hot_journal(const std::string& path) {
  const std::string journal = path + "-journal";
  if (file_size(journal) <= 0) return;
  const std::string dir = std::filesystem::path(path).parent_path().string();
  if (::access(path.c_str(), W_OK) != 0 || ::access(dir.empty() ? "." : dir.c_str(), W_OK) != 0) {
    throw InputError(path, "", "an unfinished transaction (" + journal +
                                   ") must be rolled back first, and this process may not write here; open the log "
                                   "once with write access (e.g. binpick log info as its owner)");
  }
  sqlite3* db = nullptr;
  int rc = sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOMUTEX, nullptr);
  if (rc == SQLITE_OK) {
    sqlite3_busy_timeout(db, kBusyTimeoutMs);
    rc = sqlite3_exec(db, "PRAGMA page_count", nullptr, nullptr, nullptr);  // the first read rolls back
  }
  const std::string msg = db ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
  sqlite3_close(db);
  if (rc != SQLITE_OK) throw InputError(path, "", "cannot roll back the unfinished transaction in " + journal + ": " + msg);
}

}  // namespace

ExperienceLog ExperienceLog::open(const std::string& path, Mode mode) {
  const bool exists = file_exists(path);
  const bool may_create = mode == Mode::Create || mode == Mode::OpenOrCreate;
  if (exists && !is_regular_file(path)) throw InputError(path, "", "not a regular file");
  if (!may_create && !exists) throw InputError(path, "", "no such experience log");
  if (exists && mode == Mode::ReadOnly) roll_back_hot_journal(path);
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->read_only = mode == Mode::ReadOnly;
  int flags = SQLITE_OPEN_NOMUTEX;
  if (may_create) {
    flags |= SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
  } else if (mode == Mode::OpenExisting) {
    flags |= SQLITE_OPEN_READWRITE;
  } else {
    flags |= SQLITE_OPEN_READONLY;
  }
  int rc = sqlite3_open_v2(path.c_str(), &impl->db, flags, nullptr);
  if (rc == SQLITE_OK && mode == Mode::ReadOnly && !readable(impl->db) && file_size(path + "-wal") <= 0) {
    // A WAL log copied or archived into a read-only folder without its -shm file: SQLite
    // cannot create the -shm, so it cannot read. With no -wal content there is nothing
    // beyond the main file, which is then read as immutable (no locks, no -shm).
    sqlite3_close_v2(impl->db);
    impl->db = nullptr;
    rc = sqlite3_open_v2(immutable_uri(path).c_str(), &impl->db, flags | SQLITE_OPEN_URI, nullptr);
  }
  if (rc != SQLITE_OK) impl->fail(rc, "cannot open");
  sqlite3_extended_result_codes(impl->db, 1);
  sqlite3_busy_timeout(impl->db, kBusyTimeoutMs);
  // An empty database (a new file, or one whose creation was cut short: the schema is
  // created in one transaction, so a crash leaves either nothing or a whole schema)
  // becomes a new log; it holds no data that could be lost. A foreign file fails this
  // first read with SQLITE_NOTADB and is left untouched.
  if (may_create && impl->single_int("PRAGMA page_count", "reading the file") == 0) {
    create_schema(*impl);
    configure_writer(*impl);
  } else if (mode == Mode::Create) {
    throw InputError(path, "", "already exists; refusing to overwrite it with a new log");
  } else {
    // Validate before anything writes: a foreign file must stay byte-for-byte the same.
    check_binpick_file(*impl);
    if (mode == Mode::ReadOnly) {
      impl->exec("PRAGMA query_only = 1", "opening read-only");
    } else {
      configure_writer(*impl);
      migrate(*impl);
    }
  }
  return ExperienceLog(std::move(impl));
}

const std::string& ExperienceLog::path() const { return impl_->path; }
bool ExperienceLog::read_only() const { return impl_->read_only; }
int ExperienceLog::schema_version() const { return impl_->schema_version; }

namespace {

void bind_record(sqlite3_stmt* st, const AttemptRecord& a, const std::string& time) {
  auto text = [&](int i, const std::string& s) {
    sqlite3_bind_text(st, i, s.c_str(), static_cast<int>(s.size()), SQLITE_TRANSIENT);
  };
  text(1, time);
  text(2, a.cell);
  text(3, a.object);
  text(4, format_pose(a.base_from_object));
  sqlite3_bind_double(st, 5, a.pose_score);
  text(6, format_candidates(a.candidates));
  text(7, a.grasp_id);
  text(8, a.policy);
  text(9, a.priority_set);
  text(10, a.planning_status);
  sqlite3_bind_double(st, 11, a.planning_time_ms);
  sqlite3_bind_int(st, 12, a.success ? 1 : 0);
  text(13, to_string(a.failure_reason));
  sqlite3_bind_double(st, 14, a.motion_time_s);
  text(15, a.notes);
}

std::int64_t insert_one(ExperienceLog::Impl& impl, const AttemptRecord& a, std::int64_t pick_id = 0) {
  if (!impl.insert) {
    impl.insert = impl.prepare(
        "INSERT INTO attempts (time, cell, object, base_from_object, pose_score, candidates, grasp_id, policy, "
        "priority_set, planning_status, planning_time_ms, success, failure_reason, motion_time_s, notes, pick_id) "
        "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16)",
        "preparing the insert");
  }
  sqlite3_reset(impl.insert);
  sqlite3_clear_bindings(impl.insert);
  bind_record(impl.insert, a, a.time.empty() ? utc_now_iso8601() : a.time);
  if (pick_id > 0) sqlite3_bind_int64(impl.insert, 16, pick_id);  // else NULL
  const int rc = sqlite3_step(impl.insert);
  sqlite3_reset(impl.insert);
  if (rc != SQLITE_DONE) impl.fail(rc, "recording an attempt");
  return sqlite3_last_insert_rowid(impl.db);
}

}  // namespace

std::int64_t ExperienceLog::record(const AttemptRecord& attempt) {
  if (impl_->read_only) throw InputError(impl_->path, "", "opened read-only; cannot record attempts");
  validate(attempt, impl_->path);
  // One statement in autocommit mode is one transaction: with synchronous=FULL it is on
  // disk when sqlite3_step returns.
  return insert_one(*impl_, attempt);
}

std::vector<std::int64_t> ExperienceLog::record_batch(const std::vector<AttemptRecord>& attempts) {
  if (impl_->read_only) throw InputError(impl_->path, "", "opened read-only; cannot record attempts");
  for (const AttemptRecord& a : attempts) validate(a, impl_->path);
  std::vector<std::int64_t> ids;
  ids.reserve(attempts.size());
  impl_->exec("BEGIN IMMEDIATE", "starting a batch");
  try {
    for (const AttemptRecord& a : attempts) ids.push_back(insert_one(*impl_, a));
    impl_->exec("COMMIT", "committing a batch");
  } catch (...) {
    sqlite3_exec(impl_->db, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  return ids;
}

namespace {

constexpr const char* kPickColumns =
    "id, time, cell, scan, object, priority_set, estimates, candidates_tried, attempts, status, executed, success, "
    "reason, scan_s, plan_s, motion_s, cycle_s, notes";

void validate(const PickRecord& p, const std::string& path) {
  const std::string where = "pick of scan '" + p.scan + "'";
  if (p.status.empty()) throw InputError(path, where, "status must not be empty");
  for (double t : {p.scan_s, p.plan_s, p.motion_s, p.cycle_s}) {
    if (!std::isfinite(t) || t < 0) throw InputError(path, where, "scan_s, plan_s, motion_s and cycle_s must be finite and >= 0");
  }
  if (p.estimates < 0 || p.candidates_tried < 0) throw InputError(path, where, "counts must be >= 0");
  if (p.success && !p.executed) throw InputError(path, where, "a successful pick must have been executed");
  if (p.success && p.reason != FailureReason::None) throw InputError(path, where, "a successful pick cannot have a failure reason");
}

PickRecord read_pick(sqlite3_stmt* st, const std::string& path) {
  PickRecord p;
  p.id = sqlite3_column_int64(st, 0);
  p.time = text_column(st, 1);
  p.cell = text_column(st, 2);
  p.scan = text_column(st, 3);
  p.object = text_column(st, 4);
  p.priority_set = text_column(st, 5);
  p.estimates = sqlite3_column_int(st, 6);
  p.candidates_tried = sqlite3_column_int(st, 7);
  p.attempts = sqlite3_column_int(st, 8);
  p.status = text_column(st, 9);
  p.executed = sqlite3_column_int(st, 10) != 0;
  p.success = sqlite3_column_int(st, 11) != 0;
  const std::string reason = text_column(st, 12);
  const auto r = failure_reason_from_string(reason);
  if (!r) throw InputError(path, "picks.reason", "pick " + std::to_string(p.id) + ": unknown failure reason '" + reason + "'");
  p.reason = *r;
  p.scan_s = sqlite3_column_double(st, 13);
  p.plan_s = sqlite3_column_double(st, 14);
  p.motion_s = sqlite3_column_double(st, 15);
  p.cycle_s = sqlite3_column_double(st, 16);
  p.notes = text_column(st, 17);
  return p;
}

}  // namespace

std::int64_t ExperienceLog::record_pick(const PickRecord& pick, const std::vector<AttemptRecord>& attempts,
                                        std::vector<std::int64_t>* attempt_ids) {
  if (impl_->read_only) throw InputError(impl_->path, "", "opened read-only; cannot record picks");
  validate(pick, impl_->path);
  for (const AttemptRecord& a : attempts) validate(a, impl_->path);
  const std::string time = pick.time.empty() ? utc_now_iso8601() : pick.time;
  std::vector<std::int64_t> ids;
  std::int64_t pick_id = 0;
  impl_->exec("BEGIN IMMEDIATE", "starting a pick");
  try {
    Statement st(*impl_,
                 "INSERT INTO picks (time, cell, scan, object, priority_set, estimates, candidates_tried, attempts, "
                 "status, executed, success, reason, scan_s, plan_s, motion_s, cycle_s, notes) VALUES (?1, ?2, ?3, ?4, "
                 "?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17)",
                 "recording a pick");
    auto text = [&](int i, const std::string& v) {
      sqlite3_bind_text(st.st, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    };
    text(1, time);
    text(2, pick.cell);
    text(3, pick.scan);
    text(4, pick.object);
    text(5, pick.priority_set);
    sqlite3_bind_int(st.st, 6, pick.estimates);
    sqlite3_bind_int(st.st, 7, pick.candidates_tried);
    sqlite3_bind_int(st.st, 8, static_cast<int>(attempts.size()));
    text(9, pick.status);
    sqlite3_bind_int(st.st, 10, pick.executed ? 1 : 0);
    sqlite3_bind_int(st.st, 11, pick.success ? 1 : 0);
    text(12, to_string(pick.reason));
    sqlite3_bind_double(st.st, 13, pick.scan_s);
    sqlite3_bind_double(st.st, 14, pick.plan_s);
    sqlite3_bind_double(st.st, 15, pick.motion_s);
    sqlite3_bind_double(st.st, 16, pick.cycle_s);
    text(17, pick.notes);
    const int rc = sqlite3_step(st.st);
    if (rc != SQLITE_DONE) impl_->fail(rc, "recording a pick");
    pick_id = sqlite3_last_insert_rowid(impl_->db);
    for (const AttemptRecord& a : attempts) ids.push_back(insert_one(*impl_, a, pick_id));
    impl_->exec("COMMIT", "committing a pick");
  } catch (...) {
    sqlite3_exec(impl_->db, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  if (attempt_ids) *attempt_ids = std::move(ids);
  return pick_id;
}

std::vector<PickRecord> ExperienceLog::picks(const AttemptFilter& filter) const {
  std::vector<PickRecord> out;
  if (impl_->schema_version < 3) return out;
  const Where w = make_where(filter);
  Statement st(*impl_, std::string("SELECT ") + kPickColumns + " FROM picks" + w.sql + " ORDER BY id", "reading picks");
  bind_where(st.st, w);
  int rc;
  while ((rc = sqlite3_step(st.st)) == SQLITE_ROW) out.push_back(read_pick(st.st, impl_->path));
  if (rc != SQLITE_DONE) impl_->fail(rc, "reading picks");
  return out;
}

PickTotals ExperienceLog::pick_totals(const AttemptFilter& filter) const {
  PickTotals t;
  if (impl_->schema_version < 3) return t;
  const Where w = make_where(filter);
  Statement st(*impl_,
               "SELECT count(*), coalesce(sum(status <> 'no_object'), 0), coalesce(sum(success), 0), "
               "coalesce(sum(cycle_s), 0) FROM picks" + w.sql,
               "totalling picks");
  bind_where(st.st, w);
  const int rc = sqlite3_step(st.st);
  if (rc != SQLITE_ROW) impl_->fail(rc, "totalling picks");
  t.picks = sqlite3_column_int64(st.st, 0);
  t.with_part = sqlite3_column_int64(st.st, 1);
  t.picked = sqlite3_column_int64(st.st, 2);
  t.cycle_s = sqlite3_column_double(st.st, 3);
  return t;
}

std::int64_t ExperienceLog::count(const AttemptFilter& filter) const {
  const Where w = make_where(filter, /*use_index=*/true);
  Statement st(*impl_, "SELECT count(*) FROM attempts" + w.sql, "counting attempts");
  bind_where(st.st, w);
  const int rc = sqlite3_step(st.st);
  if (rc != SQLITE_ROW) impl_->fail(rc, "counting attempts");
  return sqlite3_column_int64(st.st, 0);
}

void ExperienceLog::for_each_attempt(const AttemptFilter& filter,
                                     const std::function<void(const AttemptRecord&)>& fn) const {
  const Where w = make_where(filter);
  Statement st(*impl_, std::string("SELECT ") + kAttemptColumns + " FROM attempts" + w.sql + " ORDER BY id",
               "reading attempts");
  bind_where(st.st, w);
  int rc;
  while ((rc = sqlite3_step(st.st)) == SQLITE_ROW) fn(read_record(st.st, impl_->path));
  if (rc != SQLITE_DONE) impl_->fail(rc, "reading attempts");
}

std::vector<AttemptRecord> ExperienceLog::attempts(const AttemptFilter& filter) const {
  std::vector<AttemptRecord> out;
  for_each_attempt(filter, [&](const AttemptRecord& a) { out.push_back(a); });
  return out;
}

std::optional<AttemptRecord> ExperienceLog::attempt(std::int64_t id) const {
  Statement st(*impl_, std::string("SELECT ") + kAttemptColumns + " FROM attempts WHERE id = ?1", "reading an attempt");
  sqlite3_bind_int64(st.st, 1, id);
  const int rc = sqlite3_step(st.st);
  if (rc == SQLITE_DONE) return std::nullopt;
  if (rc != SQLITE_ROW) impl_->fail(rc, "reading an attempt");
  return read_record(st.st, impl_->path);
}

void ExperienceLog::for_each_outcome(const AttemptFilter& filter,
                                     const std::function<void(const OutcomeRow&)>& fn) const {
  const Where w = make_where(filter);
  Statement st(*impl_,
               "SELECT id, object, grasp_id, priority_set, success, planning_time_ms, motion_time_s FROM attempts" +
                   w.sql + " ORDER BY id",
               "reading outcomes");
  bind_where(st.st, w);
  OutcomeRow row;
  int rc;
  while ((rc = sqlite3_step(st.st)) == SQLITE_ROW) {
    row.id = sqlite3_column_int64(st.st, 0);
    row.object = view_column(st.st, 1);
    row.grasp_id = view_column(st.st, 2);
    row.priority_set = view_column(st.st, 3);
    row.success = sqlite3_column_int(st.st, 4) != 0;
    row.planning_time_ms = sqlite3_column_double(st.st, 5);
    row.motion_time_s = sqlite3_column_double(st.st, 6);
    fn(row);
  }
  if (rc != SQLITE_DONE) impl_->fail(rc, "reading outcomes");
}

std::vector<GraspOutcomeCount> ExperienceLog::outcome_counts(const AttemptFilter& filter) const {
  // Aggregated here rather than with GROUP BY: one pass in id order needs no sorter, and
  // it is the same pass whatever the filter.
  std::unordered_map<std::string, GraspOutcomeCount> by_id;
  std::string key;
  for_each_outcome(filter, [&](const OutcomeRow& r) {
    key.assign(r.grasp_id);
    auto it = by_id.find(key);
    if (it == by_id.end()) it = by_id.emplace(key, GraspOutcomeCount{key, 0, 0}).first;
    ++it->second.trials;
    it->second.successes += r.success ? 1 : 0;
  });
  std::vector<GraspOutcomeCount> out;
  out.reserve(by_id.size());
  for (auto& [id, c] : by_id) out.push_back(std::move(c));
  std::sort(out.begin(), out.end(),
            [](const GraspOutcomeCount& a, const GraspOutcomeCount& b) { return a.grasp_id < b.grasp_id; });
  return out;
}

namespace {
std::vector<std::string> distinct(const ExperienceLog::Impl& impl, const char* column) {
  Statement st(impl, std::string("SELECT DISTINCT ") + column + " FROM attempts ORDER BY " + column,
               std::string("reading ") + column);
  std::vector<std::string> out;
  int rc;
  while ((rc = sqlite3_step(st.st)) == SQLITE_ROW) out.push_back(text_column(st.st, 0));
  if (rc != SQLITE_DONE) impl.fail(rc, std::string("reading ") + column);
  return out;
}
}  // namespace

std::vector<std::string> ExperienceLog::priority_sets() const { return distinct(*impl_, "priority_set"); }
std::vector<std::string> ExperienceLog::objects() const { return distinct(*impl_, "object"); }

std::string ExperienceLog::integrity_check() const {
  Statement st(*impl_, "PRAGMA integrity_check", "checking integrity");
  std::string out;
  int rc;
  while ((rc = sqlite3_step(st.st)) == SQLITE_ROW) {
    if (!out.empty()) out += "; ";
    out += text_column(st.st, 0);
  }
  if (rc != SQLITE_DONE) impl_->fail(rc, "checking integrity");
  return out;
}

bool looks_like_sqlite_file(const std::string& path) {
  check_input_file(path);  // a FIFO or a device would block or never end
  std::ifstream in(path, std::ios::binary);
  char header[16] = {};
  if (!in.read(header, sizeof header)) return false;
  return std::memcmp(header, "SQLite format 3", 16) == 0;
}

}  // namespace binpick
