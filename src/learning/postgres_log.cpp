// The experience log in a PostgreSQL database: one store for a fleet of cells, through
// libpq. The schema and its migrations are the SQLite file's (log_backend.cpp).
#include <libpq-fe.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <unordered_map>

#include "binpick/core/error.h"
#include "learning/log_backend.h"

namespace binpick {
namespace {

using log_sql::Dialect;

// Rows fetched per round trip when streaming, and per multi-row INSERT.
constexpr int kFetchRows = 10000;
constexpr size_t kInsertRows = 1000;
// The advisory lock that serialises creating and migrating a store ("BPLG").
constexpr long long kSchemaLock = 0x42504C47;
// meta.application of a binpick store (SQLite files have PRAGMA application_id).
constexpr const char* kApplication = "binpick experience log";

struct Result {
  PGresult* r = nullptr;
  explicit Result(PGresult* res) : r(res) {}
  ~Result() { PQclear(r); }
  Result(Result&& o) noexcept : r(o.r) { o.r = nullptr; }
  Result(const Result&) = delete;
  Result& operator=(const Result&) = delete;
  Result& operator=(Result&&) = delete;
  int rows() const { return PQntuples(r); }
  std::string_view value(int row, int col) const {
    return std::string_view(PQgetvalue(r, row, col), static_cast<size_t>(PQgetlength(r, row, col)));
  }
};

class ResultRow final : public log_sql::Row {
 public:
  ResultRow(const PGresult* r, int row) : r_(r), row_(row) {}
  bool is_null(int col) const override { return PQgetisnull(r_, row_, col) != 0; }
  std::string_view text(int col) const override {
    return std::string_view(PQgetvalue(r_, row_, col), static_cast<size_t>(PQgetlength(r_, row_, col)));
  }
  double real(int col) const override { return std::strtod(PQgetvalue(r_, row_, col), nullptr); }
  std::int64_t integer(int col) const override { return std::strtoll(PQgetvalue(r_, row_, col), nullptr, 10); }

 private:
  const PGresult* r_;
  int row_;
};

// Text-format parameters, numbered from 1.
class TextParams final : public log_sql::Params {
 public:
  void text(int i, const std::string& v) override { at(i) = v; }
  void real(int i, double v) override {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);  // round-trips exactly
    at(i) = buf;
  }
  void integer(int i, std::int64_t v) override { at(i) = std::to_string(v); }
  void null(int i) override { at(i).reset(); }
  std::vector<const char*> pointers() const {
    std::vector<const char*> out;
    out.reserve(values_.size());
    for (const auto& v : values_) out.push_back(v ? v->c_str() : nullptr);
    return out;
  }

 private:
  std::vector<std::optional<std::string>> values_;
  std::optional<std::string>& at(int i) {
    if (static_cast<size_t>(i) > values_.size()) values_.resize(static_cast<size_t>(i));
    return values_[static_cast<size_t>(i - 1)];
  }
};

bool contains(const std::string& text, const char* part) { return text.find(part) != std::string::npos; }

std::string trimmed(const char* message) {
  std::string s = message ? message : "";
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  for (char& c : s) {
    if (c == '\n') c = ' ';
  }
  return s;
}

class PostgresLog final : public ExperienceLog::Impl {
 public:
  PGconn* conn = nullptr;

  ~PostgresLog() override {
    if (conn) PQfinish(conn);
  }

  const char* backend() const override { return "postgresql"; }

  // A failed statement: the connection is gone (LogUnavailable: retry later), or the
  // server refused the statement (InputError).
  [[noreturn]] void fail(const PGresult* r, const std::string& what) const {
    const std::string msg = trimmed(r ? PQresultErrorMessage(r) : PQerrorMessage(conn));
    if (PQstatus(conn) == CONNECTION_BAD) {
      throw LogUnavailable(location, "", what + ": the connection to the server was lost (" + msg +
                                             "); records of this call may or may not be stored, and retrying them "
                                             "is safe");
    }
    const char* state = r ? PQresultErrorField(r, PG_DIAG_SQLSTATE) : nullptr;
    throw InputError(location, "", what + ": " + msg + (state ? std::string(" [SQLSTATE ") + state + "]" : ""));
  }

