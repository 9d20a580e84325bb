// Throughput of planning benchmarks on the shipped dataset (benchmarks/data/platform1,
// 160 x 120 simulated scans of platform 1):
//  - BM_LoadScan/{binpick,bop}: reading one scan (cloud file, or depth PNG + back-projection);
//  - BM_FilterOnly/{binpick,bop}: one scan read, mapped and filtered (the target is >= 50
//    scans/s on one core: items_per_second);
//  - BM_Plan: one scan read and planned (RRTConnect, budget 1 s), the planning cost per scan;
//  - BM_PickPerScan/loop/scan: one pick planned per scan, loop 0 = the object fallback
//    (default), 1 = one estimate only, the best-scored with a feasible grasp (score
//    order, max_candidates = 1: the single-estimate loop the fallback replaced, which
//    gave up sooner still), 2 = the fallback without the part's lift check;
//  - BM_ScanGuard/{map,check}: per scan, the bin map's build and the scan check that
//    guards planning against clouds in the wrong units or place (check_scan): the
//    check's cost as a ratio of the map it protects.
#include <benchmark/benchmark.h>

#include "binpick/bench/bench.h"
#include "binpick/planning/pick_planner.h"
#include "binpick/cell/cell.h"
#include "binpick/grasping/pick_scene.h"
#include "binpick/objects/object_model.h"

namespace {

using namespace binpick;

std::string source(const std::string& rel) { return std::string(BINPICK_SOURCE_DIR) + "/" + rel; }

const Cell& cell() {
  static const Cell c = load_cell(source("robots/platform1.cell.yaml"));
  return c;
}
const std::vector<ObjectModel>& objects() {
  static const std::vector<ObjectModel> o{load_object_model(source("objects/t_part/object.yaml"))};
  return o;
}
const ScanSet& scans(bool bop) {
  static const ScanSet own = ScanSet::open(source("benchmarks/data/platform1/binpick"), cell());
  static const ScanSet b = ScanSet::open(source("benchmarks/data/platform1/test"), cell());
  return bop ? b : own;
}

void BM_LoadScan(benchmark::State& state) {
  const ScanSet& set = scans(state.range(0) != 0);
  size_t i = 0;
  for (auto _ : state) {
    Scan s = set.load(i++ % set.size());
    benchmark::DoNotOptimize(s.cloud.points.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_LoadScan)->ArgName("bop")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// One scan per iteration through run_bench on a one-scan view would re-open the set;
// instead the whole set is run and time is divided by its size.
void run_set(benchmark::State& state, bool bop, bool filter_only) {
  const ScanSet& set = scans(bop);
  BenchOptions o;
  o.filter_only = filter_only;
  int solved = 0, plans = 0;
  for (auto _ : state) {
    const BenchResult r = run_bench(cell(), objects(), set, o);
    solved += r.summaries[0].solved;
    plans += r.summaries[0].runs;
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(set.size()));
  state.counters["scans"] = static_cast<double>(set.size());
  state.counters["solved_fraction"] = plans > 0 ? static_cast<double>(solved) / plans : 0.0;
}

void BM_FilterOnly(benchmark::State& state) { run_set(state, state.range(0) != 0, true); }
BENCHMARK(BM_FilterOnly)->ArgName("bop")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_Plan(benchmark::State& state) { run_set(state, false, false); }
BENCHMARK(BM_Plan)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

// One pick per recorded scan, per loop: the object fallback (every estimate in the
// expected-success order), one estimate only (score order, one candidate), and the
// fallback without the part's lift check.
// Per scan (second argument): time per plan and whether it was solved.
enum class Loop { kFallback, kSingleEstimate, kFallbackNoCarry };
void BM_PickPerScan(benchmark::State& state) {
  const Loop loop = static_cast<Loop>(state.range(0));
  const ScanSet& set = scans(false);
  PickPlannerOptions po;
  if (loop == Loop::kSingleEstimate) po.object_order = ObjectOrder::kScore;
  if (loop == Loop::kFallbackNoCarry) po.carried_part_margin_m = -1;
  const PickPlanner planner(cell(), objects(), po);
  const Scan scan = set.load(static_cast<size_t>(state.range(1)) % set.size());
  PlanOptions options;
  if (loop == Loop::kSingleEstimate) options.max_candidates = 1;
  int solved = 0, plans = 0;
  for (auto _ : state) {
    const PickPlan p = planner.plan(scan, scan.estimates, options);
    solved += p.status == PlanStatus::kSolved ? 1 : 0;
    ++plans;
    benchmark::DoNotOptimize(p.trajectory.waypoints.size());
  }
  state.counters["solved"] = plans > 0 ? static_cast<double>(solved) / plans : 0;
}
BENCHMARK(BM_PickPerScan)
    ->ArgNames({"loop", "scan"})
    ->ArgsProduct({{0, 1, 2}, {0, 1, 2, 3, 4, 5, 6, 7, 8, 9}})
    ->Iterations(10)
    ->Unit(benchmark::kMillisecond);

void BM_ScanGuard(benchmark::State& state) {
  const bool check = state.range(0) != 0;
  const ScanSet& set = scans(false);
  std::vector<Scan> all;
  for (size_t i = 0; i < set.size(); ++i) all.push_back(set.load(i));
  const Pose flange_from_sensor = cell().sensor.calibration.sensor_pose;
  std::vector<BinMap> maps;
  for (const Scan& s : all) maps.push_back(BinMap::build(s.cloud, s.base_from_sensor(flange_from_sensor), cell().bin));
  size_t i = 0, plannable = 0;
  for (auto _ : state) {
    const size_t k = i++ % all.size();
    const Pose base_from_sensor = all[k].base_from_sensor(flange_from_sensor);
    if (check) {
      const ScanCheck c = check_scan(cell(), all[k].cloud, base_from_sensor, maps[k]);
      plannable += c.plannable() ? 1 : 0;
    } else {
      benchmark::DoNotOptimize(BinMap::build(all[k].cloud, base_from_sensor, cell().bin).occupied_voxel_count());
    }
  }
  state.SetItemsProcessed(state.iterations());
  if (check) state.counters["plannable"] = static_cast<double>(plannable) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_ScanGuard)->ArgName("check")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
