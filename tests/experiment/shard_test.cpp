// Sharded experiments: shards run at once into one store equal, once merged, one process
// running all their workers; a re-run shard stores nothing twice; an incomplete or
// mismatched run is refused with what is missing.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <thread>

#include "binpick/core/error.h"
#include "binpick/experiment/experiment.h"
#include "grasping/scene_util.h"
#include "support/scratch.h"
#include <nlohmann/json.hpp>

namespace binpick {
namespace {

using testing::source;

struct Folder {
  std::filesystem::path path;
  Folder() : path(testing::unique_scratch_dir("shard_")) {}
  ~Folder() { std::filesystem::remove_all(path); }
  std::string file(const char* name) const { return (path / name).string(); }
};

ExperimentOptions small_run(int threads) {
  ExperimentOptions o;
  o.seed = 5;
  o.baseline_attempts = 30;
  o.ab_attempts = 31;  // not a multiple of the workers: shares differ by one
  o.scanner.downsample = 4;
  o.planner.bodies.self_collision_samples = 200;
  o.threads = threads;
  o.run = "shard-test";
  // Only the deterministic state-check budgets decide: the wall-clock bounds, meant to
  // stop a runaway plan, could otherwise be reached on a loaded machine or under a
  // sanitizer and turn one run's attempt into a planning timeout.
  o.plan.budget_ms = o.plan.grasp_budget_ms = 1e7;
  return o;
}

// What does not depend on how the run was split: every attempt in order, step 3's set.
std::string attempts_text(const ExperimentResult& r) {
  std::string s;
  for (const ExperimentAttempt& a : r.attempts) {
    s += std::to_string(a.pick) + (a.phase == ExperimentPhase::kBaseline ? " s2 " : " s4 ") + a.priority_set + " " +
         a.grasp_id + (a.success ? " ok " : " fail ") + to_string(a.reason) + (a.executed ? " executed" : "") + "\n";
  }
  for (const Grasp& g : r.updated.grasps) s += g.id + ":" + std::to_string(g.priority) + " ";
  return s;
}

// Every shard of a run at once, each with its own connection to the store, as separate
// processes would.
void run_shards(const Cell& cell, const ObjectModel& part, ExperimentOptions o, int shards, const std::string& store) {
  o.shards = shards;
  std::vector<std::thread> threads;
  std::vector<std::string> errors(static_cast<size_t>(shards));
  for (int k = 0; k < shards; ++k) {
    threads.emplace_back([&, k] {
      try {
        ExperimentOptions mine = o;
        mine.shard = k;
        ExperienceLog log = ExperienceLog::open(store, ExperienceLog::Mode::OpenOrCreate);
        run_experiment(cell, part, mine, &log);
      } catch (const std::exception& e) {
        errors[static_cast<size_t>(k)] = e.what();
      }
    });
  }
  for (auto& t : threads) t.join();
  for (const std::string& e : errors) EXPECT_EQ(e, "");
}

TEST(ShardedExperiment, MergedShardsEqualOneProcessWithAllTheirWorkers) {
  const Cell cell = load_cell(source("robots/platform1.cell.yaml"));
  const ObjectModel part = load_object_model(source("objects/t_part/object.yaml"));
  Folder dir;
  // The reference: one process, 4 workers, its own log.
  ExperienceLog whole_log = ExperienceLog::open(dir.file("whole.bplog"), ExperienceLog::Mode::Create);
  const ExperimentResult whole = run_experiment(cell, part, small_run(4), &whole_log);

  // Two shards of two workers each, into one store; then the merge.
  const std::string store = dir.file("shards.bplog");
  { ExperienceLog::open(store, ExperienceLog::Mode::Create); }
  run_shards(cell, part, small_run(2), 2, store);
  ExperimentOptions merge = small_run(2);
  merge.shards = 2;
  const ExperienceLog log = ExperienceLog::open(store, ExperienceLog::Mode::ReadOnly);
  const ExperimentResult merged = merge_experiment(cell, part, merge, log);

  EXPECT_TRUE(merged.merged);
  EXPECT_EQ(merged.attempts.size(), 61u);
  EXPECT_EQ(merged.picks, whole.picks);
  EXPECT_EQ(attempts_text(merged), attempts_text(whole));
  // Eq. (4) and the per-pick view.
  EXPECT_EQ(merged.baseline_stats.trials, whole.baseline_stats.trials);
  EXPECT_EQ(merged.baseline_stats.successes, whole.baseline_stats.successes);
  EXPECT_EQ(merged.updated_stats.successes, whole.updated_stats.successes);
  EXPECT_DOUBLE_EQ(merged.z_test.z, whole.z_test.z);
  EXPECT_EQ(merged.baseline_arm.per_pick.trials, whole.baseline_arm.per_pick.trials);
  EXPECT_EQ(merged.updated_arm.per_pick.successes, whole.updated_arm.per_pick.successes);
  EXPECT_EQ(merged.failure_reasons, whole.failure_reasons);
  EXPECT_EQ(merged.learning_batch.successes, whole.learning_batch.successes);
  // The store's counts per grasp and priority set are the reference log's.
  for (const std::string& set : {std::string("baseline"), whole.updated.priority_set}) {
    AttemptFilter f;
    f.priority_set = set;
    const auto a = log.outcome_counts(f), b = whole_log.outcome_counts(f);
    ASSERT_EQ(a.size(), b.size()) << set;
    for (size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].grasp_id, b[i].grasp_id);
      EXPECT_EQ(a[i].trials, b[i].trials) << a[i].grasp_id;
      EXPECT_EQ(a[i].successes, b[i].successes) << a[i].grasp_id;
    }
  }
  // Every record names its shard.
  std::map<std::string, int> runs;
  log.for_each_attempt({}, [&](const AttemptRecord& a) { ++runs[a.run]; });
  EXPECT_EQ(runs.size(), 4u);
  EXPECT_EQ(runs.count("shard-test/step2/shard0of2") + runs.count("shard-test/step4/shard1of2"), 2u);
  EXPECT_EQ(log.integrity_check(), "ok");