  // Reconnects a broken connection before a call (a server restarted since the last).
  void ensure_connected() const {
    if (PQstatus(conn) == CONNECTION_OK) return;
    PQreset(conn);
    if (PQstatus(conn) != CONNECTION_OK) {
      throw LogUnavailable(location, "", "cannot reach the server: " + trimmed(PQerrorMessage(conn)));
    }
  }

  Result run(const std::string& sql, const TextParams* params, const std::string& what,
             ExecStatusType expect = PGRES_TUPLES_OK) const {
    const std::vector<const char*> values = params ? params->pointers() : std::vector<const char*>{};
    Result res(PQexecParams(conn, sql.c_str(), static_cast<int>(values.size()), nullptr, values.data(), nullptr,
                            nullptr, 0));
    if (PQresultStatus(res.r) != expect) fail(res.r, what);
    return res;
  }

  void command(const std::string& sql, const std::string& what) const { run(sql, nullptr, what, PGRES_COMMAND_OK); }

  // Several statements in one string (the schema steps), by the simple protocol.
  void script(const std::string& sql, const std::string& what) const {
    Result res(PQexec(conn, sql.c_str()));
    if (PQresultStatus(res.r) != PGRES_COMMAND_OK && PQresultStatus(res.r) != PGRES_TUPLES_OK) fail(res.r, what);
  }

  // Runs `body` in one transaction (all or none); nested calls join the outer one.
  template <typename F>
  void in_transaction(const std::string& what, bool read_only_tx, F&& body) const {
    if (depth_ > 0) {
      body();
      return;
    }
    command(read_only_tx ? "BEGIN READ ONLY" : "BEGIN", what);
    ++depth_;
    try {
      body();
      --depth_;
      command("COMMIT", what);
    } catch (...) {
      if (depth_ > 0) --depth_;
      if (PQstatus(conn) == CONNECTION_OK) PQclear(PQexec(conn, "ROLLBACK"));
      throw;
    }
  }

  // Streams a query's rows through a cursor, kFetchRows per round trip.
  template <typename F>
  void stream(const std::string& select, const TextParams* params, const std::string& what, F&& on_row) const {
    ensure_connected();
    const std::string cursor = "binpick_rows_" + std::to_string(++cursors_);
    in_transaction(what, true, [&] {
      run("DECLARE " + cursor + " NO SCROLL CURSOR FOR " + select, params, what, PGRES_COMMAND_OK);
      const std::string fetch = "FETCH FORWARD " + std::to_string(kFetchRows) + " FROM " + cursor;
      for (;;) {
        Result chunk = run(fetch, nullptr, what);
        for (int i = 0; i < chunk.rows(); ++i) on_row(chunk.r, i);
        if (chunk.rows() < kFetchRows) break;
      }
      command("CLOSE " + cursor, what);
    });
  }

  static TextParams where_params(const log_sql::Where& w) {
    TextParams p;
    p.integer(1, w.min_id);
    for (size_t i = 0; i < w.texts.size(); ++i) p.text(static_cast<int>(i + 2), w.texts[i]);
    return p;
  }

  Result query(const std::string& sql, const log_sql::Where& w, const std::string& what) const {
    ensure_connected();
    const TextParams p = where_params(w);
    return run(sql + w.sql, &p, what);
  }

  std::vector<std::int64_t> insert(const PickRecord* pick, const std::vector<AttemptRecord>& attempts,
                                   std::int64_t* pick_id) override {
    ensure_connected();
    std::vector<std::int64_t> ids;
    auto body = [&] {
      ids.clear();
      std::int64_t pid = 0;
      if (pick) {
        TextParams p;
        log_sql::encode_pick(*pick, static_cast<int>(attempts.size()), p);
        Result r = run(std::string("INSERT INTO picks (") + log_sql::kPickInsertColumns + ") VALUES (" +
                           placeholders(1, log_sql::kPickInsertCount) + ") ON CONFLICT (uid) DO NOTHING RETURNING id",
                       &p, "recording a pick");
        if (r.rows() == 0) {  // stored already (a retried pick): return it as it is
          TextParams u;
          u.text(1, pick->uid);
          Result found = run("SELECT id FROM picks WHERE uid = $1", &u, "recording a pick");
          if (found.rows() != 1) fail(nullptr, "recording a pick");
          *pick_id = std::strtoll(PQgetvalue(found.r, 0, 0), nullptr, 10);
          TextParams q;
          q.integer(1, *pick_id);
          Result stored = run("SELECT id FROM attempts WHERE pick_id = $1 ORDER BY id", &q, "recording a pick");
          for (int i = 0; i < stored.rows(); ++i) ids.push_back(std::strtoll(PQgetvalue(stored.r, i, 0), nullptr, 10));
          return;
        }
        pid = std::strtoll(PQgetvalue(r.r, 0, 0), nullptr, 10);
        *pick_id = pid;
      }
      for (size_t start = 0; start < attempts.size(); start += kInsertRows) {
        const size_t end = std::min(attempts.size(), start + kInsertRows);
        insert_attempts(attempts, start, end, pid, ids);
      }
    };
    if (!pick && attempts.size() == 1) {
      body();  // one statement is one transaction
    } else {
      in_transaction(pick ? "recording a pick" : "recording a batch", false, body);
    }
    return ids;
  }

