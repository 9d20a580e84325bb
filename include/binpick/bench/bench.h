// Planning benchmarks on recorded scans: every scan of a ScanSet planned with each
// planner, `runs` times, through the same PickPlanner a cell embeds (map, filter, plan,
// independent validation), with per-stage timings, the reasons of failure, path length
// and estimated motion time; summaries per planner and per scan; the results as JSON,
// as OMPL's benchmark log (ompl_benchmark_statistics.py turns it into the database
// Planner Arena reads) and as a self-contained HTML report.
//
// Seeds: run r of scan i plans with seed_of(seed, i, r) for every planner, so planners
// are compared on the same scans and the same seeds; results are the same for any
// thread count (threads take scans, results are stored by index). Times are measured,
// so they differ from run to run; everything else does not, as long as no plan runs
// into its budget (a timeout, or path shortcutting cut short, depends on the clock).
//
// With filter_only, each scan is mapped and filtered (the grasps that can be done from
// above, reachable and free of collision for the estimated pose) but not planned: the
// throughput of the perception side.
//
//   ScanSet set = ScanSet::open("benchmarks/data/platform1", cell);
//   BenchOptions o;  o.planners = {"RRTConnect", "PRM"};  o.runs = 3;
//   BenchResult r = run_bench(cell, objects, set, o);
//   write_ompl_log(r, "bench.log");  write_bench_report(r, "bench.html");
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <map>
#include <string>
#include <vector>

#include "binpick/bench/scan_set.h"
#include "binpick/cell/cell.h"
#include "binpick/learning/statistics.h"
#include "binpick/objects/object_model.h"
#include "binpick/planning/pick_planner.h"
#include "binpick/scene/bin_map.h"

namespace binpick {

struct BenchProgress {
  int done = 0, total = 0;   // plans (scan x planner x run)
  int solved = 0;
  double elapsed_s = 0;
};

struct BenchOptions {
  std::vector<std::string> planners{MotionOptions{}.planner};  // planner_names()
  int runs = 1;
  double budget_ms = 1000;   // per pick, as PlanOptions::budget_ms
  double grasp_budget_ms = 250;  // per grasp, as PlanOptions::grasp_budget_ms (capped by budget_ms)
  std::uint64_t seed = 1;
  int threads = 1;
  bool filter_only = false;
  // false: every transfer and place leg goes through the planner (no straight line
  // first, no kept way joined), which is what compares planners.
  bool direct_first = true;
  PickPlannerOptions planner;
  // When set, every scan is planned in this map (an octomap of the scene, from
  // BinMap::from_octomap) instead of the map built from its cloud; the scans still give
  // the estimates and the flange pose.
  std::shared_ptr<const BinMap> map;
  std::function<void(const BenchProgress&)> progress;

  // Throws InputError("bench options", field, constraint).
  void validate() const;
};

std::uint64_t bench_seed(std::uint64_t seed, size_t scan, int run);

// One plan of one scan.
struct BenchRun {
  int scan = 0;      // index into BenchResult::scans
  int planner = 0;   // index into BenchResult::planners
  int run = 0;
  std::uint64_t seed = 0;
  std::string status;            // to_string(PlanStatus), or "filtered" / "no_feasible_grasp" / "no_object" when filter_only
  bool solved = false;
  std::string message;
  std::string object, grasp;
  int feasible_grasps = 0;
  int grasps_tried = 0;
  bool direct = false;
  bool transfer_from_above = false;  // ... else the transfer joined the way in from above (PickPlan::transfer_from_above)
  bool place_direct = false;     // a cell with a place position: the lift -> place motion is the straight line
  bool place_via = false;        // ... else it joined the cell's kept way (PickPlan::place_via)
  bool place_up = false;         // ... else it rose straight up out of the bin first (PickPlan::place_up)
  bool transfer_roadmap = false, place_roadmap = false;  // a leg through the cell's roadmap (PickPlan's)
  int segments_replanned = 0;    // stretches mended after the independent check (PickPlan::segments_replanned)
  bool return_kept = false;      // ... and the way back is the cell's kept path (PickPlan::return_kept)
  PickTimings timings;           // ms
  double path_length_rad = 0;    // solved only
  double motion_time_s = 0;      // solved only
  double pose_error_mm = -1;     // chosen estimate vs ground truth of the same object; -1: no ground truth
};

struct BenchScan {
  std::string name;
  int estimates = 0;
  bool ground_truth = false;
};

struct StageStats {
  int count = 0;
  double mean = 0, p50 = 0, p90 = 0, p95 = 0, p99 = 0, max = 0;
};
StageStats stage_stats(const std::vector<double>& values);

struct PlannerSummary {
  std::string planner;
  int runs = 0, solved = 0;
  ProportionSummary success;                 // with the Wilson interval
  std::map<std::string, int> statuses;       // status -> count (solved included)
  std::map<std::string, StageStats> stages;  // map, filter, plan, validate, total (ms)
  StageStats path_length_rad, motion_time_s; // solved runs
  int direct = 0;                            // solved by the straight joint-space line
  // Planned motions of the solved runs (the transfer, and with a place position the
  // place and return motions too) and how many of them are the straight line; the
  // transfers that joined the way in from above, the place legs that joined the cell's
  // kept way or rose straight up out of the bin, the returns on the kept way, and the
  // stretches mended after the independent check.
  int transfers = 0, direct_transfers = 0, transfers_from_above = 0, places_via = 0, places_up = 0, returns_kept = 0,
      segments_replanned = 0, roadmap_legs = 0;
  // What a cell planning these scans would reach, each solved plan counted as a pick
  // (no outcome is simulated here): the mean cycle time (the cell's `cycle` scan time,
  // the planning time, and for a solved plan its motion and the gripper and place
  // overhead) and planned picks per hour with a 95% interval; none when filter_only.
  double cycle_s = 0;
  RatioEstimate picks_per_hour;
};

struct BenchResult {
  std::string cell, dataset;
  CycleInfo cycle;                           // the cell's
  bool has_place = false;                    // the cell has a place position (Cell::place)
  ScanFormat format = ScanFormat::kBinpick;
  std::string mapping_file;
  BenchOptions options;                      // progress dropped
  std::vector<std::string> planners;
  std::vector<BenchScan> scans;              // the usable ones, in order
  std::vector<SkippedScan> skipped;          // at open and at load
  std::vector<BenchRun> runs;                // scan-major, then planner, then run
  std::vector<PlannerSummary> summaries;     // one per planner
  double wall_s = 0;
  std::string started;                       // "YYYY-MM-DD HH:MM:SS" UTC
  std::string host;
};

// Plans every scan. `objects` must hold every object the set names (else InputError
// naming the object); scans that fail to load are skipped and counted. Throws
// InputError when no scan could be loaded.
BenchResult run_bench(const Cell& cell, const std::vector<ObjectModel>& objects, const ScanSet& set,
                      const BenchOptions& options);

// JSON text: {cell, dataset, format, options, summary: {planner: {...}}, scans: [...],
// skipped: [...], runs: [...]}.
std::string bench_json(const BenchResult& result, bool include_runs = true);
// OMPL benchmark log text (format of ompl::tools::Benchmark::saveResultsToStream).
std::string ompl_log_text(const BenchResult& result);
void write_ompl_log(const BenchResult& result, const std::string& path);
// Self-contained HTML (inline CSS and SVG, no scripts, no network).
std::string render_bench_report(const BenchResult& result);
void write_bench_report(const BenchResult& result, const std::string& path);

}  // namespace binpick
