// CLI commands of the learning layer (logic in src/learning/learning_programs.cpp):
//   binpick learn --log LOG|CSV --grasps GRASPS --n-crit K [--out UPDATED] [--levels L]
//                 [--priority-set SET] [--name NEW_SET] [--fallback pooled|level|prior] [--per-class] [--json]
//   binpick compare --log LOG [--a SET] [--b SET] [--object OBJ] [--lags K] [--json]
//   binpick compare --counts TRIALS_A:SUCCESSES_A TRIALS_B:SUCCESSES_B [--a NAME] [--b NAME] [--json]
//   binpick sample-size --p-a P --p-b P [--alpha A] [--power B] [--json]
//   binpick log export --log LOG [--out CSV] [--priority-set SET] [--object OBJ]
//   binpick log import CSV --log LOG [--grasps GRASPS] [--migrate]
//   binpick log info --log LOG [--json]
//   binpick log migrate --log LOG
//   binpick fleet status --log LOG [--json]
// LOG is an SQLite file or a server URL postgresql://user@host:port/database.
#include <memory>
#include <ostream>

#include "cli/cli.h"
#include "learning/learning_programs.h"

namespace binpick::cli {
namespace {

std::optional<std::string> given(const std::string& s) {
  return s.empty() ? std::nullopt : std::optional<std::string>(s);
}

// The help text of every --log.
constexpr const char* kLogHelp = "Experience log: an SQLite file, or a server postgresql://user@host:port/database";

struct LearnArgs {
  learning_cli::LearnOptions options;
  std::string priority_set;
};

struct CompareArgs {
  learning_cli::CompareOptions options;
  std::string object;
};

struct ExportArgs {
  learning_cli::LogExportOptions options;
  std::string priority_set, object;
};

}  // namespace

void add_learning_commands(CLI::App& app, Context& ctx, Runner& runner) {
  // learn
  auto la = std::make_shared<LearnArgs>();
  CLI::App* learn = app.add_subcommand(
      "learn", "Re-rank a grasp database from an experience log or CSV by Eq. (3) of Ellekilde et al.");
  learn->add_option("--log", la->options.log,
                    "Experience log (an SQLite file or postgresql://user@host:port/database) or a CSV file with at "
                    "least grasp_id,outcome")
      ->required();
  learn->add_option("--grasps", la->options.grasps, "Grasp database (YAML)")->required();
  learn->add_option("--n-crit", la->options.n_crit, "N_crit of Eq. (3): attempts after which P-hat alone is trusted")
      ->required()
      ->check(kPositive);
  learn->add_option("--out", la->options.out, "Write the updated grasp database here");
  learn->add_option("--levels", la->options.levels,
                    "Priority levels of the updated database (0 = full ranking 1..n, the default; 3 as in the paper)")
      ->check(kNonNegative)
      ->capture_default_str();
  learn->add_option("--priority-set", la->priority_set, "Learn only from attempts with this priority set (default: all)");
  learn->add_option("--name", la->options.new_priority_set,
                    "Name of the updated priority set (default: baseline -> updated-1, updated-K -> updated-K+1)");
  learn->add_option("--fallback", la->options.fallback,
                    "What Eq. (3) shrinks rarely tried grasps towards: pooled (the mean over all attempts), level "
                    "(the batch success of the grasp's priority level) or prior (the stated prior_success, else level)")
      ->check(CLI::IsMember({"pooled", "level", "prior"}))
      ->capture_default_str();
  learn->add_flag("--per-class", la->options.per_class,
                  "Also learn per pose class (the side of the part that is up); the updated database ranks each "
                  "class's grasps by its own estimates");
  learn->add_option("--cells", la->options.cells,
                    "A fleet's store: learn per cell, for these cells (comma-separated; default with --pooled or "
                    "--publish: every cell of the log), with a test per grasp of whether the cells agree")
      ->delimiter(',');
  learn->add_flag("--pooled", la->options.pooled, "Learn one set pooled over the cells instead of one per cell");
  learn->add_flag("--publish", la->options.publish,
                  "Put the learned sets in the store for the cells to run (pooled over every cell: the fleet's set)");
  learn->add_flag("--migrate", la->options.migrate, "With --publish: migrate a server's store of an older schema first");
  learn->add_flag("--json", la->options.json, "Print JSON");
  learn->callback([&runner, &ctx, la] {
    runner = [&ctx, la] {
      la->options.priority_set = given(la->priority_set);
      return learning_cli::run_learn(la->options, ctx.out, ctx.err);
    };
  });

  // compare
  auto ca = std::make_shared<CompareArgs>();
  CLI::App* compare = app.add_subcommand(
      "compare", "Compare two priority sets as in Table I of Ellekilde et al. (z-test of Eq. 4, autocorrelation)");
  compare->add_option("--log", ca->options.log, std::string(kLogHelp) + ", with both priority sets");
  compare->add_option("--counts", ca->options.counts, "TRIALS_A:SUCCESSES_A TRIALS_B:SUCCESSES_B")->expected(2);
  compare->add_option("--a", ca->options.a, "Priority set A (the reference)")->capture_default_str();
  compare->add_option("--b", ca->options.b, "Priority set B (default: the log's only other set; 'updated' for --counts)");
  compare->add_option("--object", ca->object, "Only attempts on this object");
  compare->add_option("--lags", ca->options.lags, "Autocorrelation lags")->check(CLI::Range(1, 1000))->capture_default_str();
  compare->add_flag("--json", ca->options.json, "Print JSON");
  compare->callback([&runner, &ctx, ca] {
    runner = [&ctx, ca] {
      ca->options.object = given(ca->object);
      return learning_cli::run_compare(ca->options, ctx.out, ctx.err);
    };
  });

  // sample-size
  auto sa = std::make_shared<learning_cli::SampleSizeOptions>();
  CLI::App* ss = app.add_subcommand(
      "sample-size", "Attempts per priority set needed to detect an improvement p_a -> p_b with the test of Eq. (4)");
  ss->add_option("--p-a", sa->p_a, "Success probability of the reference set")->required();
  ss->add_option("--p-b", sa->p_b, "Success probability to detect")->required();
  ss->add_option("--alpha", sa->alpha, "One-sided significance level")->capture_default_str();
  ss->add_option("--power", sa->power, "Power")->capture_default_str();
  ss->add_flag("--json", sa->json, "Print JSON");
  ss->callback([&runner, &ctx, sa] { runner = [&ctx, sa] { return learning_cli::run_sample_size(*sa, ctx.out, ctx.err); }; });

  // log export | import | info
  CLI::App* log = app.add_subcommand("log", "Experience logs: export to CSV, import CSV, inspect, migrate");
  log->require_subcommand(1);
  auto ea = std::make_shared<ExportArgs>();
  CLI::App* exp = log->add_subcommand("export", "Write a log's attempts as CSV (columns: see README)");
  exp->add_option("--log", ea->options.log, kLogHelp)->required();
  exp->add_option("--out", ea->options.out, "CSV file (default: standard output)");
  exp->add_option("--priority-set", ea->priority_set, "Only this priority set");
  exp->add_option("--object", ea->object, "Only this object");
  exp->callback([&runner, &ctx, ea] {
    runner = [&ctx, ea] {
      ea->options.priority_set = given(ea->priority_set);
      ea->options.object = given(ea->object);
      return learning_cli::run_log_export(ea->options, ctx.out, ctx.err);
    };
  });
  auto ia = std::make_shared<learning_cli::LogImportOptions>();
  CLI::App* imp = log->add_subcommand("import", "Append a CSV's attempts to a log (created if missing), all or none");
  imp->add_option("csv", ia->csv, "CSV file with at least grasp_id,outcome")->required();
  imp->add_option("--log", ia->log, kLogHelp)->required();
  imp->add_option("--grasps", ia->grasps, "Grasp database: unknown grasp ids are errors");
  imp->add_flag("--migrate", ia->migrate, "Migrate a server's store of an older schema version first");
  imp->callback([&runner, &ctx, ia] { runner = [&ctx, ia] { return learning_cli::run_log_import(*ia, ctx.out, ctx.err); }; });
  auto info = std::make_shared<learning_cli::LogInfoOptions>();
  CLI::App* inf = log->add_subcommand("info", "Schema version, attempts per priority set, integrity check");
  inf->add_option("--log", info->log, kLogHelp)->required();
  inf->add_flag("--json", info->json, "Print JSON");
  inf->callback([&runner, &ctx, info] { runner = [&ctx, info] { return learning_cli::run_log_info(*info, ctx.out, ctx.err); }; });
  // fleet status
  CLI::App* fleet = app.add_subcommand("fleet", "A fleet of cells on one store");
  fleet->require_subcommand(1);
  auto fs = std::make_shared<learning_cli::FleetStatusOptions>();
  CLI::App* st = fleet->add_subcommand(
      "status", "Per cell: attempts, success with 95% intervals, picks per hour, the priority set in force");
  st->add_option("--log", fs->log, kLogHelp)->required();
  st->add_flag("--json", fs->json, "Print JSON");
  st->callback([&runner, &ctx, fs] { runner = [&ctx, fs] { return learning_cli::run_fleet_status(*fs, ctx.out, ctx.err); }; });

  auto mig = std::make_shared<learning_cli::LogMigrateOptions>();
  CLI::App* mg = log->add_subcommand(
      "migrate", "Migrate a log to this binpick's schema version (a server's store is shared: run it when every cell "
                 "writing to it runs this binpick or newer)");
  mg->add_option("--log", mig->log, kLogHelp)->required();
  mg->callback([&runner, &ctx, mig] { runner = [&ctx, mig] { return learning_cli::run_log_migrate(*mig, ctx.out, ctx.err); }; });
}

}  // namespace binpick::cli