  void for_each_pick(const AttemptFilter& f, const std::function<void(const PickRecord&)>& fn) const override {
    if (schema_version < 3) return;
    const log_sql::Where w = log_sql::make_where(f, Dialect::PostgreSQL);
    const TextParams p = where_params(w);
    stream("SELECT " + log_sql::pick_columns(schema_version) + " FROM picks" + w.sql + " ORDER BY id", &p,
           "reading picks", [&](const PGresult* r, int i) { fn(log_sql::decode_pick(ResultRow(r, i), location)); });
  }

  PickTotals pick_totals(const AttemptFilter& f) const override {
    PickTotals t;
    if (schema_version < 3) return t;
    Result r = query("SELECT count(*), coalesce(sum(CASE WHEN status <> 'no_object' THEN 1 ELSE 0 END), 0), "
                     "coalesce(sum(success), 0), coalesce(sum(cycle_s), 0) FROM picks",
                     log_sql::make_where(f, Dialect::PostgreSQL), "totalling picks");
    const ResultRow row(r.r, 0);
    t.picks = row.integer(0);
    t.with_part = row.integer(1);
    t.picked = row.integer(2);
    t.cycle_s = row.real(3);
    return t;
  }

  std::int64_t count(const AttemptFilter& f) const override {
    Result r = query("SELECT count(*) FROM attempts", log_sql::make_where(f, Dialect::PostgreSQL), "counting attempts");
    return ResultRow(r.r, 0).integer(0);
  }

  void for_each_attempt(const AttemptFilter& f, const std::function<void(const AttemptRecord&)>& fn) const override {
    const log_sql::Where w = log_sql::make_where(f, Dialect::PostgreSQL);
    const TextParams p = where_params(w);
    stream("SELECT " + log_sql::attempt_columns(schema_version) + " FROM attempts" + w.sql + " ORDER BY id", &p,
           "reading attempts",
           [&](const PGresult* r, int i) { fn(log_sql::decode_attempt(ResultRow(r, i), location)); });
  }

  std::optional<AttemptRecord> attempt(std::int64_t id) const override {
    ensure_connected();
    TextParams p;
    p.integer(1, id);
    Result r = run("SELECT " + log_sql::attempt_columns(schema_version) + " FROM attempts WHERE id = $1", &p,
                   "reading an attempt");
    if (r.rows() == 0) return std::nullopt;
    return log_sql::decode_attempt(ResultRow(r.r, 0), location);
  }

  void for_each_outcome(const AttemptFilter& f, const std::function<void(const OutcomeRow&)>& fn) const override {
    const log_sql::Where w = log_sql::make_where(f, Dialect::PostgreSQL);
    const TextParams p = where_params(w);
    OutcomeRow row;
    stream("SELECT id, object, grasp_id, priority_set, success, planning_time_ms, motion_time_s FROM attempts" + w.sql +
               " ORDER BY id",
           &p, "reading outcomes", [&](const PGresult* r, int i) {
             const ResultRow v(r, i);
             row.id = v.integer(0);
             row.object = v.text(1);
             row.grasp_id = v.text(2);
             row.priority_set = v.text(3);
             row.success = v.integer(4) != 0;
             row.planning_time_ms = v.real(5);
             row.motion_time_s = v.real(6);
             fn(row);
           });
  }

