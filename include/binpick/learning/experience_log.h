// The experience log: every grasp attempt of a cell, one row each, and every pick (one
// scan's pick cycle, PickRecord) with the attempts it made. It lives in an SQLite file
// (a cell's own log, the embedded default) or in a PostgreSQL database shared by a fleet
// of cells (a location "postgresql://user@host:port/db"); both hold the same schema,
// made and migrated by the same steps, and behave the same through this class.
// It is the sample {o(g_alpha, x_k)} from which Eq. (1) and Eq. (3) of Ellekilde et al.
// estimate the grasps' success probabilities, and the record of which priority set each
// attempt used, from which Section V-A's A/B statistics are computed.
//
// Guarantees (both back ends):
//  - record() returns only after the attempt is durable. An SQLite file is in WAL mode
//    with synchronous=FULL, so each commit fsyncs the write-ahead log before returning
//    (WAL with synchronous=NORMAL survives a killed process but may lose the last
//    commits on a power cut; a cell's log is worth one fsync per pick); a server
//    acknowledges a COMMIT after its own WAL flush. A process killed at any instant
//    loses at most the records in flight and never corrupts the log.
//  - Every record has a globally unique id made at the cell (AttemptRecord::uid). A
//    record whose uid is already stored is not stored again and keeps its id: a batch
//    retried after a lost connection, a timeout or a crash never counts twice.
//  - Readers (learning, statistics, export) open read-only and run while cells write.
//    Reading never changes the file or the database.
//  - A file that is not an SQLite database, or is one without binpick's application id
//    and meta table, or is damaged, is an InputError and is never written to, let alone
//    recreated; so is a database that holds tables but no binpick store. A log of a
//    newer schema version is an InputError too.
//  - The schema is versioned (meta.schema_version). Opening an older SQLite file
//    read-write migrates it in one transaction (the file is the cell's own). A server's
//    store is shared by cells that may run different binpick versions, so it is
//    migrated only when asked (LogOpenOptions::migrate, the CLI's --migrate); until
//    then a writer refuses it with a message that says so. Read-only opening reads an
//    older log as it is.
//  - One ExperienceLog object is one connection: use it from one thread at a time.
//    Several objects (threads or processes, or cells) may open the same log.
//
// Usage:
//   auto log = ExperienceLog::open("cell1.bplog", ExperienceLog::Mode::OpenOrCreate);
//   // or ExperienceLog::open("postgresql://binpick@db.plant:5432/fleet", ...)
//   AttemptRecord a; a.object = "t_part"; a.grasp_id = "g007"; a.success = true; ...
//   std::int64_t id = log.record(a);          // durable now
//   auto counts = log.outcome_counts({});     // per-grasp N_alpha and successes
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "binpick/core/error.h"
#include "binpick/learning/attempt.h"

namespace binpick {

// The log's server could not be reached, or the connection broke during a call: the
// records of that call may or may not be stored. Retrying them (same uids) is safe.
// The next call on the same ExperienceLog reconnects.
class LogUnavailable : public InputError {
 public:
  using InputError::InputError;
};

struct LogOpenOptions {
  // Migrate a server's store of an older schema version (see the guarantees above).
  bool migrate = false;
  // Seconds to wait for a server to answer a connection (libpq's connect_timeout),
  // unless the location sets connect_timeout itself.
  int connect_timeout_s = 5;
};

// Whether a --log location names a server ("postgresql://..." or "postgres://...")
// rather than a file.
bool is_server_location(std::string_view location);
// The location as it may be printed: a password in a URL is replaced by "***".
std::string printable_location(std::string_view location);

// Which attempts a query returns; empty optionals match everything.
struct AttemptFilter {
  std::optional<std::string> object;
  std::optional<std::string> priority_set;
  std::optional<std::string> cell;
  // The run, or every run under it: "R" matches the records of run "R" and of "R/...".
  // Stores older than schema 5 hold no runs (a run filter on them is an InputError).
  std::optional<std::string> run;
  std::int64_t min_id = 0;  // attempts with id >= min_id
};

// The columns learning and statistics need, without decoding a whole record.
struct OutcomeRow {
  std::int64_t id = 0;
  std::string_view object, grasp_id, priority_set;
  bool success = false;
  double planning_time_ms = 0;
  double motion_time_s = 0;
};

// What a cell's production figures come from: picks, their successes and their time.
struct PickTotals {
  std::int64_t picks = 0;        // every pick record
  std::int64_t with_part = 0;    // picks with a part to pick (had_a_part)
  std::int64_t picked = 0;       // successful picks
  double cycle_s = 0;            // the sum of the cycle times
  // picked / with_part, and picks per hour: 3600 picked / cycle_s (0 when undefined).
  double success_rate() const { return with_part > 0 ? static_cast<double>(picked) / with_part : 0; }
  double picks_per_hour() const { return cycle_s > 0 ? 3600.0 * static_cast<double>(picked) / cycle_s : 0; }
};

// A priority set published in the store for the cells to run: the grasp database (as
// save_grasp_database writes it) with where it came from.
struct PublishedPrioritySet {
  std::int64_t id = 0;      // assigned by the store; later publications have larger ids
  std::string cell;         // the cell it is for; empty: every cell (a pooled set)
  std::string object;       // the part type
  std::string name;         // the priority set's name, e.g. "updated-2"
  std::string published;    // ISO 8601 UTC; filled by the store when empty
  std::string provenance;   // JSON: method, N_crit, attempts, cells, pooled, source, ...
  std::string grasps;       // the grasp database, YAML
};

struct GraspOutcomeCount {
  std::string grasp_id;
  std::int64_t trials = 0;     // N_alpha
  std::int64_t successes = 0;  // sum of o(g_alpha, x_k)
};

class ExperienceLog {
 public:
  enum class Mode {
    Create,         // new file; an existing non-empty file is an error (never overwritten)
    OpenExisting,   // existing binpick log, read-write (migrates an older schema)
    OpenOrCreate,   // OpenExisting if the path holds a database, else Create
    ReadOnly,       // existing binpick log, never written
  };

