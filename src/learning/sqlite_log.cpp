// The experience log in an SQLite file: a cell's own log, the embedded default.
#include <sqlite3.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <unordered_map>

#include "binpick/core/error.h"
#include "core/input_file.h"
#include "learning/log_backend.h"

namespace binpick {
namespace {

using log_sql::Dialect;

constexpr int kBusyTimeoutMs = 10000;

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

std::string_view view_column(sqlite3_stmt* st, int col) {
  const unsigned char* p = sqlite3_column_text(st, col);
  return p ? std::string_view(reinterpret_cast<const char*>(p), static_cast<size_t>(sqlite3_column_bytes(st, col)))
           : std::string_view();
}

std::string text_column(sqlite3_stmt* st, int col) { return std::string(view_column(st, col)); }

class StatementRow final : public log_sql::Row {
 public:
  explicit StatementRow(sqlite3_stmt* st) : st_(st) {}
  bool is_null(int col) const override { return sqlite3_column_type(st_, col) == SQLITE_NULL; }
  std::string_view text(int col) const override { return view_column(st_, col); }
  double real(int col) const override { return sqlite3_column_double(st_, col); }
  std::int64_t integer(int col) const override { return sqlite3_column_int64(st_, col); }

 private:
  sqlite3_stmt* st_;
};

class StatementParams final : public log_sql::Params {
 public:
  explicit StatementParams(sqlite3_stmt* st) : st_(st) {}
  void text(int i, const std::string& v) override {
    sqlite3_bind_text(st_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
  }
  void real(int i, double v) override { sqlite3_bind_double(st_, i, v); }
  void integer(int i, std::int64_t v) override { sqlite3_bind_int64(st_, i, v); }
  void null(int i) override { sqlite3_bind_null(st_, i); }

 private:
  sqlite3_stmt* st_;
};

class SqliteLog;

// RAII for a prepared statement.
struct Statement {
  sqlite3_stmt* st;
  Statement(const SqliteLog& log, const std::string& sql, const std::string& what);
  ~Statement() { sqlite3_finalize(st); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
};

void bind_where(sqlite3_stmt* st, const log_sql::Where& w) {
  sqlite3_bind_int64(st, 1, w.min_id);
  for (size_t i = 0; i < w.texts.size(); ++i) {
    sqlite3_bind_text(st, static_cast<int>(i + 2), w.texts[i].c_str(), static_cast<int>(w.texts[i].size()),
                      SQLITE_TRANSIENT);
  }
}

class SqliteLog final : public ExperienceLog::Impl {
 public:
  sqlite3* db = nullptr;

  ~SqliteLog() override {
    for (sqlite3_stmt* st : {insert_attempt_, find_attempt_}) {
      if (st) sqlite3_finalize(st);
    }
    if (db) sqlite3_close_v2(db);
  }

  const char* backend() const override { return "sqlite"; }

  // SQLite errors on a log are problems with that file (damaged, foreign, locked, disk
  // full), so they are reported as InputError naming it; misuse would be a bug.
  [[noreturn]] void fail(int rc, const std::string& what) const {
    std::string msg = db ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
    const int primary = rc & 0xff;
    if (primary == SQLITE_MISUSE || primary == SQLITE_RANGE) {
      throw std::logic_error(location + ": " + what + ": " + msg);
    }
    if (primary == SQLITE_NOTADB) {
      throw InputError(location, "", "not an SQLite database, so not a binpick experience log (" + msg + ")");
    }
    if (primary == SQLITE_CORRUPT) {
      throw InputError(location, "", "the experience log is damaged (" + msg + "); it was left untouched");
    }
    throw InputError(location, "", what + ": " + msg);
  }

  void exec(const std::string& sql, const std::string& what) const {
    char* err = nullptr;
    const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err);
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
    Statement st(*this, sql, what);
    const int rc = sqlite3_step(st.st);
    if (rc == SQLITE_ROW) return sqlite3_column_int64(st.st, 0);
    if (rc != SQLITE_DONE) fail(rc, what);
    return 0;
  }