  // On the server: one GROUP BY, so only the per-grasp totals cross the network.
  std::vector<GraspOutcomeCount> outcome_counts(const AttemptFilter& f) const override {
    const log_sql::Where w = log_sql::make_where(f, Dialect::PostgreSQL, /*use_index=*/true);
    ensure_connected();
    const TextParams p = where_params(w);
    Result r = run("SELECT grasp_id, count(*), coalesce(sum(success), 0) FROM attempts" + w.sql + " GROUP BY grasp_id",
                   &p, "counting outcomes");
    std::vector<GraspOutcomeCount> out;
    out.reserve(static_cast<size_t>(r.rows()));
    for (int i = 0; i < r.rows(); ++i) {
      const ResultRow row(r.r, i);
      out.push_back(GraspOutcomeCount{std::string(row.text(0)), row.integer(1), row.integer(2)});
    }
    log_sql::sort_counts(out);
    return out;
  }

  std::vector<std::string> distinct(const char* column) const override {
    ensure_connected();
    Result r = run(std::string("SELECT DISTINCT ") + column + " FROM attempts", nullptr, std::string("reading ") + column);
    std::vector<std::string> out;
    for (int i = 0; i < r.rows(); ++i) out.emplace_back(r.value(i, 0));
    std::sort(out.begin(), out.end());
    return out;
  }

  std::int64_t publish(const PublishedPrioritySet& set) override {
    ensure_connected();
    TextParams p;
    log_sql::encode_set(set, p);
    Result r = run(log_sql::set_insert(Dialect::PostgreSQL), &p, "publishing a priority set");
    return ResultRow(r.r, 0).integer(0);
  }

  std::vector<PublishedPrioritySet> published(const std::string& cell, const std::string& object,
                                              int limit) const override {
    ensure_connected();
    TextParams p;
    if (!object.empty()) {
      p.text(1, object);
      p.text(2, cell);
      p.integer(3, limit);
    }
    Result r = run(object.empty() ? std::string("SELECT ") + log_sql::kSetColumns + " FROM priority_sets ORDER BY id"
                                  : log_sql::set_in_force_query(Dialect::PostgreSQL),
                   object.empty() ? nullptr : &p, "reading the published priority sets");
    std::vector<PublishedPrioritySet> out;
    for (int i = 0; i < r.rows(); ++i) out.push_back(log_sql::decode_set(ResultRow(r.r, i)));
    return out;
  }

  std::string integrity_check() const override {
    ensure_connected();
    std::vector<std::string> problems;
    if (schema_version >= 3) {
      Result r = run(log_sql::kPickCountCheck, nullptr, "checking integrity");
      const std::int64_t bad = ResultRow(r.r, 0).integer(0);
      if (bad > 0) problems.push_back(std::to_string(bad) + " " + log_sql::kPickCountProblem);
    }
    if (schema_version >= 4) {
      Result r = run("SELECT (SELECT count(*) FROM attempts WHERE uid IS NULL) + (SELECT count(*) FROM picks WHERE uid "
                     "IS NULL)",
                     nullptr, "checking integrity");
      const std::int64_t bad = ResultRow(r.r, 0).integer(0);
      if (bad > 0) problems.push_back(std::to_string(bad) + " records without a uid");
    }
    std::string out;
    for (const std::string& p : problems) out += (out.empty() ? "" : "; ") + p;
    return out.empty() ? "ok" : out;
  }

 private:
  mutable int depth_ = 0;
  mutable long long cursors_ = 0;

  static std::string placeholders(int first, int count) {
    std::string s;
    for (int i = 0; i < count; ++i) s += (i ? ", $" : "$") + std::to_string(first + i);
    return s;
  }

