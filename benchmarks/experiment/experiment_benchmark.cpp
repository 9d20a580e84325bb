// One full simulated attempt of the paper's experiment on platform 1: pile step (remove
// and re-settle), scan render, pose estimation, map, grasp filter, planning, independent
// validation and the outcome on the true scene. Target: median <= 20 ms per pick on one
// core. Counters give each stage's median, so the figures say where the time goes.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>

#include "binpick/experiment/experiment.h"

namespace binpick {
namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void BM_ExperimentPick(benchmark::State& state) {
  const std::string src = BINPICK_SOURCE_DIR;
  const Cell cell = load_cell(src + "/robots/platform1.cell.yaml");
  const ObjectModel part = load_object_model(src + "/objects/t_part/object.yaml");
  ExperimentOptions o;
  o.baseline_attempts = 60;
  o.ab_attempts = 60;
  o.scanner.downsample = 2;  // as binpick experiment runs it
  ExperimentResult r;
  std::uint64_t seed = 1;
  // A digest of every attempt (grasp, outcome, reason) of every run: a speed-up must
  // leave it unchanged (same seeds, same results).
  std::uint64_t digest = 1469598103934665603ULL;
  auto mix = [&digest](std::uint64_t v) { digest = (digest ^ v) * 1099511628211ULL; };
  int successes = 0;
  for (auto _ : state) {
    o.seed = seed++;
    r = run_experiment(cell, part, o, nullptr);
    benchmark::DoNotOptimize(r.attempts.data());
    for (const ExperimentAttempt& a : r.attempts) {
      for (char c : a.grasp_id) mix(static_cast<unsigned char>(c));
      mix(a.success ? 1 : 2);
      mix(static_cast<std::uint64_t>(a.reason) + 3);
      successes += a.success ? 1 : 0;
    }
  }
  std::fprintf(stderr, "BM_ExperimentPick: %d successes, results digest %016llx\n", successes,
               static_cast<unsigned long long>(digest));
  const StageTimes& t = r.timings;
  state.counters["pick_ms_median"] = median(t.total_ms);
  state.counters["scan_ms"] = median(t.scan_ms);
  state.counters["map_ms"] = median(t.map_ms);
  state.counters["filter_ms"] = median(t.filter_ms);
  state.counters["plan_ms"] = median(t.plan_ms);
  state.counters["validate_ms"] = median(t.validate_ms);
  state.counters["outcome_ms"] = median(t.outcome_ms);
  state.counters["pile_ms"] = median(t.pile_ms);
  state.counters["picks"] = static_cast<double>(t.total_ms.size());
  state.counters["attempts"] = static_cast<double>(r.attempts.size());
}
BENCHMARK(BM_ExperimentPick)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace
}  // namespace binpick

BENCHMARK_MAIN();