  // Runs `body` in one write transaction (all or none).
  template <typename F>
  void in_transaction(const std::string& what, F&& body) {
    exec("BEGIN IMMEDIATE", what);
    try {
      body();
      exec("COMMIT", what);
    } catch (...) {
      sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
      throw;
    }
  }

  // Each query steps a prepared statement through its rows.
  template <typename F>
  void each_row(const std::string& sql, const log_sql::Where* w, const std::string& what, F&& on_row) const {
    Statement st(*this, sql, what);
    if (w) bind_where(st.st, *w);
    int rc;
    while ((rc = sqlite3_step(st.st)) == SQLITE_ROW) on_row(st.st);
    if (rc != SQLITE_DONE) fail(rc, what);
  }

  std::vector<std::int64_t> insert(const PickRecord* pick, const std::vector<AttemptRecord>& attempts,
                                   std::int64_t* pick_id) override {
    std::vector<std::int64_t> ids;
    ids.reserve(attempts.size());
    auto body = [&] {
      std::int64_t pid = 0;
      if (pick) {
        Statement find(*this, "SELECT id FROM picks WHERE uid = ?1", "recording a pick");
        sqlite3_bind_text(find.st, 1, pick->uid.c_str(), static_cast<int>(pick->uid.size()), SQLITE_TRANSIENT);
        const int rc = sqlite3_step(find.st);
        if (rc == SQLITE_ROW) {  // stored already: return it as it is
          pid = sqlite3_column_int64(find.st, 0);
          each_row("SELECT id FROM attempts WHERE pick_id = " + std::to_string(pid) + " ORDER BY id", nullptr,
                   "recording a pick", [&](sqlite3_stmt* st) { ids.push_back(sqlite3_column_int64(st, 0)); });
          *pick_id = pid;
          return;
        }
        if (rc != SQLITE_DONE) fail(rc, "recording a pick");
        Statement st(*this,
                     std::string("INSERT INTO picks (") + log_sql::kPickInsertColumns +
                         ") VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, ?19)",
                     "recording a pick");
        StatementParams params(st.st);
        log_sql::encode_pick(*pick, static_cast<int>(attempts.size()), params);
        const int ins = sqlite3_step(st.st);
        if (ins != SQLITE_DONE) fail(ins, "recording a pick");
        pid = sqlite3_last_insert_rowid(db);
        *pick_id = pid;
      }
      for (const AttemptRecord& a : attempts) ids.push_back(insert_attempt(a, pid));
    };
    if (!pick && attempts.size() == 1) {
      // One statement in autocommit mode is one transaction: with synchronous=FULL it is
      // on disk when sqlite3_step returns.
      body();
    } else {
      in_transaction(pick ? "recording a pick" : "recording a batch", body);
    }
    return ids;
  }

  void for_each_pick(const AttemptFilter& f, const std::function<void(const PickRecord&)>& fn) const override {
    if (schema_version < 3) return;
    const log_sql::Where w = log_sql::make_where(f, Dialect::SQLite);
    each_row("SELECT " + log_sql::pick_columns(schema_version) + " FROM picks" + w.sql + " ORDER BY id", &w,
             "reading picks", [&](sqlite3_stmt* st) { fn(log_sql::decode_pick(StatementRow(st), location)); });
  }

  PickTotals pick_totals(const AttemptFilter& f) const override {
    PickTotals t;
    if (schema_version < 3) return t;
    const log_sql::Where w = log_sql::make_where(f, Dialect::SQLite);
    each_row("SELECT count(*), coalesce(sum(status <> 'no_object'), 0), coalesce(sum(success), 0), "
             "coalesce(sum(cycle_s), 0) FROM picks" + w.sql,
             &w, "totalling picks", [&](sqlite3_stmt* st) {
               t.picks = sqlite3_column_int64(st, 0);
               t.with_part = sqlite3_column_int64(st, 1);
               t.picked = sqlite3_column_int64(st, 2);
               t.cycle_s = sqlite3_column_double(st, 3);
             });
    return t;
  }

