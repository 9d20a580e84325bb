// What the experience log's two back ends (sqlite_log.cpp, postgres_log.cpp) share: the
// interface ExperienceLog talks to, the schema and its migrations written once for both
// SQL dialects, the WHERE clause of a filter, and the encoding of records into
// statement parameters and out of result rows.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "binpick/learning/experience_log.h"

namespace binpick {

// The connection of one ExperienceLog. The facade (experience_log.cpp) checks modes and
// records and fills uids and times; a back end stores and reads.
struct ExperienceLog::Impl {
  std::string location;  // printable
  bool read_only = false;
  int schema_version = 0;

  virtual ~Impl() = default;
  virtual const char* backend() const = 0;

  // In one transaction: the pick (when given) and the attempts, each attempt referring
  // to the pick. Every record has its uid; one already stored is skipped and its stored
  // id returned (a stored pick: nothing is inserted, and *attempt_ids are its stored
  // attempts). Returns the attempts' ids in order; the pick's in *pick_id.
  virtual std::vector<std::int64_t> insert(const PickRecord* pick, const std::vector<AttemptRecord>& attempts,
                                           std::int64_t* pick_id) = 0;

  virtual void for_each_pick(const AttemptFilter& f, const std::function<void(const PickRecord&)>& fn) const = 0;
  virtual PickTotals pick_totals(const AttemptFilter& f) const = 0;
  virtual std::int64_t count(const AttemptFilter& f) const = 0;
  virtual void for_each_attempt(const AttemptFilter& f, const std::function<void(const AttemptRecord&)>& fn) const = 0;
  virtual std::optional<AttemptRecord> attempt(std::int64_t id) const = 0;
  virtual void for_each_outcome(const AttemptFilter& f, const std::function<void(const OutcomeRow&)>& fn) const = 0;
  virtual std::vector<GraspOutcomeCount> outcome_counts(const AttemptFilter& f) const = 0;
  // Distinct values of an attempts column, in byte order.
  virtual std::vector<std::string> distinct(const char* column) const = 0;
  // The priority sets published (schema 4): one appended, or those of `object` for
  // `cell` or every cell (newest first, at most `limit`; all when object is empty,
  // oldest first).
  virtual std::int64_t publish(const PublishedPrioritySet& set) = 0;
  virtual std::vector<PublishedPrioritySet> published(const std::string& cell, const std::string& object,
                                                      int limit) const = 0;
  virtual std::string integrity_check() const = 0;
};

std::unique_ptr<ExperienceLog::Impl> open_sqlite_log(const std::string& path, ExperienceLog::Mode mode);
std::unique_ptr<ExperienceLog::Impl> open_postgres_log(const std::string& url, ExperienceLog::Mode mode,
                                                       const LogOpenOptions& options);

namespace log_sql {

enum class Dialect { SQLite, PostgreSQL };

// The statements that take a store from schema version `from` to `to` (from 0: create
// it; meta's schema_version row is the caller's). `store_uid` names the store in the
// uids that version 4 gives to the records written before uids existed.
std::vector<std::string> schema_steps(Dialect d, int from, int to, const std::string& store_uid);

// The SELECT lists of full records for a log of `schema_version` (uid is NULL before
// version 4, run '' before version 5, an attempt's pick_id NULL before version 3), in
// the order decode_attempt and decode_pick read them.
std::string attempt_columns(int schema_version);
std::string pick_columns(int schema_version);
// The INSERT column lists, in the order encode_attempt and encode_pick write them.
extern const char* const kAttemptInsertColumns;  // 18 columns, pick_id last
extern const char* const kPickInsertColumns;     // 19 columns
constexpr int kAttemptInsertCount = 18;
constexpr int kPickInsertCount = 19;

// One result row, as either back end gives it.
class Row {
 public:
  virtual ~Row() = default;
  virtual bool is_null(int col) const = 0;
  virtual std::string_view text(int col) const = 0;
  virtual double real(int col) const = 0;
  virtual std::int64_t integer(int col) const = 0;
};

// Statement parameters, numbered from 1.
class Params {
 public:
  virtual ~Params() = default;
  virtual void text(int i, const std::string& v) = 0;
  virtual void real(int i, double v) = 0;
  virtual void integer(int i, std::int64_t v) = 0;
  virtual void null(int i) = 0;
};

// The published priority sets: the SELECT list and the query of a set's newest for a
// cell in either dialect, and the decoding of their rows.
constexpr const char* kSetColumns = "id, cell, object, name, published, provenance, grasps";
std::string set_in_force_query(Dialect d);
PublishedPrioritySet decode_set(const Row& row);
// The INSERT of a set, in the dialect's placeholders (encode_set gives its parameters).
std::string set_insert(Dialect d);

AttemptRecord decode_attempt(const Row& row, const std::string& location);
PickRecord decode_pick(const Row& row, const std::string& location);
// Parameters first..first+17 (pick_id NULL when 0) and first..first+18.
void encode_attempt(const AttemptRecord& a, std::int64_t pick_id, Params& p, int first = 1);
void encode_pick(const PickRecord& p, int attempts, Params& out, int first = 1);
void encode_set(const PublishedPrioritySet& set, Params& out);

// " WHERE id >= $1 AND ..." for a filter, with its parameters (min_id first, then the
// texts). In SQLite, `use_index` false writes "+column", which keeps the planner off the
// (priority_set, grasp_id) index for the streaming queries (see sqlite_log.cpp).
struct Where {
  std::string sql;
  std::vector<std::string> texts;
  std::int64_t min_id = 0;
};
Where make_where(const AttemptFilter& f, Dialect d, bool use_index = false);

// The store's invariant that a pick's attempt count is the attempts that refer to it:
// the query counts the picks that break it.
extern const char* const kPickCountCheck;
extern const char* const kPickCountProblem;

// meta.schema_version's value; InputError naming the key when it is not a version or
// is newer than this build's.
int parse_schema_version(const std::string& text, const std::string& location);

// The checks every record passes before it is stored or queued (InputError naming the
// location and the record), and the records as stored: validated, with their uid and
// time filled (`now` when empty) and, for a pick, its attempt count.
void validate(const AttemptRecord& a, const std::string& location);
void validate(const PickRecord& p, const std::string& location);
std::vector<AttemptRecord> ready(const std::vector<AttemptRecord>& attempts, const std::string& location,
                                 const std::string& now);
PickRecord ready(const PickRecord& pick, size_t attempts, const std::string& location, const std::string& now);

// Sorts per-grasp counts by grasp id (byte order, whatever the server's collation).
void sort_counts(std::vector<GraspOutcomeCount>& counts);

}  // namespace log_sql
}  // namespace binpick