  // One multi-row INSERT of attempts[start, end); the rows stored already (their uid
  // is in the store) keep their ids.
  void insert_attempts(const std::vector<AttemptRecord>& attempts, size_t start, size_t end, std::int64_t pick_id,
                       std::vector<std::int64_t>& ids) {
    TextParams p;
    std::string sql = std::string("INSERT INTO attempts (") + log_sql::kAttemptInsertColumns + ") VALUES ";
    for (size_t k = start; k < end; ++k) {
      const int first = static_cast<int>(k - start) * log_sql::kAttemptInsertCount + 1;
      log_sql::encode_attempt(attempts[k], pick_id, p, first);
      sql += (k > start ? ", (" : "(") + placeholders(first, log_sql::kAttemptInsertCount) + ")";
    }
    sql += " ON CONFLICT (uid) DO NOTHING RETURNING uid, id";
    Result r = run(sql, &p, "recording attempts");
    std::unordered_map<std::string, std::int64_t> by_uid;
    for (int i = 0; i < r.rows(); ++i) by_uid.emplace(r.value(i, 0), std::strtoll(PQgetvalue(r.r, i, 1), nullptr, 10));
    if (by_uid.size() < end - start) {
      TextParams q;
      std::string find = "SELECT uid, id FROM attempts WHERE uid IN (";
      int n = 0;
      for (size_t k = start; k < end; ++k) {
        if (by_uid.count(attempts[k].uid)) continue;
        q.text(++n, attempts[k].uid);
        find += (n > 1 ? ", $" : "$") + std::to_string(n);
      }
      Result stored = run(find + ")", &q, "recording attempts");
      for (int i = 0; i < stored.rows(); ++i) {
        by_uid.emplace(stored.value(i, 0), std::strtoll(PQgetvalue(stored.r, i, 1), nullptr, 10));
      }
    }
    for (size_t k = start; k < end; ++k) {
      const auto it = by_uid.find(attempts[k].uid);
      if (it == by_uid.end()) fail(nullptr, "recording attempts (a stored uid went missing)");
      ids.push_back(it->second);
    }
  }
};

// Connects, or says why not: a malformed URL and refused credentials are the user's to
// fix (InputError), a server that does not answer is LogUnavailable.
PGconn* connect(const std::string& url, const std::string& location, bool read_only, const LogOpenOptions& o) {
  char* parse_error = nullptr;
  PQconninfoOption* parsed = PQconninfoParse(url.c_str(), &parse_error);
  if (!parsed) {
    const std::string msg = trimmed(parse_error ? parse_error : "out of memory");
    PQfreemem(parse_error);
    throw InputError(location, "", "malformed server URL: " + msg +
                                       " (expected postgresql://user[:password]@host[:port]/database[?options])");
  }
  PQconninfoFree(parsed);
  // Ours first, so that the URL's own settings (connect_timeout, options) win.
  const std::string timeout = std::to_string(std::max(1, o.connect_timeout_s));
  const std::string options =
      std::string("-c client_min_messages=warning") + (read_only ? " -c default_transaction_read_only=on" : "");
  const char* keys[] = {"connect_timeout", "application_name", "options", "dbname", nullptr};
  const char* values[] = {timeout.c_str(), "binpick", options.c_str(), url.c_str(), nullptr};
  PGconn* conn = PQconnectdbParams(keys, values, /*expand_dbname=*/1);
  if (!conn) throw LogUnavailable(location, "", "cannot connect: out of memory");
  // The server's messages outside a call (a shutdown's "terminating connection") reach
  // the caller as errors of the next call; libpq would also print them to stderr.
  PQsetNoticeProcessor(conn, [](void*, const char*) {}, nullptr);
  if (PQstatus(conn) == CONNECTION_OK) return conn;
  const std::string msg = trimmed(PQerrorMessage(conn));
  PQfinish(conn);
  if (contains(msg, "authentication failed") || contains(msg, "no password supplied") ||
      contains(msg, "password is required") || contains(msg, "role \"")) {
    throw InputError(location, "", "the server refused the credentials: " + msg);
  }
  if (contains(msg, "database \"") && contains(msg, "does not exist")) {
    throw InputError(location, "", "no such database on the server: " + msg + " (create it with createdb first)");
  }
  throw LogUnavailable(location, "", "cannot reach the server: " + msg);
}

void check_store(PostgresLog& log, ExperienceLog::Mode mode, const LogOpenOptions& o);

}  // namespace

std::unique_ptr<ExperienceLog::Impl> open_postgres_log(const std::string& url, ExperienceLog::Mode mode,
                                                       const LogOpenOptions& options) {
  auto log = std::make_unique<PostgresLog>();
  log->location = printable_location(url);
  log->read_only = mode == ExperienceLog::Mode::ReadOnly;
  log->conn = connect(url, log->location, log->read_only, options);
  check_store(*log, mode, options);
  return log;
}