  std::int64_t count(const AttemptFilter& f) const override {
    const log_sql::Where w = log_sql::make_where(f, Dialect::SQLite, /*use_index=*/true);
    std::int64_t n = 0;
    each_row("SELECT count(*) FROM attempts" + w.sql, &w, "counting attempts",
             [&](sqlite3_stmt* st) { n = sqlite3_column_int64(st, 0); });
    return n;
  }

  // The streaming queries read a large share of the rows in id order: a table scan in
  // rowid order beats index lookups plus a sort by id (10x on a 10^6-attempt log), hence
  // make_where without the index.
  void for_each_attempt(const AttemptFilter& f, const std::function<void(const AttemptRecord&)>& fn) const override {
    const log_sql::Where w = log_sql::make_where(f, Dialect::SQLite);
    each_row("SELECT " + log_sql::attempt_columns(schema_version) + " FROM attempts" + w.sql + " ORDER BY id", &w,
             "reading attempts", [&](sqlite3_stmt* st) { fn(log_sql::decode_attempt(StatementRow(st), location)); });
  }

  std::optional<AttemptRecord> attempt(std::int64_t id) const override {
    std::optional<AttemptRecord> out;
    log_sql::Where w;
    w.min_id = id;
    w.sql = " WHERE id = ?1";
    each_row("SELECT " + log_sql::attempt_columns(schema_version) + " FROM attempts" + w.sql, &w, "reading an attempt",
             [&](sqlite3_stmt* st) { out = log_sql::decode_attempt(StatementRow(st), location); });
    return out;
  }

  void for_each_outcome(const AttemptFilter& f, const std::function<void(const OutcomeRow&)>& fn) const override {
    const log_sql::Where w = log_sql::make_where(f, Dialect::SQLite);
    OutcomeRow row;
    each_row("SELECT id, object, grasp_id, priority_set, success, planning_time_ms, motion_time_s FROM attempts" +
                 w.sql + " ORDER BY id",
             &w, "reading outcomes", [&](sqlite3_stmt* st) {
               row.id = sqlite3_column_int64(st, 0);
               row.object = view_column(st, 1);
               row.grasp_id = view_column(st, 2);
               row.priority_set = view_column(st, 3);
               row.success = sqlite3_column_int(st, 4) != 0;
               row.planning_time_ms = sqlite3_column_double(st, 5);
               row.motion_time_s = sqlite3_column_double(st, 6);
               fn(row);
             });
  }

  std::vector<GraspOutcomeCount> outcome_counts(const AttemptFilter& f) const override {
    // Aggregated here rather than with GROUP BY: one pass in rowid order needs no
    // sorter, and it is the same pass whatever the filter.
    std::unordered_map<std::string, GraspOutcomeCount> by_id;
    std::string key;
    for_each_outcome(f, [&](const OutcomeRow& r) {
      key.assign(r.grasp_id);
      auto it = by_id.find(key);
      if (it == by_id.end()) it = by_id.emplace(key, GraspOutcomeCount{key, 0, 0}).first;
      ++it->second.trials;
      it->second.successes += r.success ? 1 : 0;
    });
    std::vector<GraspOutcomeCount> out;
    out.reserve(by_id.size());
    for (auto& [id, c] : by_id) out.push_back(std::move(c));
    log_sql::sort_counts(out);
    return out;
  }

  std::vector<std::string> distinct(const char* column) const override {
    std::vector<std::string> out;
    each_row(std::string("SELECT DISTINCT ") + column + " FROM attempts ORDER BY " + column, nullptr,
             std::string("reading ") + column, [&](sqlite3_stmt* st) { out.push_back(text_column(st, 0)); });
    return out;
  }

