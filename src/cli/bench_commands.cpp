// CLI command of the benchmark layer:
//   binpick bench --cell CELL --scans DIR [--mapping FILE] [--planners RRTConnect,PRM,...]
//                 [--runs R] [--budget-ms B] [--grasp-budget-ms G] [--seed S] [--threads T] [--filter-only]
//                 [--no-direct] [--json] [--ompl-log FILE] [--report bench.html] [--quiet]
// Plans every scan of a dataset (binpick scan directories or BOP) with each planner and
// prints the summary; exit 0 when the run completed (whatever the success rate), 2 for
// bad input (including a dataset with nothing usable).
#include <unistd.h>

#include <cstdio>
#include <ostream>

#include "binpick/bench/bench.h"
#include "binpick/bench/bop_dataset.h"
#include "binpick/core/error.h"
#include "cli/cli.h"
#include "core/atomic_file.h"

namespace binpick::cli {
namespace {

struct BenchArgs {
  RobotFlags robot;
  std::string cell, scans, mapping, objects, planners = MotionOptions{}.planner, ompl_log, report, json_out,
      object_order = "expected_success", map, map_frame = "base";
  int runs = 1, threads = 1;
  double budget_ms = 1000, grasp_budget_ms = 250;
  std::uint64_t seed = 1;
  bool filter_only = false, no_direct = false, json = false, quiet = false;
};

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (!item.empty()) out.push_back(item);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

// Each BOP model's extents must match the binpick object it maps to: a wrong id or a
// model in other units would otherwise give poses that look fine and plans that are not.
void check_models(const ScanSet& set, const std::vector<ObjectModel>& objects, std::vector<std::string>* warnings) {
  const BopMapping* m = set.mapping();
  if (!m) return;
  std::string info = m->models_info;
  if (info.empty()) {
    for (const std::string& c : {set.dir() + "/../models/models_info.json", set.dir() + "/../../models/models_info.json"}) {
      if (access(c.c_str(), R_OK) == 0) {
        info = c;
        break;
      }
    }
  }
  if (info.empty()) {
    warnings->push_back("no models_info.json found: the object sizes of the mapping were not checked");
    return;
  }
  const auto sizes = load_bop_model_sizes(info);
  for (const auto& [id, name] : m->objects) {
    const auto s = sizes.find(id);
    if (s == sizes.end()) {
      throw InputError(m->source, "objects." + std::to_string(id), "object id " + std::to_string(id) + " is not in " + info);
    }
    const ObjectModel* o = nullptr;
    for (const ObjectModel& x : objects) {
      if (x.name == name) o = &x;
    }
    if (!o) continue;
    const Eigen::Vector3d ours = o->mesh_max() - o->mesh_min();
    const double tol = std::max(0.002, 0.05 * ours.maxCoeff());
    if ((ours - s->second).cwiseAbs().maxCoeff() > tol) {
      char buf[300];
      std::snprintf(buf, sizeof buf,
                    "BOP model %d is %.1f x %.1f x %.1f mm but %s's mesh is %.1f x %.1f x %.1f mm: wrong id, other "
                    "units or another model frame",
                    id, s->second.x() * 1000, s->second.y() * 1000, s->second.z() * 1000, name.c_str(), ours.x() * 1000,
                    ours.y() * 1000, ours.z() * 1000);
      throw InputError(m->source, "objects." + std::to_string(id), buf);
    }
  }
}

int run_bench_command(const BenchArgs& a, Context& ctx) {
  std::vector<std::string> warnings;
  const Cell cell = load_cell(a.cell, &warnings, a.robot.options());
  const ScanSet set = ScanSet::open(a.scans, cell, a.mapping);
  const auto dirs = object_search_dirs(a.cell, a.objects);
  std::vector<ObjectModel> objects;
  for (const std::string& name : set.object_names()) {
    objects.push_back(load_object_model(find_object_file(name, dirs, set.mapping() ? set.mapping_file() : a.scans), &warnings));
  }
  check_models(set, objects, &warnings);

  BenchOptions o;
  o.planners = split_list(a.planners);
  o.runs = a.runs;
  o.budget_ms = a.budget_ms;
  o.grasp_budget_ms = a.grasp_budget_ms;
  o.seed = a.seed;
  o.threads = a.threads;
  o.filter_only = a.filter_only;
  o.direct_first = !a.no_direct;
  o.planner.object_order = object_order_from_string(a.object_order);
  o.map = map_of(a.map, a.map_frame, cell, o.planner.map);
  o.validate();
  ProgressLine line(ctx.err, ::isatty(STDERR_FILENO) != 0, 20);
  if (!a.quiet) {
    o.progress = [&line](const BenchProgress& p) {
      line.show(p.done, p.total, p.elapsed_s, "plans  solved " + std::to_string(p.solved));
    };
  }
  const BenchResult r = run_bench(cell, objects, set, o);
  if (!a.quiet) line.finish();

  if (!a.ompl_log.empty()) write_ompl_log(r, a.ompl_log);
  if (!a.report.empty()) write_bench_report(r, a.report);
  if (!a.json_out.empty()) write_file_atomically(a.json_out, bench_json(r));
  // Nothing solved is a negative result (exit 1): a script must not take it for a run
  // that worked. A filter-only run plans nothing.
  int solved = 0;
  for (const PlannerSummary& s : r.summaries) solved += s.solved;
  const int code = r.options.filter_only || solved > 0 ? kOk : kNegative;
  if (a.json) {
    ctx.out << bench_json(r);
    return code;
  }
  for (const auto& w : warnings) ctx.out << "warning: " << w << "\n";
  char buf[400];
  std::snprintf(buf, sizeof buf, "%s: %zu scans (%s), %zu skipped, %d run(s) each, budget %.0f ms, seed %llu, %.1f s\n",
                r.dataset.c_str(), r.scans.size(), to_string(r.format), r.skipped.size(), r.options.runs,
                r.options.budget_ms, static_cast<unsigned long long>(r.options.seed), r.wall_s);
  ctx.out << buf;
  for (const SkippedScan& s : r.skipped) ctx.out << "  skipped " << s.name << ": " << s.reason << "\n";
  std::snprintf(buf, sizeof buf, "%-14s %6s %6s %7s %17s %9s %9s %9s %9s %9s %8s\n", "planner", "plans", "solved",
                "rate", "95% CI (Wilson)", "map p50", "filt p50", "plan p50", "total p50", "total p95", "path p50");
  ctx.out << buf;
  for (const PlannerSummary& s : r.summaries) {
    auto p50 = [&](const char* stage) {
      const auto it = s.stages.find(stage);
      return it == s.stages.end() ? 0.0 : it->second.p50;
    };
    std::snprintf(buf, sizeof buf, "%-14s %6d %6d %7.3f    [%.3f; %.3f] %9.2f %9.2f %9.2f %9.2f %9.2f %8.2f\n",
                  s.planner.c_str(), s.runs, s.solved, s.success.p_hat, s.success.ci95_wilson.lo,
                  s.success.ci95_wilson.hi, p50("map"), p50("filter"), p50("plan"), p50("total"),
                  s.stages.at("total").p95, s.path_length_rad.count ? s.path_length_rad.p50 : 0.0);
    ctx.out << buf;
  }
  ctx.out << "times in ms, path length in rad (solved plans)\n";
  for (const PlannerSummary& s : r.summaries) {
    if (r.options.filter_only) break;
    std::snprintf(buf, sizeof buf, "  %s: cycle %.2f s, planned picks per hour %.0f [%.0f; %.0f] (each solved plan a pick)\n",
                  s.planner.c_str(), s.cycle_s, s.picks_per_hour.value, s.picks_per_hour.ci95.lo,
                  s.picks_per_hour.ci95.hi);
    ctx.out << buf;
  }
  for (const PlannerSummary& s : r.summaries) {
    if (r.options.filter_only || s.solved == 0) continue;
    std::snprintf(buf, sizeof buf, "  %s: motion p50 %.2f s, p95 %.2f s; %d of %d planned motions direct, %d transfers in from above",
                  s.planner.c_str(), s.motion_time_s.p50, s.motion_time_s.p95, s.direct_transfers, s.transfers,
                  s.transfers_from_above);
    ctx.out << buf;
    if (r.has_place) {
      ctx.out << " (transfer, place and return), " << s.places_via << " place legs along the kept way, " << s.places_up
              << " straight up out of the bin, " << s.returns_kept << " returns on it";
    }
    if (s.roadmap_legs > 0) ctx.out << ", " << s.roadmap_legs << " legs through the cell's roadmap";
    ctx.out << "; " << s.segments_replanned << " refused stretches planned again\n";
  }
  for (const PlannerSummary& s : r.summaries) {
    std::string line = "  " + s.planner + ":";
    for (const auto& [status, n] : s.statuses) line += " " + status + " " + std::to_string(n);
    ctx.out << line << "\n";
  }
  if (!a.ompl_log.empty()) ctx.out << "OMPL benchmark log written to " << a.ompl_log << "\n";
  if (!a.report.empty()) ctx.out << "report written to " << a.report << "\n";
  if (code != kOk) ctx.out << "result: no plan was solved\n";
  return code;
}

}  // namespace

void add_bench_commands(CLI::App& app, Context& ctx, Runner& runner) {
  auto a = std::make_shared<BenchArgs>();
  CLI::App* c = app.add_subcommand("bench", "Benchmark the planner on a dataset of recorded scans (binpick or BOP format)");
  c->add_option("--cell", a->cell, "Cell file")->required();
  add_robot_flags(c, &a->robot);
  c->add_option("--scans", a->scans, "Dataset: scan directories, dataset.yaml, or a BOP split/scene directory")->required();
  c->add_option("--mapping", a->mapping, "BOP mapping file (default: binpick_mapping.yaml in or above --scans)");
  c->add_option("--map", a->map,
                "An octomap of the scene (.bt) to plan every scan in, instead of the map built from each scan's cloud");
  c->add_option("--map-frame", a->map_frame, "Frame of the --map's voxels: base (the robot's) or bin")
      ->check(CLI::IsMember({"base", "bin"}));
  c->add_option("--objects", a->objects, "Folder of object definitions (default: next to the cell's folder)");
  std::string names;
  for (const std::string& n : planner_names()) names += (names.empty() ? "" : ",") + n;
  c->add_option("--planners", a->planners, "Comma-separated OMPL planners (default " + MotionOptions{}.planner + "), of: " + names);
  c->add_option("--runs", a->runs, "Plans per scan and planner, each with its own seed")->check(CLI::Range(1, 100000));
  c->add_option("--budget-ms", a->budget_ms, "Planning budget per pick, milliseconds");
  c->add_option("--grasp-budget-ms", a->grasp_budget_ms, "Planning budget per grasp tried, milliseconds (default 250)");
  c->add_option("--seed", a->seed, "Seed of the run (each scan and run derives its own)");
  c->add_option("--threads", a->threads, "Threads over scans (0: all cores); results do not depend on it");
  c->add_flag("--filter-only", a->filter_only, "Map and grasp filter only, no motion planning (throughput)");
  c->add_flag("--no-direct", a->no_direct, "Plan every transfer and place leg with the planner (no straight joint-space line first, no kept way or way in from above joined, not the cell's roadmap)");
  c->add_option("--ompl-log", a->ompl_log, "Write OMPL's benchmark log (for ompl_benchmark_statistics.py, Planner Arena)");
  c->add_option("--report", a->report, "Write the HTML report");
  c->add_option("--json-out", a->json_out, "Write the JSON results (with every run) to a file");
  c->add_flag("--json", a->json, "Print JSON (with every run)");
  c->add_flag("--quiet", a->quiet, "No progress bar");
  c->add_option("--object-order", a->object_order, kObjectOrderHelp);
  c->callback([&runner, &ctx, a] { runner = [&ctx, a] { return run_bench_command(*a, ctx); }; });
}

}  // namespace binpick::cli
