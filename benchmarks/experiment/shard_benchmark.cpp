// A sharded experiment on platform 1: N shards of one worker each, run at once (each
// with its own connection, as N processes or machines would) into one SQLite store,
// then the merge of the run from the store. The counters give what a run of 10^6
// attempts costs: the measured seconds per attempt of one shard, the merge's per
// attempt, and from them the projected wall time of 10^6 attempts on N shards (one core
// each): per-attempt cost x 10^6 / N + merge.
#include <benchmark/benchmark.h>

#include <stdlib.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "binpick/experiment/experiment.h"

namespace binpick {
namespace {

using Clock = std::chrono::steady_clock;

void BM_ShardedExperiment(benchmark::State& state) {
  const std::string src = BINPICK_SOURCE_DIR;
  const Cell cell = load_cell(src + "/robots/platform1.cell.yaml");
  const ObjectModel part = load_object_model(src + "/objects/t_part/object.yaml");
  const int shards = static_cast<int>(state.range(0));
  ExperimentOptions o;
  o.baseline_attempts = 200;
  o.ab_attempts = 200;
  o.scanner.downsample = 2;  // as binpick experiment runs it
  o.threads = 1;
  o.shards = shards;
  o.run = "bench";
  std::string dir = (std::filesystem::temp_directory_path() / "binpick_shard_bench_XXXXXX").string();
  if (::mkdtemp(dir.data()) == nullptr) {
    state.SkipWithError("no temp folder");
    return;
  }
  double run_s = 0, merge_s = 0;
  int runs = 0;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    const std::string store = dir + "/run" + std::to_string(runs) + ".bplog";
    { ExperienceLog::open(store, ExperienceLog::Mode::Create); }
    o.seed = seed++;
    const auto t0 = Clock::now();
    std::vector<std::thread> threads;
    for (int k = 0; k < shards; ++k) {
      threads.emplace_back([&, k] {
        ExperimentOptions mine = o;
        mine.shard = k;
        ExperienceLog log = ExperienceLog::open(store, ExperienceLog::Mode::OpenExisting);
        run_experiment(cell, part, mine, &log);
      });
    }
    for (auto& t : threads) t.join();
    const auto t1 = Clock::now();
    const ExperienceLog log = ExperienceLog::open(store, ExperienceLog::Mode::ReadOnly);
    const ExperimentResult r = merge_experiment(cell, part, o, log);
    benchmark::DoNotOptimize(r.attempts.data());
    run_s += std::chrono::duration<double>(t1 - t0).count();
    merge_s += std::chrono::duration<double>(Clock::now() - t1).count();
    ++runs;
  }
  std::filesystem::remove_all(dir);
  const double attempts = o.baseline_attempts + o.ab_attempts;
  const double shard_s_per_attempt = run_s / runs / (attempts / shards);  // one shard's cost of one of its attempts
  const double merge_s_per_attempt = merge_s / runs / attempts;
  state.counters["run_s"] = run_s / runs;
  state.counters["merge_ms"] = 1e3 * merge_s / runs;
  state.counters["shard_ms_per_attempt"] = 1e3 * shard_s_per_attempt;
  state.counters["merge_us_per_attempt"] = 1e6 * merge_s_per_attempt;
  for (int n : {1, 2, 100}) {
    state.counters["projected_1e6_s_" + std::to_string(n) + "_shards"] = shard_s_per_attempt * 1e6 / n + merge_s_per_attempt * 1e6;
  }
}
BENCHMARK(BM_ShardedExperiment)->Arg(1)->Arg(2)->ArgName("shards")->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3)->ReportAggregatesOnly(true)->UseRealTime();

}  // namespace
}  // namespace binpick

BENCHMARK_MAIN();