  std::int64_t publish(const PublishedPrioritySet& set) override {
    Statement st(*this, log_sql::set_insert(Dialect::SQLite), "publishing a priority set");
    StatementParams p(st.st);
    log_sql::encode_set(set, p);
    const int rc = sqlite3_step(st.st);
    if (rc != SQLITE_DONE) fail(rc, "publishing a priority set");
    return sqlite3_last_insert_rowid(db);
  }

  std::vector<PublishedPrioritySet> published(const std::string& cell, const std::string& object,
                                              int limit) const override {
    std::vector<PublishedPrioritySet> out;
    Statement st(*this,
                 object.empty() ? std::string("SELECT ") + log_sql::kSetColumns + " FROM priority_sets ORDER BY id"
                                : log_sql::set_in_force_query(Dialect::SQLite),
                 "reading the published priority sets");
    if (!object.empty()) {
      StatementParams p(st.st);
      p.text(1, object);
      p.text(2, cell);
      p.integer(3, limit);
    }
    int rc;
    while ((rc = sqlite3_step(st.st)) == SQLITE_ROW) out.push_back(log_sql::decode_set(StatementRow(st.st)));
    if (rc != SQLITE_DONE) fail(rc, "reading the published priority sets");
    return out;
  }

  std::string integrity_check() const override {
    std::string out;
    each_row("PRAGMA integrity_check", nullptr, "checking integrity", [&](sqlite3_stmt* st) {
      if (!out.empty()) out += "; ";
      out += text_column(st, 0);
    });
    if (out != "ok" || schema_version < 3) return out;
    // The store's own invariant: a pick's attempt count is the attempts that refer to it.
    std::int64_t bad = 0;
    each_row(log_sql::kPickCountCheck, nullptr, "checking integrity",
             [&](sqlite3_stmt* st) { bad = sqlite3_column_int64(st, 0); });
    if (bad > 0) return std::to_string(bad) + " " + log_sql::kPickCountProblem;
    return out;
  }

 private:
  sqlite3_stmt* insert_attempt_ = nullptr;
  sqlite3_stmt* find_attempt_ = nullptr;