  // A shard run again (a requeued job) stores nothing twice; the merge is unchanged.
  {
    ExperimentOptions again = small_run(2);
    again.shards = 2;
    again.shard = 1;
    ExperienceLog rw = ExperienceLog::open(store, ExperienceLog::Mode::OpenExisting);
    run_experiment(cell, part, again, &rw);
  }
  EXPECT_EQ(log.count(), 61);
  EXPECT_EQ(attempts_text(merge_experiment(cell, part, merge, log)), attempts_text(whole));

  // The same records read as a run of another split are refused, not misread.
  ExperimentOptions wrong = merge;
  wrong.threads = 1;
  wrong.shards = 4;
  try {
    merge_experiment(cell, part, wrong, log);
    ADD_FAILURE() << "records of 2 shards merged as 4";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("another --shards"), std::string::npos) << e.what();
  }
  ExperimentOptions other = merge;
  other.run = "another-run";
  try {
    merge_experiment(cell, part, other, log);
    ADD_FAILURE() << "a run the store does not hold";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no records of this run"), std::string::npos) << e.what();
  }
}

// The command line's local pool on an SQLite file: its shards create the store together,
// and the merged figures are those of one process with all the workers.
TEST(ShardedExperiment, ALocalPoolOnAFileMergesToTheUnshardedRun) {
  Folder dir;
  const std::string common = std::string("'") + BINPICK_EXE + "' experiment --cell '" +
                             source("robots/platform1.cell.yaml") +
                             "' --baseline-attempts 16 --ab-attempts 18 --seed 9 --paired 0 --json --quiet"
                             " --budget-ms 1e7 --grasp-budget-ms 1e7";
  auto run = [&](const std::string& args) {
    const std::string out = dir.file("out.json");
    const int status = std::system((common + " " + args + " > '" + out + "' 2> '" + dir.file("err.txt") + "'").c_str());
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << args;
    std::ifstream in(out);
    return nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  };
  const nlohmann::json whole = run("--threads 3 --log '" + dir.file("whole.sqlite") + "'");
  const nlohmann::json pool = run("--threads 1 --shards 3 --log '" + dir.file("pool.sqlite") + "'");
  ASSERT_TRUE(whole.is_object() && pool.is_object());
  EXPECT_EQ(pool.value("merged", false), true);
  for (const char* key : {"baseline", "updated", "learning_batch", "z", "p_value", "failure_reasons", "attempts", "picks"}) {
    EXPECT_EQ(pool[key], whole[key]) << key;
  }
  EXPECT_NE(pool.value("run", ""), whole.value("run", ""));  // another split, another run id
  EXPECT_EQ(ExperienceLog::open(dir.file("pool.sqlite"), ExperienceLog::Mode::ReadOnly).integrity_check(), "ok");
  // The report is the merge's; a shard given one is refused before it runs.
  const int status = std::system((common + " --shard 0/2 --report '" + dir.file("r.html") + "' --log '" +
                                  dir.file("other.sqlite") + "' > /dev/null 2> '" + dir.file("err.txt") + "'")
                                     .c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2);
  std::ifstream err(dir.file("err.txt"));
  const std::string text((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("give it to the merge"), std::string::npos) << text;
  EXPECT_FALSE(std::filesystem::exists(dir.file("other.sqlite")));
}

// Shards are merged by run id: two runs whose cell file is the same but whose URDF is
// not must not share one, and the same files in another folder (another machine) must.
TEST(ShardedExperiment, TheRunIdFollowsTheFilesTheCellNamesNotTheirPaths) {
  Folder dir;
  const auto copy_cell = [&](const std::string& folder, bool wider_link) {
    std::filesystem::create_directories(folder);
    for (const char* f : {"platform1.cell.yaml", "kr5_sixx_r650.urdf", "platform1.calib.yaml"}) {
      std::filesystem::copy_file(source(std::string("robots/") + f), folder + "/" + f);
    }
    if (!wider_link) return;
    const std::string urdf = folder + "/kr5_sixx_r650.urdf";
    std::ifstream in(urdf);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string from = "<cylinder radius=\"0.11\" length=\"0.1\"/>";
    const size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos);
    text.replace(at, from.size(), "<cylinder radius=\"0.111\" length=\"0.1\"/>");
    std::ofstream(urdf) << text;
  };
  copy_cell(dir.file("a"), false);
  copy_cell(dir.file("b"), false);
  copy_cell(dir.file("c"), true);
  ASSERT_FALSE(HasFailure());
  const auto run_id = [&](const char* folder) {
    const std::string out = dir.file("out.json");
    const std::string cmd = std::string("'") + BINPICK_EXE + "' experiment --cell '" + dir.file(folder) +
                            "/platform1.cell.yaml' --objects '" + source("objects") +
                            "' --baseline-attempts 2 --ab-attempts 2 --seed 3 --paired 0 --json --quiet --log '" +
                            dir.file(folder) + "/log.sqlite' > '" + out + "' 2> '" + dir.file("err.txt") + "'";
    const int status = std::system(cmd.c_str());
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << cmd;
    std::ifstream in(out);
    return nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false).value("run", "");
  };
  const std::string a = run_id("a"), b = run_id("b"), c = run_id("c");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b) << "the same files elsewhere";
  EXPECT_NE(a, c) << "one link of the URDF 1 mm wider";
}