  // The schema version this build writes, and the SQLite application id of a log
  // (PRAGMA application_id; "BPLG" in ASCII).
  static constexpr int kSchemaVersion = 5;
  static constexpr std::int32_t kApplicationId = 0x42504C47;

  // `location` is a file path or a server URL (is_server_location). Throws
  // InputError(location, "", problem) for a missing, foreign, corrupt or newer log, a
  // malformed URL or refused credentials; LogUnavailable when the server cannot be
  // reached. Mode::Create on a server needs a database without a binpick store.
  static ExperienceLog open(const std::string& location, Mode mode, const LogOpenOptions& options = {});

  ExperienceLog(ExperienceLog&&) noexcept;
  ExperienceLog& operator=(ExperienceLog&&) noexcept;
  ~ExperienceLog();

  // The location as printable_location() gives it.
  const std::string& path() const;
  // "sqlite" or "postgresql".
  const char* backend() const;
  bool read_only() const;
  int schema_version() const;  // of the file (before migration when read-only)

  // Appends one attempt in its own transaction; returns its id once it is durable.
  // Fills `time` and `uid` when empty; an attempt whose uid is stored already is not
  // stored again (its id is returned). Throws InputError when the log is read-only or
  // the record is invalid (empty grasp_id, non-finite numbers).
  std::int64_t record(const AttemptRecord& attempt);
  // Appends all attempts in one transaction (all or none); returns their ids. On a
  // server the rows go in as multi-row INSERTs.
  std::vector<std::int64_t> record_batch(const std::vector<AttemptRecord>& attempts);

  // Appends one pick and its attempts in one transaction (all or none); each attempt
  // row refers to the pick. Sets pick.attempts to attempts.size(); fills empty times
  // and uids. A pick whose uid is stored already is not stored again: its id and its
  // attempts' ids are returned as stored. Returns the pick's id; the attempts' ids in
  // *attempt_ids when given. Throws InputError when read-only or a record is invalid
  // (empty status, non-finite or negative times, a success that was not executed or
  // has a reason).
  std::int64_t record_pick(const PickRecord& pick, const std::vector<AttemptRecord>& attempts,
                           std::vector<std::int64_t>* attempt_ids = nullptr);
  // Pick records in id order (filter: cell, object, priority_set, min_id). A file of
  // schema 2 or older has none.
  std::vector<PickRecord> picks(const AttemptFilter& filter = {}) const;
  // Streams them without holding them all.
  void for_each_pick(const AttemptFilter& filter, const std::function<void(const PickRecord&)>& fn) const;
  PickTotals pick_totals(const AttemptFilter& filter = {}) const;

  std::int64_t count(const AttemptFilter& filter = {}) const;
  // Full records in id order.
  std::vector<AttemptRecord> attempts(const AttemptFilter& filter = {}) const;
  std::optional<AttemptRecord> attempt(std::int64_t id) const;
  // Streams full records in id order without holding them all (for export).
  void for_each_attempt(const AttemptFilter& filter, const std::function<void(const AttemptRecord&)>& fn) const;
  // Streams the learning columns in id order; the views are valid during the call only.
  void for_each_outcome(const AttemptFilter& filter, const std::function<void(const OutcomeRow&)>& fn) const;
  // Per grasp id: trials and successes (Eq. 1's N_alpha and numerator), sorted by id.
  std::vector<GraspOutcomeCount> outcome_counts(const AttemptFilter& filter = {}) const;
  // Distinct priority sets, objects and cells of the attempts, sorted.
  std::vector<std::string> priority_sets() const;
  std::vector<std::string> objects() const;
  std::vector<std::string> cells() const;

  // Publishes a priority set for a cell (or, with an empty cell, for every cell); the
  // newest publication for a cell and object, its own or the fleet's, is the one in
  // force. Returns its id. Throws InputError when read-only or the set is incomplete
  // (no object, name or grasps).
  std::int64_t publish_priority_set(const PublishedPrioritySet& set);
  // The set in force for `cell` and `object`: the newest published for that cell or for
  // every cell; nullopt when none is.
  std::optional<PublishedPrioritySet> priority_set_in_force(const std::string& cell, const std::string& object) const;
  // Every publication, oldest first.
  std::vector<PublishedPrioritySet> published_priority_sets() const;

  // "ok", or a description of the damage: SQLite's PRAGMA integrity_check, and on both
  // back ends the store's own invariants (unique record ids, each pick's attempt count
  // matching the attempts that refer to it).
  std::string integrity_check() const;

  // The back end's connection; defined in src/learning only.
  struct Impl;

 private:
  explicit ExperienceLog(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// True when the file starts with the SQLite header ("SQLite format 3\0"); used to tell
// an experience log from a CSV file. Throws InputError for a path that is not a
// readable regular file.
bool looks_like_sqlite_file(const std::string& path);

}  // namespace binpick