  std::int64_t insert_attempt(const AttemptRecord& a, std::int64_t pick_id) {
    if (!insert_attempt_) {
      insert_attempt_ = prepare(std::string("INSERT INTO attempts (") + log_sql::kAttemptInsertColumns +
                                    ") VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, "
                                    "?17, ?18) ON CONFLICT (uid) DO NOTHING",
                                "preparing the insert");
      find_attempt_ = prepare("SELECT id FROM attempts WHERE uid = ?1", "preparing the insert");
    }
    sqlite3_reset(insert_attempt_);
    sqlite3_clear_bindings(insert_attempt_);
    StatementParams params(insert_attempt_);
    log_sql::encode_attempt(a, pick_id, params);
    const int rc = sqlite3_step(insert_attempt_);
    sqlite3_reset(insert_attempt_);
    if (rc != SQLITE_DONE) fail(rc, "recording an attempt");
    if (sqlite3_changes(db) == 1) return sqlite3_last_insert_rowid(db);
    // Stored already (a retried record): its stored id.
    sqlite3_reset(find_attempt_);
    sqlite3_bind_text(find_attempt_, 1, a.uid.c_str(), static_cast<int>(a.uid.size()), SQLITE_TRANSIENT);
    const int found = sqlite3_step(find_attempt_);
    const std::int64_t id = found == SQLITE_ROW ? sqlite3_column_int64(find_attempt_, 0) : 0;
    sqlite3_reset(find_attempt_);
    if (found != SQLITE_ROW) fail(found, "recording an attempt");
    return id;
  }
};

Statement::Statement(const SqliteLog& log, const std::string& sql, const std::string& what)
    : st(log.prepare(sql, what)) {}

// meta.schema_version into log.schema_version; InputError when it is missing or newer.
void read_schema_version(SqliteLog& log) {
  std::optional<std::string> text;
  log.each_row("SELECT value FROM meta WHERE key = 'schema_version'", nullptr, "reading the schema version",
               [&](sqlite3_stmt* st) { text = text_column(st, 0); });
  if (!text) throw InputError(log.location, "meta.schema_version", "missing: the log is damaged");
  log.schema_version = log_sql::parse_schema_version(*text, log.location);
}

void check_binpick_file(SqliteLog& log) {
  // The first read of a foreign file fails with SQLITE_NOTADB; an empty file reads as
  // an empty database with application id 0.
  const std::int64_t app_id = log.single_int("PRAGMA application_id", "reading the application id");
  if (app_id == 0 && log.single_int("PRAGMA page_count", "reading the file") == 0) {
    throw InputError(log.location, "", "the file is empty: no experience log was ever completed in it (a creation cut "
                                       "short leaves nothing); it holds no attempts");
  }
  if (app_id != ExperienceLog::kApplicationId) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "not a binpick experience log (SQLite application id 0x%08llx, expected 0x%08x)",
                  static_cast<unsigned long long>(static_cast<std::uint32_t>(app_id)),
                  static_cast<unsigned>(ExperienceLog::kApplicationId));
    throw InputError(log.location, "", buf);
  }
  if (log.single_int("SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = 'meta'",
                     "reading the schema") == 0) {
    throw InputError(log.location, "meta", "binpick application id but no meta table: the log is damaged");
  }
  read_schema_version(log);
}

void configure_writer(SqliteLog& log) {
  // journal_mode is persistent in the file; synchronous=FULL makes every commit fsync
  // the WAL before returning (see the header for why not NORMAL).
  std::string mode;
  log.each_row("PRAGMA journal_mode = WAL", nullptr, "switching to WAL mode",
               [&](sqlite3_stmt* st) { mode = text_column(st, 0); });
  if (mode != "wal") {
    throw InputError(log.location, "", "cannot use WAL mode on this file system (got journal mode '" + mode + "')");
  }
  log.exec("PRAGMA synchronous = FULL", "setting synchronous mode");
}

// Creates the schema in an empty file; false when another connection made the file a
// log first (several cells, or the shards of an experiment, opening a new file at
// once: the check runs inside the write transaction, which they take in turn).
bool create_schema(SqliteLog& log) {
  char pragma[80];
  std::snprintf(pragma, sizeof pragma, "PRAGMA application_id = %d", ExperienceLog::kApplicationId);
  bool created = false;
  log.in_transaction("creating the log", [&] {
    // (page_count is no test here: the transaction itself gives the file its first page)
    if (log.single_int("SELECT count(*) FROM sqlite_master", "reading the file") != 0) return;
    created = true;
    log.exec(pragma, "setting the application id");
    for (const std::string& step : log_sql::schema_steps(Dialect::SQLite, 0, ExperienceLog::kSchemaVersion,
                                                         new_record_uid())) {
      log.exec(step, "creating the schema");
    }
    Statement st(log, "INSERT INTO meta (key, value) VALUES ('schema_version', ?1), ('created', ?2)",
                 "creating the meta table");
    const std::string version = std::to_string(ExperienceLog::kSchemaVersion);
    const std::string now = utc_now_iso8601();
    sqlite3_bind_text(st.st, 1, version.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(st.st, 2, now.c_str(), -1, SQLITE_TRANSIENT);
    const int rc = sqlite3_step(st.st);
    if (rc != SQLITE_DONE) log.fail(rc, "creating the meta table");
  });
  if (created) log.schema_version = ExperienceLog::kSchemaVersion;
  return created;
}

void migrate(SqliteLog& log) {
  if (log.schema_version >= ExperienceLog::kSchemaVersion) return;
  log.in_transaction("migrating the schema", [&] {
    // Another writer may have migrated the file since it was opened.
    read_schema_version(log);
    if (log.schema_version >= ExperienceLog::kSchemaVersion) return;
    for (const std::string& step :
         log_sql::schema_steps(Dialect::SQLite, log.schema_version, ExperienceLog::kSchemaVersion, new_record_uid())) {
      log.exec(step, "migrating the schema to version " + std::to_string(ExperienceLog::kSchemaVersion));
    }
    log.exec("UPDATE meta SET value = '" + std::to_string(ExperienceLog::kSchemaVersion) +
                 "' WHERE key = 'schema_version'",
             "migrating the schema");
  });
  log.schema_version = ExperienceLog::kSchemaVersion;
}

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

std::unique_ptr<ExperienceLog::Impl> open_sqlite_log(const std::string& path, ExperienceLog::Mode mode) {
  using Mode = ExperienceLog::Mode;
  const bool exists = file_exists(path);
  const bool may_create = mode == Mode::Create || mode == Mode::OpenOrCreate;
  if (exists && !is_regular_file(path)) throw InputError(path, "", "not a regular file");
  if (!may_create && !exists) throw InputError(path, "", "no such experience log");
  if (exists && mode == Mode::ReadOnly) roll_back_hot_journal(path);
  auto log = std::make_unique<SqliteLog>();
  log->location = path;
  log->read_only = mode == Mode::ReadOnly;
  int flags = SQLITE_OPEN_NOMUTEX;
  if (may_create) {
    flags |= SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
  } else if (mode == Mode::OpenExisting) {
    flags |= SQLITE_OPEN_READWRITE;
  } else {
    flags |= SQLITE_OPEN_READONLY;
  }
  int rc = sqlite3_open_v2(path.c_str(), &log->db, flags, nullptr);
  if (rc == SQLITE_OK && mode == Mode::ReadOnly && !readable(log->db) && file_size(path + "-wal") <= 0) {
    // A WAL log copied or archived into a read-only folder without its -shm file: SQLite
    // cannot create the -shm, so it cannot read. With no -wal content there is nothing
    // beyond the main file, which is then read as immutable (no locks, no -shm).
    sqlite3_close_v2(log->db);
    log->db = nullptr;
    rc = sqlite3_open_v2(immutable_uri(path).c_str(), &log->db, flags | SQLITE_OPEN_URI, nullptr);
  }
  if (rc != SQLITE_OK) log->fail(rc, "cannot open");
  sqlite3_extended_result_codes(log->db, 1);
  sqlite3_busy_timeout(log->db, kBusyTimeoutMs);
  // An empty database (a new file, or one whose creation was cut short: the schema is
  // created in one transaction, so a crash leaves either nothing or a whole schema)
  // becomes a new log; it holds no data that could be lost. A foreign file fails this
  // first read with SQLITE_NOTADB and is left untouched.
  if (may_create && log->single_int("PRAGMA page_count", "reading the file") == 0 && create_schema(*log)) {
    configure_writer(*log);
  } else if (mode == Mode::Create) {
    throw InputError(path, "", "already exists; refusing to overwrite it with a new log");
  } else {
    // Validate before anything writes: a foreign file must stay byte-for-byte the same.
    check_binpick_file(*log);
    if (mode == Mode::ReadOnly) {
      log->exec("PRAGMA query_only = 1", "opening read-only");
    } else {
      configure_writer(*log);
      migrate(*log);
    }
  }
  return log;
}

bool looks_like_sqlite_file(const std::string& path) {
  check_input_file(path);  // a FIFO or a device would block or never end
  std::ifstream in(path, std::ios::binary);
  char header[16] = {};
  if (!in.read(header, sizeof header)) return false;
  return std::memcmp(header, "SQLite format 3", 16) == 0;
}

}  // namespace binpick