namespace {

// Whether the database holds a store (a meta table), and how many tables in all.
std::pair<bool, std::int64_t> tables(const PostgresLog& log) {
  Result r = log.run("SELECT count(*) FILTER (WHERE table_name = 'meta'), count(*) FROM information_schema.tables "
                     "WHERE table_schema = current_schema()",
                     nullptr, "reading the schema");
  const ResultRow row(r.r, 0);
  return {row.integer(0) > 0, row.integer(1)};
}

std::optional<std::string> meta(const PostgresLog& log, const char* key) {
  TextParams p;
  p.text(1, key);
  Result r = log.run("SELECT value FROM meta WHERE key = $1", &p, "reading the meta table");
  if (r.rows() == 0) return std::nullopt;
  return std::string(r.value(0, 0));
}

void create_store(PostgresLog& log) {
  for (const std::string& step : log_sql::schema_steps(Dialect::PostgreSQL, 0, ExperienceLog::kSchemaVersion,
                                                       new_record_uid())) {
    log.script(step, "creating the store");
  }
  TextParams p;
  p.text(1, std::to_string(ExperienceLog::kSchemaVersion));
  p.text(2, utc_now_iso8601());
  p.text(3, kApplication);
  log.run("INSERT INTO meta (key, value) VALUES ('schema_version', $1), ('created', $2), ('application', $3)", &p,
          "creating the store", PGRES_COMMAND_OK);
}

void check_store(PostgresLog& log, ExperienceLog::Mode mode, const LogOpenOptions& o) {
  using Mode = ExperienceLog::Mode;
  const bool may_create = mode == Mode::Create || mode == Mode::OpenOrCreate;
  auto [has_meta, n_tables] = tables(log);
  if (!has_meta) {
    if (n_tables > 0) {
      throw InputError(log.location, "",
                       "the database holds " + std::to_string(n_tables) +
                           " tables but no binpick store (no meta table); it was left untouched: give binpick a "
                           "database of its own");
    }
    if (!may_create) {
      throw InputError(log.location, "", "the database holds no binpick store yet (no attempts); a writing command "
                                         "creates it (e.g. binpick log import CSV --log URL)");
    }
    // Cells starting together race to create the store: one does, under the lock; the
    // others find it made.
    bool created = false;
    log.in_transaction("creating the store", false, [&] {
      log.run("SELECT pg_advisory_xact_lock(" + std::to_string(kSchemaLock) + ")", nullptr, "creating the store");
      if (tables(log).first) return;
      create_store(log);
      created = true;
    });
    if (created) {
      log.schema_version = ExperienceLog::kSchemaVersion;
      return;
    }
  } else if (mode == Mode::Create) {
    throw InputError(log.location, "", "the database holds a binpick store already; refusing to write a new log "
                                       "into it (give a database of its own)");
  }
  const auto app = meta(log, "application");
  if (!app || *app != kApplication) {
    throw InputError(log.location, "meta.application",
                     app ? "'" + *app + "', not a binpick store; it was left untouched"
                         : "missing: a meta table, but not a binpick store; it was left untouched");
  }
  const auto version = meta(log, "schema_version");
  if (!version) throw InputError(log.location, "meta.schema_version", "missing: the store is damaged");
  log.schema_version = log_sql::parse_schema_version(*version, log.location);
  if (log.read_only || log.schema_version == ExperienceLog::kSchemaVersion) return;
  if (!o.migrate) {
    throw InputError(log.location, "meta.schema_version",
                     "the store has schema version " + std::to_string(log.schema_version) + ", older than this "
                     "binpick's " + std::to_string(ExperienceLog::kSchemaVersion) + "; migrate it once with --migrate "
                     "(LogOpenOptions::migrate) when every cell that writes to it runs this binpick or newer");
  }
  log.in_transaction("migrating the store", false, [&] {
    log.run("SELECT pg_advisory_xact_lock(" + std::to_string(kSchemaLock) + ")", nullptr, "migrating the store");
    const int now = log_sql::parse_schema_version(meta(log, "schema_version").value_or("0"), log.location);
    for (const std::string& step : log_sql::schema_steps(Dialect::PostgreSQL, now, ExperienceLog::kSchemaVersion,
                                                         new_record_uid())) {
      log.script(step, "migrating the store to version " + std::to_string(ExperienceLog::kSchemaVersion));
    }
    TextParams p;
    p.text(1, std::to_string(ExperienceLog::kSchemaVersion));
    log.run("UPDATE meta SET value = $1 WHERE key = 'schema_version'", &p, "migrating the store", PGRES_COMMAND_OK);
  });
  log.schema_version = ExperienceLog::kSchemaVersion;
}

}  // namespace
}  // namespace binpick