TEST(ShardedExperiment, AnOnlineLearningPolicyIsNotSharded) {
  const Cell cell = load_cell(source("robots/platform1.cell.yaml"));
  const ObjectModel part = load_object_model(source("objects/t_part/object.yaml"));
  ExperimentOptions o = small_run(1);
  o.shards = 2;
  o.policy = "thompson";
  try {
    o.validate();
    ADD_FAILURE() << "thompson sharded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("learns online"), std::string::npos) << e.what();
  }
  o.shards = 1;
  EXPECT_NO_THROW(o.validate());
}

TEST(ShardedExperiment, AnIncompleteRunIsRefusedNamingTheMissingShard) {
  const Cell cell = load_cell(source("robots/platform1.cell.yaml"));
  const ObjectModel part = load_object_model(source("objects/t_part/object.yaml"));
  Folder dir;
  const std::string store = dir.file("store.bplog");
  ExperimentOptions o = small_run(1);
  o.shards = 3;
  o.shard = 2;
  o.shard_wait_s = 0.6;
  {
    ExperienceLog log = ExperienceLog::open(store, ExperienceLog::Mode::Create);
    try {
      run_experiment(cell, part, o, &log);
      ADD_FAILURE() << "a lone shard cannot learn step 3";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("waited"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("10 of its 30"), std::string::npos) << e.what();
    }
  }
  const ExperienceLog log = ExperienceLog::open(store, ExperienceLog::Mode::ReadOnly);
  try {
    merge_experiment(cell, part, o, log);
    ADD_FAILURE() << "an incomplete run cannot merge";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("shard 0 step 2 holds 0 of 10"), std::string::npos) << m;
    EXPECT_NE(m.find("shard 2 step 4 holds 0 of 10"), std::string::npos) << m;
    EXPECT_EQ(m.find("shard 2 step 2"), std::string::npos) << m;  // that one is complete
  }
  // Options that cannot be sharded.
  ExperimentOptions paired = small_run(1);
  paired.shards = 2;
  paired.paired_picks = 10;
  ExperienceLog rw = ExperienceLog::open(store, ExperienceLog::Mode::OpenExisting);
  EXPECT_THROW(run_experiment(cell, part, paired, &rw), InputError);
  ExperimentOptions no_log = small_run(1);
  no_log.shards = 2;
  EXPECT_THROW(run_experiment(cell, part, no_log, nullptr), InputError);
}

TEST(RecordUid, DerivedUidsAreStableUuidsOfTheirKey) {
  const std::string a = derived_record_uid("run/step2/shard0of2|worker0/1|p");
  EXPECT_EQ(a, derived_record_uid("run/step2/shard0of2|worker0/1|p"));
  EXPECT_NE(a, derived_record_uid("run/step2/shard0of2|worker0/1|a0"));
  EXPECT_NE(a, derived_record_uid("run/step2/shard0of2|worker0/10|p"));
  ASSERT_EQ(a.size(), 36u);
  EXPECT_EQ(a[14], '8');  // version 8
  EXPECT_NE(std::string("89ab").find(a[19]), std::string::npos);  // RFC 4122 variant
  EXPECT_NE(a, new_record_uid());
}

}  // namespace
}  // namespace binpick
