// The stages of one simulated attempt on platform 1, each on its own, in CPU time: a
// fixed set of settled piles (one per seed), each scanned and estimated once, then per
// stage one call per iteration, cycling through the piles. Google Benchmark's CPU
// column is the mean over the piles; the counter cpu_median_ms is the median of the
// per-call CPU times (thread CPU clock), the figure issue 6's target is about. The pile
// step (remove and re-settle) changes the pile, so it is left to bench_experiment.
//   bench_experiment_stages --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <time.h>

#include <algorithm>
#include <memory>
#include <optional>
#include <random>

#include "binpick/experiment/experiment.h"
#include "binpick/experiment/outcome_model.h"
#include "binpick/planning/pick_planner.h"
#include "binpick/sim/pile_simulator.h"
#include "binpick/sim/pose_estimator_model.h"
#include "binpick/sim/simulated_scanner.h"

namespace binpick {
namespace {

double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct PickCase {
  std::unique_ptr<PileSimulator> pile;
  SimulatedScan scan;
  std::vector<int> part_of;  // part id per estimate
  std::optional<PickScene> scene;
  PickPlan plan;              // planned once, for the stages after planning
  int part = -1;
};

struct Stages {
  Cell cell;
  ObjectModel object;
  ExperimentOptions options;
  std::unique_ptr<PickPlanner> planner;
  std::unique_ptr<SimulatedScanner> scanner;
  std::unique_ptr<PoseEstimatorModel> estimator;
  std::unique_ptr<OutcomeModel> outcome;
  PlanOptions plan_options;
  std::vector<PickCase> cases;
};

const Stages& stages() {
  static const Stages* s = [] {
    auto* st = new Stages{load_cell(std::string(BINPICK_SOURCE_DIR) + "/robots/platform1.cell.yaml"),
                          load_object_model(std::string(BINPICK_SOURCE_DIR) + "/objects/t_part/object.yaml"),
                          {}, nullptr, nullptr, nullptr, nullptr, {}, {}};
    st->options.scanner.downsample = 2;  // as binpick experiment runs it
    PickPlannerOptions popts = st->options.planner;
    popts.policy = st->options.policy;
    st->planner = std::make_unique<PickPlanner>(st->cell, std::vector<ObjectModel>{st->object}, popts);
    st->scanner = std::make_unique<SimulatedScanner>(st->cell, st->options.scanner);
    st->estimator = std::make_unique<PoseEstimatorModel>(st->options.estimator);
    st->outcome = std::make_unique<OutcomeModel>(st->cell, st->planner->robot(), st->object, st->options.outcome);
    st->plan_options = st->options.plan;
    st->plan_options.start = st->cell.scan_poses.front().joints;
    for (std::uint64_t seed = 1; seed <= 12; ++seed) {
      PickCase c{std::make_unique<PileSimulator>(st->cell, std::vector<const ObjectModel*>{&st->object}, st->options.pile, seed),
                 {}, {}, std::nullopt, {}, -1};
      c.pile->fill();
      std::mt19937_64 rng(seed);
      c.scan = st->scanner->scan(*c.pile, rng);
      for (const EstimateRecord& e : st->estimator->estimate(c.pile->parts(), c.scan, rng)) c.part_of.push_back(e.part_id);
      c.scene = make_pick_scene(st->cell, c.scan.scan, popts.map);
      st->plan_options.motion.seed = seed;
      c.plan = st->planner->plan(*c.scene, c.scan.scan.estimates, st->plan_options);
      if (c.plan.estimate_index >= 0) c.part = c.part_of[static_cast<size_t>(c.plan.estimate_index)];
      st->cases.push_back(std::move(c));
    }
    return st;
  }();
  return *s;
}

// Runs `call(case)` once per iteration over the cases that `use` accepts.
template <class Use, class Call>
void run_stage(benchmark::State& state, const Use& use, const Call& call) {
  const Stages& s = stages();
  std::vector<const PickCase*> cases;
  for (const PickCase& c : s.cases) {
    if (use(c)) cases.push_back(&c);
  }
  if (cases.empty()) {
    state.SkipWithError("no case for this stage");
    return;
  }
  std::vector<double> cpu;
  size_t i = 0;
  for (auto _ : state) {
    const PickCase& c = *cases[i++ % cases.size()];
    const double t0 = thread_cpu_ms();
    call(s, c);
    cpu.push_back(thread_cpu_ms() - t0);
  }
  state.counters["cpu_median_ms"] = median(cpu);
  state.counters["cases"] = static_cast<double>(cases.size());
}

auto any_case = [](const PickCase&) { return true; };
auto with_object = [](const PickCase& c) { return c.plan.estimate_index >= 0; };
auto solved = [](const PickCase& c) { return c.plan.status == PlanStatus::kSolved; };

void BM_StageScan(benchmark::State& state) {
  run_stage(state, any_case, [](const Stages& s, const PickCase& c) {
    std::mt19937_64 rng(7);
    benchmark::DoNotOptimize(s.scanner->scan(*c.pile, rng));
  });
}
BENCHMARK(BM_StageScan)->Unit(benchmark::kMillisecond);

void BM_StageMap(benchmark::State& state) {
  run_stage(state, any_case, [](const Stages& s, const PickCase& c) {
    benchmark::DoNotOptimize(make_pick_scene(s.cell, c.scan.scan, s.options.planner.map));
  });
}
BENCHMARK(BM_StageMap)->Unit(benchmark::kMillisecond);

void BM_StageTargetClearing(benchmark::State& state) {
  run_stage(state, with_object, [](const Stages& s, const PickCase& c) {
    benchmark::DoNotOptimize(
        make_pick_world(c.scene->world, s.object, c.plan.base_from_object, s.options.planner.target_padding_m));
  });
}
BENCHMARK(BM_StageTargetClearing)->Unit(benchmark::kMillisecond);

void BM_StageFilter(benchmark::State& state) {
  run_stage(state, with_object, [](const Stages& s, const PickCase& c) {
    const CollisionWorld world =
        make_pick_world(c.scene->world, s.object, c.plan.base_from_object, s.options.planner.target_padding_m);
    RobotScratch scratch(s.planner->robot(), world);
    GraspFilterOptions fo = s.options.planner.filter;
    fo.reference = s.plan_options.start;
    benchmark::DoNotOptimize(GraspFilter(s.planner->robot(), fo).filter(s.object, c.plan.base_from_object, scratch));
  });
}
BENCHMARK(BM_StageFilter)->Unit(benchmark::kMillisecond);

// PickPlanner::plan on a built scene: target clearing, filter, planning, validation.
void BM_StagePlan(benchmark::State& state) {
  run_stage(state, with_object, [](const Stages& s, const PickCase& c) {
    PlanOptions o = s.plan_options;
    o.motion.seed = 1;
    benchmark::DoNotOptimize(s.planner->plan(*c.scene, c.scan.scan.estimates, o));
  });
}
BENCHMARK(BM_StagePlan)->Unit(benchmark::kMillisecond);

void BM_StageOutcome(benchmark::State& state) {
  run_stage(state, solved, [](const Stages& s, const PickCase& c) {
    std::mt19937_64 rng(3);
    const Grasp& grasp = s.object.grasps.grasps[static_cast<size_t>(c.plan.grasp_index)];
    benchmark::DoNotOptimize(s.outcome->decide(c.plan.trajectory, grasp, *c.pile, c.part, rng));
  });
}
BENCHMARK(BM_StageOutcome)->Unit(benchmark::kMillisecond);

// One attempt without the pile step: scan, estimate, map, plan, outcome.
void BM_Attempt(benchmark::State& state) {
  run_stage(state, any_case, [](const Stages& s, const PickCase& c) {
    std::mt19937_64 rng(11);
    SimulatedScan scan = s.scanner->scan(*c.pile, rng);
    const std::vector<EstimateRecord> found = s.estimator->estimate(c.pile->parts(), scan, rng);
    PlanOptions o = s.plan_options;
    o.motion.seed = 1;
    const PickPlan plan = s.planner->plan(scan.scan, scan.scan.estimates, o);
    if (plan.status == PlanStatus::kSolved) {
      const Grasp& grasp = s.object.grasps.grasps[static_cast<size_t>(plan.grasp_index)];
      benchmark::DoNotOptimize(
          s.outcome->decide(plan.trajectory, grasp, *c.pile, found[static_cast<size_t>(plan.estimate_index)].part_id, rng));
    }
  });
}
BENCHMARK(BM_Attempt)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace binpick

BENCHMARK_MAIN();
