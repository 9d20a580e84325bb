// The learning layer's command-line programs, as library functions so that they can be
// tested in-process: binpick learn, compare, sample-size, log export|import|info.
// Each returns an exit code (0 ok) and throws InputError for bad input.
//
// Which attempts `learn` uses: those whose object is the grasp database's object, or
// empty (a CSV without an object column), of every priority set unless
// `priority_set` names one. A grasp id among them that is not in the database is an
// error. Logs are opened read-only; nothing read is ever changed.
#pragma once

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace binpick {
struct ProportionSummary;
struct ZTest;
}  // namespace binpick

namespace binpick::learning_cli {

// The comparison of two priority sets in the layout of the paper's Table I (Total,
// Success, Failure, P-hat, normal 95% interval), then the Wilson intervals and Eq. (4).
void print_table_i(std::ostream& out, const ProportionSummary& a, const ProportionSummary& b, const ZTest& t);

struct LearnOptions {
  std::string log;     // experience log or CSV (told apart by the SQLite file header)
  std::string grasps;  // grasp database
  double n_crit = 0;
  std::string out;     // updated database to write; empty: none
  int levels = 0;      // 0: full ranking
  std::optional<std::string> priority_set;  // only attempts with this set
  std::string new_priority_set;             // name of the updated set; empty: derived
  std::string fallback = "level";           // Eq. (3) fallback: pooled, level or prior
  bool per_class = false;                   // also learn per pose class (class_success_estimates)
  // A fleet's store: learn per cell (these cells, or every cell of the log with
  // `pooled` or --publish), or pooled over them; always with the test of whether the
  // cells agree. `publish` puts the learned sets in the store for the cells to run.
  std::vector<std::string> cells;
  bool pooled = false;
  bool publish = false;
  bool migrate = false;  // with publish: migrate a server's older store first
  bool json = false;
};
int run_learn(const LearnOptions& options, std::ostream& out, std::ostream& err);

struct CompareOptions {
  std::string log;
  std::vector<std::string> counts;  // two "TRIALS:SUCCESSES"
  std::string a = "baseline";
  std::string b;                    // empty: the log's only other priority set / "updated"
  std::optional<std::string> object;
  int lags = 10;                    // autocorrelation lags (log only)
  bool json = false;
};
int run_compare(const CompareOptions& options, std::ostream& out, std::ostream& err);

struct SampleSizeOptions {
  double p_a = 0, p_b = 0, alpha = 0.05, power = 0.8;
  bool json = false;
};
int run_sample_size(const SampleSizeOptions& options, std::ostream& out, std::ostream& err);

struct LogExportOptions {
  std::string log;
  std::string out;  // empty: standard output
  std::optional<std::string> priority_set, object;
};
int run_log_export(const LogExportOptions& options, std::ostream& out, std::ostream& err);

struct LogImportOptions {
  std::string csv;
  std::string log;     // created when it does not exist
  std::string grasps;  // optional: unknown grasp ids are errors
  bool migrate = false;  // migrate a server's store of an older schema
};
int run_log_import(const LogImportOptions& options, std::ostream& out, std::ostream& err);

struct LogInfoOptions {
  std::string log;
  bool json = false;
};
int run_log_info(const LogInfoOptions& options, std::ostream& out, std::ostream& err);

// Per cell of a log (a fleet's store): attempts and their success with a Wilson 95%
// interval, picks and their success, picks per hour, and the priority set in force per
// object.
struct FleetStatusOptions {
  std::string log;
  bool json = false;
};
int run_fleet_status(const FleetStatusOptions& options, std::ostream& out, std::ostream& err);

// Migrates a log to this binpick's schema version (a server's store is migrated only
// this way or with --migrate on a writing command).
struct LogMigrateOptions {
  std::string log;
};
int run_log_migrate(const LogMigrateOptions& options, std::ostream& out, std::ostream& err);

}  // namespace binpick::learning_cli
