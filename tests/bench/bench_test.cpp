#include "binpick/bench/bench.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "bench_test_util.h"
#include "binpick/bench/bop_dataset.h"
#include "binpick/core/error.h"

namespace binpick {
namespace {

namespace fs = std::filesystem;
using testing::platform1;
using testing::scratch_dir;
using testing::t_part;
using testing::write_text;

// Generated once per test process: 3 simulated scans as BOP and as binpick scans.
const fs::path& small_dataset() {
  static const fs::path dir = [] {
    const fs::path d = testing::process_scratch_root() / "bench_data";
    fs::remove_all(d);
    fs::create_directories(d);
    testing::make_small_dataset(d, 3);
    return d;
  }();
  return dir;
}

BenchOptions quick(const std::vector<std::string>& planners = {"RRTConnect"}) {
  BenchOptions o;
  o.planners = planners;
  o.budget_ms = 400;
  return o;
}

// Everything a run decides (not the times).
std::string decisions(const BenchResult& r) {
  std::ostringstream o;
  for (const BenchRun& x : r.runs) {
    o << r.scans[static_cast<size_t>(x.scan)].name << ' ' << x.planner << ' ' << x.run << ' ' << x.seed << ' ' << x.status
      << ' ' << x.object << ' ' << x.grasp << ' ' << x.feasible_grasps << ' ' << x.grasps_tried << ' ' << x.direct << ' '
      << x.path_length_rad << ' ' << x.motion_time_s << '\n';
  }
  return o.str();
}

TEST(BopRoundTrip, PlanningOnTheBopImagesGivesTheSamePlansAsOnTheSameScansInBinpickFormat) {
  const ScanSet bop = ScanSet::open((small_dataset() / "test").string(), platform1());
  const ScanSet own = ScanSet::open((small_dataset() / "binpick").string(), platform1());
  EXPECT_EQ(bop.format(), ScanFormat::kBop);
  EXPECT_EQ(own.format(), ScanFormat::kBinpick);
  ASSERT_EQ(bop.size(), 3u);
  ASSERT_EQ(own.size(), 3u);
  EXPECT_EQ(bop.object_names(), std::vector<std::string>{"t_part"});
  EXPECT_EQ(bop.mapping_file(), (small_dataset() / "binpick_mapping.yaml").string());
  const PickPlanner planner(platform1(), {t_part()});
  int solved = 0;
  for (size_t i = 0; i < 3; ++i) {
    const Scan a = bop.load(i), b = own.load(i);
    ASSERT_EQ(a.cloud.points.size(), b.cloud.points.size());
    EXPECT_EQ(a.cloud.finite_count(), b.cloud.finite_count());
    size_t same = 0;
    for (size_t k = 0; k < a.cloud.points.size(); ++k) {
      if (a.cloud.points[k].allFinite() && a.cloud.points[k] == b.cloud.points[k]) ++same;
    }
    EXPECT_EQ(same, a.cloud.finite_count()) << "scan " << i;
    ASSERT_EQ(a.estimates.size(), b.estimates.size());
    for (size_t e = 0; e < a.estimates.size(); ++e) {
      EXPECT_DOUBLE_EQ(a.estimates[e].score, b.estimates[e].score);
      EXPECT_TRUE(a.estimates[e].pose.isApprox(b.estimates[e].pose, 1e-9));
    }
    PlanOptions o;
    o.motion.seed = 5;
    o.budget_ms = 20000;  // no plan may run into it: the comparison needs clock-free plans
    o.grasp_budget_ms = 20000;
    const PickPlan pa = planner.plan(a, a.estimates, o), pb = planner.plan(b, b.estimates, o);
    EXPECT_EQ(to_string(pa.status), std::string(to_string(pb.status))) << "scan " << i;
    EXPECT_EQ(pa.estimate_index, pb.estimate_index);
    EXPECT_EQ(pa.grasp_id, pb.grasp_id);
    EXPECT_EQ(pa.feasible_grasps, pb.feasible_grasps);
    ASSERT_EQ(pa.trajectory.waypoints.size(), pb.trajectory.waypoints.size());
    for (size_t w = 0; w < pa.trajectory.waypoints.size(); ++w) {
      EXPECT_LT((pa.trajectory.waypoints[w] - pb.trajectory.waypoints[w]).cwiseAbs().maxCoeff(), 1e-6);
    }
    if (pa.status == PlanStatus::kSolved) ++solved;
  }
  EXPECT_GE(solved, 1) << "the generated scans should be pickable";
}

TEST(ScanSet, DiscoversScanDirectoriesWithoutADatasetIndex) {
  const fs::path dir = scratch_dir("plain");
  fs::copy(small_dataset() / "binpick" / "0001", dir / "b", fs::copy_options::recursive);
  fs::copy(small_dataset() / "binpick" / "0000", dir / "a", fs::copy_options::recursive);
  fs::create_directories(dir / "not_a_scan");
  const ScanSet set = ScanSet::open(dir.string(), platform1());
  ASSERT_EQ(set.size(), 2u);
  EXPECT_EQ(set.name(0), "a");
  EXPECT_EQ(set.name(1), "b");
  const ScanSet one = ScanSet::open((dir / "a").string(), platform1());
  EXPECT_EQ(one.size(), 1u);
  fs::remove_all(dir);
}

TEST(ScanSet, UnusableScansAreSkippedAndCountedAndAnEmptySetIsAnError) {
  const fs::path dir = scratch_dir("skips");
  fs::copy(small_dataset(), dir / "ds", fs::copy_options::recursive);
  const fs::path scene = dir / "ds" / "test" / "000001";
  // Image 1 loses its depth; image 2 gets an 8-bit depth PNG.
  fs::remove(scene / "depth" / "000001.png");
  const unsigned char png8[] = {0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48,
                                0x44, 0x52, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x01, 0x08, 0x00, 0x00, 0x00,
                                0x00, 0x3a, 0x7e, 0x9b, 0x55, 0x00, 0x00, 0x00, 0x0a, 0x49, 0x44, 0x41, 0x54, 0x78,
                                0x9c, 0x63, 0x60, 0x00, 0x00, 0x00, 0x02, 0x00, 0x01, 0x48, 0xaf, 0xa4, 0x71, 0x00,
                                0x00, 0x00, 0x00, 0x49, 0x45, 0x4e, 0x44, 0xae, 0x42, 0x60, 0x82};
  std::ofstream(scene / "depth" / "000002.png", std::ios::binary).write(reinterpret_cast<const char*>(png8), sizeof png8);
  const ScanSet set = ScanSet::open((dir / "ds" / "test").string(), platform1());
  EXPECT_EQ(set.size(), 3u);
  BenchOptions o = quick();
  o.filter_only = true;
  const BenchResult r = run_bench(platform1(), {t_part()}, set, o);
  ASSERT_EQ(r.scans.size(), 1u);
  EXPECT_EQ(r.scans[0].name, "000001/000000");
  ASSERT_EQ(r.skipped.size(), 2u);
  EXPECT_EQ(r.skipped[0].name, "000001/000001");
  EXPECT_NE(r.skipped[0].reason.find("000001.png"), std::string::npos) << r.skipped[0].reason;
  EXPECT_NE(r.skipped[1].reason.find("16-bit"), std::string::npos) << r.skipped[1].reason;
  EXPECT_EQ(r.runs.size(), 1u);

  // Nothing usable at all: an error that says why.
  fs::remove(scene / "depth" / "000000.png");
  const ScanSet none = ScanSet::open((dir / "ds" / "test").string(), platform1());
  EXPECT_THROW(run_bench(platform1(), {t_part()}, none, o), InputError);
  const fs::path empty = dir / "empty";
  fs::create_directories(empty);
  EXPECT_THROW(ScanSet::open(empty.string(), platform1()), InputError);
  // A BOP scene without a mapping file.
  fs::remove(dir / "ds" / "binpick_mapping.yaml");
  try {
    ScanSet::open((dir / "ds" / "test").string(), platform1());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mapping"), std::string::npos);
  }
  fs::remove_all(dir);
}

TEST(Bench, SameSeedSameDecisionsForAnyThreadCountAndPlannersShareSeeds) {
  const ScanSet set = ScanSet::open((small_dataset() / "binpick").string(), platform1());
  BenchOptions o = quick({"RRTConnect", "PRM"});
  o.runs = 2;
  o.direct_first = false;
  // Decisions are deterministic while no plan runs into its budget (a timeout, or a
  // shortcut round cut short, depends on the clock): a budget no plan here comes near,
  // even under a sanitizer on a loaded machine.
  o.budget_ms = 20000;
  o.grasp_budget_ms = 20000;
  const BenchResult one = run_bench(platform1(), {t_part()}, set, o);
  o.threads = 2;
  const BenchResult two = run_bench(platform1(), {t_part()}, set, o);
  EXPECT_EQ(decisions(one), decisions(two));
  ASSERT_EQ(one.runs.size(), 3u * 2u * 2u);
  for (const BenchRun& x : one.runs) {
    EXPECT_NE(x.status, "timeout");
    EXPECT_EQ(x.seed, bench_seed(1, static_cast<size_t>(x.scan), x.run));
    EXPECT_FALSE(x.direct);  // direct_first off: every transfer is planned
  }
  EXPECT_NE(bench_seed(1, 0, 0), bench_seed(1, 0, 1));
  EXPECT_NE(bench_seed(1, 0, 0), bench_seed(2, 0, 0));

  ASSERT_EQ(one.summaries.size(), 2u);
  for (const PlannerSummary& s : one.summaries) {
    EXPECT_EQ(s.runs, 6);
    int from_statuses = 0, solved_runs = 0;
    for (const auto& [status, n] : s.statuses) from_statuses += n;
    for (const BenchRun& x : one.runs) solved_runs += x.solved && one.planners[static_cast<size_t>(x.planner)] == s.planner;
    EXPECT_EQ(from_statuses, 6);
    EXPECT_EQ(s.solved, solved_runs);
    EXPECT_EQ(s.path_length_rad.count, s.solved);
    EXPECT_LE(s.stages.at("map").p50, s.stages.at("total").p50 + 1e-9);
    EXPECT_LE(s.stages.at("total").p50, s.stages.at("total").p95 + 1e-9);
    EXPECT_LE(s.success.ci95_wilson.lo, s.success.p_hat);
  }
}

TEST(Bench, FilterOnlyMapsAndFiltersEveryScanWithoutPlanning) {
  const ScanSet set = ScanSet::open((small_dataset() / "test").string(), platform1());
  BenchOptions o = quick();
  o.filter_only = true;
  const BenchResult r = run_bench(platform1(), {t_part()}, set, o);
  ASSERT_EQ(r.runs.size(), 3u);
  EXPECT_EQ(r.planners, std::vector<std::string>{"filter"});
  for (const BenchRun& x : r.runs) {
    EXPECT_TRUE(x.status == "filtered" || x.status == "no_feasible_grasp" || x.status == "no_object") << x.status;
    EXPECT_EQ(x.solved, x.status == "filtered");
    EXPECT_EQ(x.solved, x.feasible_grasps > 0);
    EXPECT_EQ(x.timings.plan_ms, 0.0);
    EXPECT_GT(x.timings.map_ms, 0.0);
    // Estimates are exact ground truth in the generated data.
    if (!x.object.empty()) {
      EXPECT_NEAR(x.pose_error_mm, 0.0, 1e-3);
    }
  }
  EXPECT_EQ(r.summaries[0].stages.count("plan"), 0u);
}

// A production cell never stops on a bin it can pick from: every scan in which some
// estimate has a feasible grasp is solved, on the shipped scans and on a dataset of
// another seed.
TEST(Bench, EveryScanWithAFeasibleGraspForSomePartIsSolved) {
  const fs::path fresh = testing::scratch_dir("fallback");
  testing::make_small_dataset(fresh, 8, 11);
  for (const fs::path& dir : {fs::path(testing::source_path("benchmarks/data/platform1/binpick")), fresh / "binpick"}) {
    const ScanSet set = ScanSet::open(dir.string(), platform1());
    BenchOptions o = quick();
    o.budget_ms = 20000;
    o.grasp_budget_ms = 20000;
    o.filter_only = true;
    const BenchResult filtered = run_bench(platform1(), {t_part()}, set, o);
    o.filter_only = false;
    const BenchResult planned = run_bench(platform1(), {t_part()}, set, o);
    ASSERT_EQ(filtered.runs.size(), planned.runs.size());
    int pickable = 0;
    for (size_t i = 0; i < filtered.runs.size(); ++i) {
      if (!filtered.runs[i].solved) continue;
      ++pickable;
      EXPECT_TRUE(planned.runs[i].solved) << dir << " scan " << planned.runs[i].scan << ": " << planned.runs[i].message;
    }
    EXPECT_GT(pickable, 0) << dir;
    // Planned picks per hour: every solved plan a pick, per hour of cycles.
    const PlannerSummary& sum = planned.summaries.at(0);
    double cycle = 0;
    for (const BenchRun& x : planned.runs) {
      cycle += platform1().cycle.scan_s + x.timings.total_ms / 1000 + (x.solved ? x.motion_time_s + platform1().cycle.overhead_s : 0);
    }
    EXPECT_NEAR(sum.picks_per_hour.value, 3600.0 * sum.solved / cycle, 1e-6);
    EXPECT_NEAR(sum.cycle_s, cycle / static_cast<double>(planned.runs.size()), 1e-9);
    EXPECT_EQ(filtered.summaries.at(0).picks_per_hour.n, 0);
  }
  fs::remove_all(fresh);
}

TEST(Bench, BadOptionsAndMissingObjectsAreInputErrors) {
  const ScanSet set = ScanSet::open((small_dataset() / "binpick").string(), platform1());
  BenchOptions o = quick({"NoSuchPlanner"});
  EXPECT_THROW(run_bench(platform1(), {t_part()}, set, o), InputError);
  o = quick({"PRM", "PRM"});
  EXPECT_THROW(o.validate(), InputError);
  o = quick();
  o.runs = 0;
  EXPECT_THROW(o.validate(), InputError);
  o = quick();
  EXPECT_THROW(run_bench(platform1(), {}, set, o), InputError);
}

TEST(BenchJson, HoldsSummaryScansAndRuns) {
  const ScanSet set = ScanSet::open((small_dataset() / "binpick").string(), platform1());
  const BenchResult r = run_bench(platform1(), {t_part()}, set, quick());
  const auto j = nlohmann::json::parse(bench_json(r));
  EXPECT_EQ(j["format"], "binpick");
  EXPECT_EQ(j["scans_used"], 3);
  EXPECT_EQ(j["runs"].size(), 3u);
  const auto& s = j["summary"]["RRTConnect"];
  EXPECT_EQ(s["runs"], 3);
  EXPECT_EQ(s["solved"], r.summaries[0].solved);
  for (const char* stage : {"map", "filter", "plan", "validate", "total"}) {
    EXPECT_TRUE(s["timings_ms"].contains(stage)) << stage;
    EXPECT_TRUE(s["timings_ms"][stage].contains("p95"));
  }
  EXPECT_EQ(j["scans"][0]["planners"]["RRTConnect"]["runs"], 1);
  EXPECT_FALSE(nlohmann::json::parse(bench_json(r, false)).contains("runs"));
}

// A reader of the OMPL benchmark log that follows the format line by line (as
// ompl_benchmark_statistics.py does) and fails on anything out of place.
struct ParsedLog {
  std::string version_line, experiment;
  std::map<std::string, std::string> experiment_properties;
  int runs_per_planner = 0;
  std::vector<std::string> status_enum;
  std::map<std::string, std::vector<std::map<std::string, std::string>>> runs;  // planner -> run -> property -> value
};

ParsedLog parse_ompl_log(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  auto next = [&] {
    if (!std::getline(in, line)) throw std::runtime_error("log ends early");
    return line;
  };
  auto first_int = [](const std::string& l) { return std::stoi(l.substr(0, l.find(' '))); };
  auto ends_with = [](const std::string& l, const std::string& s) {
    return l.size() >= s.size() && l.compare(l.size() - s.size(), s.size(), s) == 0;
  };
  ParsedLog p;
  p.version_line = next();
  if (p.version_line.rfind("OMPL version ", 0) != 0) throw std::runtime_error("no version line");
  next();
  if (line.rfind("Experiment ", 0) != 0) throw std::runtime_error("no experiment line");
  p.experiment = line.substr(11);
  if (p.experiment.find(' ') != std::string::npos) throw std::runtime_error("experiment name has a space");
  next();
  if (!ends_with(line, " experiment properties")) throw std::runtime_error("no experiment properties count");
  for (int i = first_int(line); i > 0; --i) {
    next();
    const size_t eq = line.find(" = ");
    if (eq == std::string::npos) throw std::runtime_error("bad experiment property: " + line);
    p.experiment_properties[line.substr(0, eq)] = line.substr(eq + 3);
  }
  if (next().rfind("Running on ", 0) != 0) throw std::runtime_error("no host line");
  if (next().rfind("Starting at ", 0) != 0) throw std::runtime_error("no date line");
  if (next() != "<<<|") throw std::runtime_error("no setup block");
  while (next() != "|>>>") {
  }
  if (!ends_with(next(), " is the random seed")) throw std::runtime_error("no seed line");
  if (!ends_with(next(), " seconds per run")) throw std::runtime_error("no time limit line");
  if (!ends_with(next(), " MB per run")) throw std::runtime_error("no memory line");
  if (!ends_with(next(), " runs per planner")) throw std::runtime_error("no run count line");
  p.runs_per_planner = first_int(line);
  if (!ends_with(next(), " seconds spent to collect the data")) throw std::runtime_error("no total time line");
  if (!ends_with(next(), " enum types")) throw std::runtime_error("no enum line");
  for (int i = first_int(line); i > 0; --i) {
    std::stringstream e(next());
    std::string item;
    std::getline(e, item, '|');
    if (item != "status") throw std::runtime_error("unexpected enum " + item);
    while (std::getline(e, item, '|')) p.status_enum.push_back(item);
  }
  if (!ends_with(next(), " planners")) throw std::runtime_error("no planner count");
  for (int planner = first_int(line); planner > 0; --planner) {
    const std::string name = next();
    if (first_int(next()) != 0 || !ends_with(line, " common properties")) throw std::runtime_error("common properties");
    if (!ends_with(next(), " properties for each run")) throw std::runtime_error("no property count");
    std::vector<std::string> props;
    for (int i = first_int(line); i > 0; --i) {
      next();
      const size_t sp = line.rfind(' ');
      const std::string type = line.substr(sp + 1);
      if (type != "REAL" && type != "INTEGER" && type != "BOOLEAN" && type != "ENUM") throw std::runtime_error("type " + type);
      props.push_back(line.substr(0, sp));
    }
    if (!ends_with(next(), " runs")) throw std::runtime_error("no run count");
    for (int i = first_int(line); i > 0; --i) {
      next();
      if (!ends_with(line, "; ")) throw std::runtime_error("run line must end with '; '");
      std::vector<std::string> values;
      size_t start = 0;
      for (size_t pos; (pos = line.find("; ", start)) != std::string::npos; start = pos + 2) {
        values.push_back(line.substr(start, pos - start));
      }
      if (values.size() != props.size()) throw std::runtime_error("run has " + std::to_string(values.size()) + " values");
      std::map<std::string, std::string> run;
      for (size_t k = 0; k < props.size(); ++k) run[props[k]] = values[k];
      p.runs[name].push_back(run);
    }
    if (next() != ".") throw std::runtime_error("planner block must end with '.'");
  }
  if (std::getline(in, line)) throw std::runtime_error("text after the last planner: " + line);
  return p;
}

TEST(OmplLog, FollowsTheBenchmarkLogFormatAndAgreesWithTheResults) {
  const ScanSet set = ScanSet::open((small_dataset() / "binpick").string(), platform1());
  BenchOptions o = quick({"RRTConnect", "RRTstar"});
  o.runs = 2;
  const BenchResult r = run_bench(platform1(), {t_part()}, set, o);
  const ParsedLog log = parse_ompl_log(ompl_log_text(r));
  EXPECT_EQ(log.version_line, "OMPL version 1.5.2");
  EXPECT_EQ(log.experiment_properties.at("scans INTEGER"), "3");
  EXPECT_EQ(log.runs_per_planner, 6);
  ASSERT_EQ(log.runs.size(), 2u);
  for (size_t p = 0; p < 2; ++p) {
    const auto& runs = log.runs.at("geometric_" + r.planners[p]);
    ASSERT_EQ(runs.size(), 6u);
    int solved = 0;
    for (size_t i = 0; i < runs.size(); ++i) {
      const auto& run = runs[i];
      solved += run.at("solved") == "1";
      const int status = std::stoi(run.at("status"));
      ASSERT_GE(status, 0);
      ASSERT_LT(status, static_cast<int>(log.status_enum.size()));
      EXPECT_EQ(run.at("solved") == "1", log.status_enum[static_cast<size_t>(status)] == "solved");
      EXPECT_EQ(run.at("solution length").empty(), run.at("solved") == "0");
      EXPECT_GT(std::stod(run.at("time")), 0.0);
    }
    EXPECT_EQ(solved, r.summaries[p].solved);
  }
}

TEST(BenchReport, IsSelfContainedEscapedAndShowsEveryPlanner) {
  const fs::path dir = scratch_dir("report");
  fs::copy(small_dataset() / "binpick", dir / "scans<&>", fs::copy_options::recursive);
  const ScanSet set = ScanSet::open((dir / "scans<&>").string(), platform1());
  const BenchResult r = run_bench(platform1(), {t_part()}, set, quick({"RRTConnect", "PRM"}));
  const std::string html = render_bench_report(r);
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("scans&lt;&amp;&gt;"), std::string::npos);
  EXPECT_EQ(html.find("scans<&>"), std::string::npos);
  EXPECT_EQ(html.find("http://"), html.find("http://www.w3.org/2000/svg"));  // only the SVG namespace
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_NE(html.find("<svg"), std::string::npos);
  for (const char* p : {"RRTConnect", "PRM"}) EXPECT_NE(html.find(std::string("<th>") + p + "</th>"), std::string::npos);
  EXPECT_EQ(html.substr(html.size() - 8), "</html>\n");
  fs::remove_all(dir);
}

// The shipped dataset is what the committed generator makes (README, "Planning benchmarks
// on recorded scans"): regenerated with the same command, every file is the same.
TEST(ShippedData, IsWhatTheGeneratorMakesByteForByte) {
  const fs::path out = scratch_dir("shipped");
  const fs::path previous = fs::current_path();
  fs::current_path(BINPICK_SOURCE_DIR);  // the command runs from the source tree, with relative paths
  const Cell cell = load_cell("robots/platform1.cell.yaml");
  const ObjectModel part = load_object_model("objects/t_part/object.yaml");
  BopExportOptions o;
  o.scans.scans = 10;
  o.scans.seed = 1;
  write_bop_dataset(cell, {&part}, out.string(), o);
  fs::current_path(previous);
  const fs::path shipped = testing::source_path("benchmarks/data/platform1");
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(out)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), out);
    ASSERT_TRUE(fs::exists(shipped / rel)) << rel << " is not shipped";
    EXPECT_TRUE(testing::read_text(e.path()) == testing::read_text(shipped / rel)) << rel << " differs";
    ++files;
  }
  int shipped_files = 0;
  for (const auto& e : fs::recursive_directory_iterator(shipped)) shipped_files += e.is_regular_file();
  EXPECT_EQ(files, shipped_files);
  EXPECT_GT(files, 30);
  fs::remove_all(out);
}

}  // namespace
}  // namespace binpick
