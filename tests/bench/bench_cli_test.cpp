// binpick bench as a user runs it, on the shipped dataset (benchmarks/data/platform1).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "bench_test_util.h"
#include "binpick/planning/grasp_planner.h"
#include "cli/cli_runner.h"

namespace binpick {
namespace {

namespace fs = std::filesystem;
using testing::run_cli;
using testing::scratch_dir;
using testing::source_path;

const std::string kCell = source_path("robots/platform1.cell.yaml");
const std::string kBop = source_path("benchmarks/data/platform1/test");
const std::string kOwn = source_path("benchmarks/data/platform1/binpick");

TEST(BenchCli, RunsTheShippedDatasetInBothFormatsWithTheSameDecisions) {
  // A budget no plan comes near: decisions must not depend on the clock.
  const auto a = run_cli({"bench", "--cell", kCell, "--scans", kBop, "--budget-ms", "20000", "--grasp-budget-ms", "20000", "--json", "--quiet"});
  const auto b = run_cli({"bench", "--cell", kCell, "--scans", kOwn, "--budget-ms", "20000", "--grasp-budget-ms", "20000", "--json", "--quiet"});
  ASSERT_EQ(a.code, 0) << a.err << a.out;
  ASSERT_EQ(b.code, 0) << b.err << b.out;
  const auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  EXPECT_EQ(ja["format"], "bop");
  EXPECT_EQ(jb["format"], "binpick");
  EXPECT_EQ(ja["scans_used"], 10);
  EXPECT_EQ(ja["scans_skipped"], 0);
  ASSERT_EQ(ja["runs"].size(), jb["runs"].size());
  for (size_t i = 0; i < ja["runs"].size(); ++i) {
    for (const char* key : {"status", "grasp", "object", "feasible_grasps", "seed"}) {
      EXPECT_EQ(ja["runs"][i][key], jb["runs"][i][key]) << "run " << i << " " << key;
    }
  }
  EXPECT_GT(ja["summary"][MotionOptions{}.planner]["solved"].get<int>(), 0);
}

// The shipped scans of the cluttered cells: the part goes over the guard fence to the
// conveyor and back on every solved pick, so most planned motions cannot be the
// straight line; every cycle passes the independent check with the part; and the
// decisions do not depend on the clock (a budget no plan comes near) or on the thread
// count.
TEST(BenchCli, ClutteredCellsNeedThePlannerForMostMotions) {
  for (const char* name : {"platform1", "platform2"}) {
    SCOPED_TRACE(name);
    const std::string cell = source_path(std::string("robots/") + name + "_cluttered.cell.yaml");
    const std::string scans = source_path(std::string("benchmarks/data/") + name + "_cluttered/binpick");
    const auto one = run_cli({"bench", "--cell", cell, "--scans", scans, "--budget-ms", "20000", "--grasp-budget-ms",
                              "20000", "--json", "--quiet"});
    const auto two = run_cli({"bench", "--cell", cell, "--scans", scans, "--budget-ms", "20000", "--grasp-budget-ms",
                              "20000", "--threads", "2", "--json", "--quiet"});
    ASSERT_EQ(one.code, 0) << one.err << one.out;
    ASSERT_EQ(two.code, 0) << two.err;
    const auto j = nlohmann::json::parse(one.out), k = nlohmann::json::parse(two.out);
    const auto& s = j["summary"][MotionOptions{}.planner];  // the default planner's
    const int solved = s["solved"].get<int>();
    ASSERT_GT(solved, 0);
    EXPECT_EQ(s["statuses"].value("invalid_trajectory", 0), 0);
    EXPECT_EQ(s["transfers"]["planned"].get<int>(), 3 * solved) << "transfer, place and return per solved pick";
    EXPECT_LE(2 * s["transfers"]["direct"].get<int>(), s["transfers"]["planned"].get<int>())
        << "at least half of the motions need the planner";
    EXPECT_EQ(s["transfers"]["returns_kept"].get<int>(), solved) << "the kept way back is free in every shipped scan";
    // Each solved place leg went one way: the summary counts the runs' own flags.
    int via = 0, up = 0, mended = 0, roadmap = 0;
    for (const auto& run : j["runs"]) {
      if (!run["solved"].get<bool>()) continue;
      const bool v = run["place_via_kept_way"].get<bool>(), u = run["place_up_out_of_the_bin"].get<bool>(),
                 r = run["place_roadmap"].get<bool>();
      EXPECT_LE((v ? 1 : 0) + (u ? 1 : 0) + (r ? 1 : 0), 1)
          << "a place leg joins a kept way, rises out of the bin or goes through the roadmap";
      EXPECT_FALSE(run["direct"].get<bool>() && run["transfer_roadmap"].get<bool>());
      via += v ? 1 : 0;
      up += u ? 1 : 0;
      roadmap += (r ? 1 : 0) + (run["transfer_roadmap"].get<bool>() ? 1 : 0);
      mended += run["segments_replanned"].get<int>();
    }
    EXPECT_EQ(s["transfers"]["places_via_kept_way"].get<int>(), via);
    EXPECT_EQ(s["transfers"]["places_up_out_of_the_bin"].get<int>(), up);
    EXPECT_EQ(s["transfers"]["roadmap"].get<int>(), roadmap);
    EXPECT_EQ(s["transfers"]["segments_replanned"].get<int>(), mended);
    ASSERT_EQ(j["runs"].size(), k["runs"].size());
    for (size_t i = 0; i < j["runs"].size(); ++i) {
      for (const char* key : {"status", "grasp", "direct", "direct_place", "place_up_out_of_the_bin", "transfer_roadmap",
                              "place_roadmap", "segments_replanned", "path_length_rad", "motion_time_s"}) {
        EXPECT_EQ(j["runs"][i][key], k["runs"][i][key]) << "run " << i << " " << key;
      }
      if (j["runs"][i]["solved"].get<bool>()) {
        EXPECT_FALSE(j["runs"][i]["direct_place"].get<bool>()) << "run " << i;
      }
    }
  }
}

TEST(BenchCli, WritesTheOmplLogTheReportAndTheJsonFile) {
  const fs::path dir = scratch_dir("cli_out");
  const auto r = run_cli({"bench", "--cell", kCell, "--scans", kOwn, "--planners", "RRTConnect,PRM", "--budget-ms", "300",
                          "--threads", "2", "--ompl-log", (dir / "b.log").string(), "--report", (dir / "b.html").string(),
                          "--json-out", (dir / "b.json").string(), "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("RRTConnect"), std::string::npos);
  EXPECT_NE(r.out.find("PRM"), std::string::npos);
  EXPECT_NE(r.out.find("95% CI"), std::string::npos);
  EXPECT_EQ(testing::read_text(dir / "b.log").rfind("OMPL version 1.5.2\n", 0), 0u);
  EXPECT_NE(testing::read_text(dir / "b.html").find("<svg"), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(testing::read_text(dir / "b.json"))["runs"].size(), 20u);
  fs::remove_all(dir);
}

// Every planner `bench --help` names, on two threads, every transfer through OMPL. In
// the ThreadSanitizer build (./x test --tsan) this is the race check of the whole
// planning path with planners that start threads of their own (PRM's goal thread)
// while another scan is mapped, filtered and planned: any report fails the process.
TEST(BenchCli, EveryPlannerItsHelpNamesPlansOnTwoThreads) {
  const auto help = run_cli({"bench", "--help"});
  ASSERT_EQ(help.code, 0) << help.err;
  const std::string marker = "of: ";
  const size_t at = help.out.find(marker);
  ASSERT_NE(at, std::string::npos) << help.out;
  std::string list = help.out.substr(at + marker.size());
  list = list.substr(0, list.find_first_of(" \n"));
  std::vector<std::string> named;
  std::istringstream in(list);
  for (std::string n; std::getline(in, n, ',');) named.push_back(n);
  EXPECT_EQ(named, planner_names());
  ASSERT_GE(named.size(), 20u) << list;

  const fs::path dir = scratch_dir("every_planner");
  for (const char* scan : {"0000", "0001"}) fs::copy(fs::path(kOwn) / scan, dir / scan, fs::copy_options::recursive);
  const auto r = run_cli({"bench", "--cell", kCell, "--scans", dir.string(), "--planners", list, "--no-direct",
                          "--threads", "2", "--budget-ms", "200", "--grasp-budget-ms", "100", "--json", "--quiet"});
  // 0, or 1 when nothing was solved: the budgets are wall-clock, and under a sanitizer on
  // a loaded machine every plan may run out (the OMPL stages of the two threads also
  // queue on one lock). Solving is tested with check budgets in GraspPlanner.
  ASSERT_TRUE(r.code == 0 || r.code == 1) << r.code << ": " << r.err << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["runs"].size(), 2 * named.size());
  int solved = 0;
  for (const auto& run : j["runs"]) {
    EXPECT_NE(run["status"], "invalid_trajectory") << run.dump();
    // The budget holds for every planner: 200 ms per pick, with a margin of 100x for
    // the slowest sanitizer (AITstar once spent 10 minutes inside one informed sample).
    EXPECT_LT(run["timings_ms"]["total"].get<double>(), 20000) << run.dump();
    if (run["solved"].get<bool>()) {
      ++solved;
      EXPECT_FALSE(run["direct"].get<bool>()) << run.dump();
      EXPECT_GT(run["motion_time_s"].get<double>(), 0) << run.dump();
    }
  }
  for (const std::string& n : named) EXPECT_TRUE(j["summary"].contains(n)) << n;
  EXPECT_EQ(solved > 0, r.code == 0);
  fs::remove_all(dir);
}

TEST(BenchCli, NothingSolvedExitsOneInTextAndJson) {
  auto r = run_cli({"bench", "--cell", kCell, "--scans", kOwn, "--budget-ms", "0", "--quiet"});
  EXPECT_EQ(r.code, 1) << r.err << r.out;
  EXPECT_NE(r.out.find("result: no plan was solved"), std::string::npos) << r.out;
  r = run_cli({"bench", "--cell", kCell, "--scans", kOwn, "--budget-ms", "0", "--quiet", "--json"});
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_TRUE(nlohmann::json::accept(r.out)) << r.out;
}

TEST(BenchCli, WithoutATerminalProgressIsAtMostOneLinePerTenthOfTheRun) {
  const auto r = run_cli({"bench", "--cell", kCell, "--scans", kOwn, "--runs", "3", "--budget-ms", "20000"});
  ASSERT_EQ(r.code, 0) << r.err;
  int lines = 0;
  std::istringstream in(r.err);
  for (std::string l; std::getline(in, l);) lines += l.rfind("[", 0) == 0 ? 1 : 0;
  EXPECT_GE(lines, 2);
  EXPECT_LE(lines, 11) << r.err;  // 30 plans, one line per 10% (and the last)
}

TEST(BenchCli, AnOctomapOfTheSceneIsPlannedInForEveryScan) {
  const auto dir = scratch_dir("bench_map");
  const std::string bt = (dir / "scene.bt").string();
  ASSERT_EQ(run_cli({"filter", "--cell", kCell, "--scan", kOwn + "/0000", "--save-map", bt}).code, 0);
  // Every scan of the dataset planned in the map of its first scan: the estimates of the
  // other scans lie where that pile is not, so some are refused, but the first plans.
  auto r = run_cli({"bench", "--cell", kCell, "--scans", kOwn, "--map", bt, "--map-frame", "bin", "--budget-ms", "20000",
                    "--grasp-budget-ms", "20000", "--json", "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_FALSE(j["runs"].empty());
  EXPECT_TRUE(j["runs"][0]["solved"].get<bool>()) << j["runs"][0].dump();
  r = run_cli({"bench", "--cell", kCell, "--scans", kOwn, "--map", bt, "--quiet"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(bt), std::string::npos) << r.err;
}

TEST(BenchCli, FilterOnlyCountsEveryScan) {
  const auto r = run_cli({"bench", "--cell", kCell, "--scans", kBop, "--filter-only", "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("10 scans (bop), 0 skipped"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("filter"), std::string::npos);
}

TEST(BenchCli, BadInputExitsTwoWithAMessageNamingTheProblem) {
  auto r = run_cli({"bench", "--cell", kCell, "--scans", kOwn, "--planners", "NoSuchPlanner", "--quiet"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("NoSuchPlanner"), std::string::npos) << r.err;

  const fs::path dir = scratch_dir("cli_bad");
  r = run_cli({"bench", "--cell", kCell, "--scans", dir.string(), "--quiet"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(dir.string()), std::string::npos) << r.err;

  // A mapping whose object id points at a model of another size.
  fs::copy(source_path("benchmarks/data/platform1"), dir / "ds", fs::copy_options::recursive);
  const std::string info = testing::read_text(dir / "ds" / "models" / "models_info.json");
  nlohmann::json j = nlohmann::json::parse(info);
  j["1"]["size_x"] = j["1"]["size_x"].get<double>() * 2;
  testing::write_text(dir / "ds" / "models" / "models_info.json", j.dump());
  r = run_cli({"bench", "--cell", kCell, "--scans", (dir / "ds" / "test").string(), "--quiet"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("binpick_mapping.yaml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("objects.1"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace binpick
