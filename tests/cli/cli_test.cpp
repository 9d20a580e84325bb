// The command line, run in-process through binpick::cli::run as a user would run it.
#include "cli/cli.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include "cli/cli_runner.h"

#include <cstdlib>
#include <filesystem>
#include <iterator>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "binpick/scene/bin_map.h"
#include "binpick/scene/scan.h"
#include "grasping/scene_util.h"
#include "support/vendor_robot.h"
#include "support/scratch.h"

namespace binpick {
namespace {

namespace fs = std::filesystem;
using testing::source;

using CliRun = testing::CliResult;

CliRun run(std::vector<std::string> args) { return testing::run_cli(std::move(args)); }

// A recorded scan of three t_parts lying in platform 1's bin, written as a scan directory.
std::string write_scan(const std::string& tag) {
  const Cell cell = load_cell(source("robots/platform1.cell.yaml"));
  const ObjectModel part = load_object_model(source("objects/t_part/object.yaml"));
  Scan scan;
  scan.base_from_flange = cell.robot->fk(cell.scan_poses[0].joints);
  const Pose base_from_sensor = cell.base_from_sensor(cell.scan_poses[0].joints);
  std::vector<Eigen::Vector3f> in_base;
  const Pose poses[3] = {testing::flat_in_bin(cell, part, 0.0, 0.0, 0.4), testing::flat_in_bin(cell, part, -0.09, 0.05, 2.0),
                         testing::flat_in_bin(cell, part, 0.09, -0.04, -1.0, true)};
  for (const Pose& p : poses) testing::add_surface_points(*part.mesh, p, 0.003, &in_base);
  const Eigen::Vector3d half = cell.bin.inner_size / 2;
  for (double x = -half.x(); x < half.x(); x += 0.004) {
    for (double y = -half.y(); y < half.y(); y += 0.004) in_base.push_back((cell.bin.base_from_bin * Eigen::Vector3d(x, y, 0)).cast<float>());
  }
  std::vector<Eigen::Vector3f> in_sensor;
  for (const auto& p : in_base) in_sensor.push_back((base_from_sensor.inverse() * p.cast<double>()).cast<float>());
  scan.cloud = PointCloud::unorganised(in_sensor);
  double score = 0.9;
  for (const Pose& p : poses) {
    scan.estimates.push_back({"t_part", PoseFrame::kBase, p, score});
    score -= 0.1;
  }
  const std::string dir = (testing::scratch_dir("scan_" + tag)).string();
  save_scan(dir, scan);
  return dir;
}

TEST(Cli, CellCheckPassesOnBundledCells) {
  for (const char* c : {"robots/platform1.cell.yaml", "robots/platform2.cell.yaml"}) {
    const CliRun r = run({"cell", "check", source(c), "--json"});
    EXPECT_EQ(r.code, 0) << r.out << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_TRUE(j["ok"].get<bool>());
    EXPECT_EQ(j["ik"], "opw");
  }
}

TEST(Cli, CellCheckOfAMissingFileIsBadInput) {
  const CliRun r = run({"cell", "check", "/nonexistent/cell.yaml"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("/nonexistent/cell.yaml: no such file"), std::string::npos) << r.err;
}

TEST(Cli, FilterListsFeasibleGraspsOfEveryEstimate) {
  const std::string scan = write_scan("filter");
  const std::string bt = scan + "/map.bt";
  const CliRun r = run({"filter", "--cell", source("robots/platform1.cell.yaml"), "--scan", scan, "--json", "--save-map", bt});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["estimates"].size(), 3u);
  EXPECT_EQ(j["map"]["status"], "ok");
  int feasible = 0;
  for (const auto& e : j["estimates"]) {
    EXPECT_EQ(e["grasps"], 163);
    feasible += static_cast<int>(e["feasible"].size());
    EXPECT_GT(e["rejected"]["not_from_above"].get<int>(), 0);
  }
  EXPECT_GT(feasible, 0);
  // The saved map reads back with the same voxels.
  const Cell cell = load_cell(source("robots/platform1.cell.yaml"));
  const BinMap loaded = BinMap::load(bt, cell.bin);
  EXPECT_EQ(loaded.occupied_voxel_count(), j["map"]["occupied_voxels"].get<size_t>());
  // The text table too.
  const CliRun text = run({"filter", "--cell", source("robots/platform1.cell.yaml"), "--scan", scan});
  EXPECT_EQ(text.code, 0);
  EXPECT_NE(text.out.find("grasps feasible"), std::string::npos) << text.out;
}

TEST(Cli, FilterBadInput) {
  const std::string scan = write_scan("bad");
  const std::string cell = source("robots/platform1.cell.yaml");
  CliRun r = run({"filter", "--cell", cell, "--scan", scan, "--object", "no_such_part", "--pose", "0.42 0 0.01 1 0 0 0"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown object 'no_such_part'"), std::string::npos) << r.err;
  r = run({"filter", "--cell", cell, "--scan", scan, "--object", "t_part", "--pose", "0.42 0 nan 1 0 0 0"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--pose"), std::string::npos) << r.err;
  r = run({"filter", "--cell", cell, "--scan", "/nonexistent/scan"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("/nonexistent/scan"), std::string::npos) << r.err;
  // A pose below the bin floor is an expected outcome, not a crash: exit 1 with a reason.
  r = run({"filter", "--cell", cell, "--scan", scan, "--object", "t_part", "--pose", "0.42 0 -0.2 1 0 0 0", "--json"});
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["estimates"][0]["status"], "invalid_pose");
}

TEST(Cli, WithJsonAnErrorIsAJsonDocumentOnStdoutToo) {
  // A missing file: the file, no key.
  auto r = run({"cell", "check", "/nonexistent/cell.yaml", "--json"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("/nonexistent/cell.yaml"), std::string::npos) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["exit_code"], 2);
  EXPECT_EQ(j["error"]["file"], "/nonexistent/cell.yaml");
  EXPECT_TRUE(j["error"]["line"].is_null());
  EXPECT_FALSE(j["error"]["message"].get<std::string>().empty());
  // A YAML key with its line.
  const auto dir = testing::scratch_dir("json");
  std::ifstream in(source("robots/platform1.cell.yaml"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text.replace(text.find("static_geometry:"), 16, "static_geometri:");
  text.replace(text.find("urdf: kr5_sixx_r650.urdf"), 24, "urdf: " + source("robots/kr5_sixx_r650.urdf"));
  text.replace(text.find("calibration: platform1.calib.yaml"), 33,
               "calibration: " + source("robots/platform1.calib.yaml"));
  const std::string cell = (dir / "cell.yaml").string();
  std::ofstream(cell) << text;
  r = run({"cell", "check", cell, "--json"});
  EXPECT_EQ(r.code, 2) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["error"]["file"], cell);
  EXPECT_EQ(j["error"]["key"], "static_geometri");
  EXPECT_TRUE(j["error"]["line"].is_number_integer()) << j.dump();
  EXPECT_GT(j["error"]["line"].get<int>(), 40);
  EXPECT_NE(j["error"]["message"].get<std::string>().find("did you mean 'static_geometry'"), std::string::npos);
  // A usage error.
  r = run({"plan", "--json"});
  EXPECT_EQ(r.code, 2);
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["exit_code"], 2);
  EXPECT_NE(j["error"]["message"].get<std::string>().find("--cell"), std::string::npos);
  // Without --json, nothing on stdout.
  r = run({"cell", "check", "/nonexistent/cell.yaml"});
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(Cli, HelpShowsTheDefaultOfEveryOptionThatHasOne) {
  auto r = run({"cell", "check", "--help"});
  EXPECT_NE(r.out.find("--cone-deg FLOAT:FLOAT in [0 - 90]=45"), std::string::npos) << r.out;
  r = run({"plan", "--help"});
  EXPECT_NE(r.out.find("--budget-ms FLOAT=1000"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--planner TEXT=BiTRRT"), std::string::npos) << r.out;
  r = run({"experiment", "--help"});
  EXPECT_NE(r.out.find("--seed UINT=1"), std::string::npos) << r.out;
}

TEST(Cli, VendorRobotFlagsFindTheMeshesAndReportThem) {
  const test::VendorPackage& pkg = test::process_vendor_package(BINPICK_SOURCE_DIR);
  ::unsetenv("ROS_PACKAGE_PATH");
  // The cell without robot.package_path: refused, naming the URI; given the folder, it passes.
  auto r = run({"cell", "check", pkg.cell_no_path});
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("package://kr5_support/"), std::string::npos) << r.err;
  r = run({"cell", "check", pkg.cell_no_path, "--package-path", pkg.root});
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("link_geometry: 6 of 6 moving links have collision shapes (7 meshes, tested as convex)"),
            std::string::npos)
      << r.out;
  r = run({"cell", "check", pkg.cell_no_path, "--package-path", pkg.root, "--collision", "mesh"});
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("tested as mesh"), std::string::npos) << r.out;
  // Allowed to be missing: loads with warnings, and the check fails the bare links.
  r = run({"cell", "check", pkg.cell_no_path, "--allow-missing-meshes"});
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("warning: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("[FAIL] link_geometry"), std::string::npos) << r.out;
  // ROS_PACKAGE_PATH is searched too.
  ::setenv("ROS_PACKAGE_PATH", pkg.root.c_str(), 1);
  r = run({"cell", "check", pkg.cell_no_path});
  ::unsetenv("ROS_PACKAGE_PATH");
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  // robot check reports the collision model in JSON.
  r = run({"robot", "check", pkg.urdf, "--tip", "flange", "--samples", "20", "--package-path", pkg.root, "--srdf",
           pkg.srdf, "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out)["collision"];
  EXPECT_EQ(j["mode"], "convex");
  EXPECT_EQ(j["moving_links"], 6);
  EXPECT_EQ(j["links_with_geometry"], 6);
  EXPECT_EQ(j["meshes_loaded"], 7);
  EXPECT_EQ(j["disabled_pairs"], 7);
  EXPECT_TRUE(j["missing"].empty());
}

// The guards and the level prior shape thompson; with another policy they would do
// nothing, so they are refused rather than ignored (before any pick is made), as are a
// margin that is not a number and a confidence outside [0.5, 1).
TEST(Cli, ThompsonOptionsNeedThompsonAndTheGuardANumber) {
  const std::string cell = source("robots/platform1.cell.yaml");
  CliRun r = run({"experiment", "--cell", cell, "--guard-margin", "0.05", "--quiet"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--guard-margin"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("thompson"), std::string::npos) << r.err;
  r = run({"experiment", "--cell", cell, "--level-prior", "--online", "explore", "--quiet"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--level-prior"), std::string::npos) << r.err;
  r = run({"experiment", "--cell", cell, "--policy", "thompson", "--guard-margin", "nan", "--quiet"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--guard-margin: must be a finite number, got nan"), std::string::npos) << r.err;
  r = run({"experiment", "--cell", cell, "--guard-confidence", "0.8", "--online", "explore", "--quiet"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--guard-confidence"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("thompson"), std::string::npos) << r.err;
  r = run({"experiment", "--cell", cell, "--online", "thompson", "--guard-confidence", "1.5", "--quiet"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--guard-confidence: must be 0 (off) or in [0.5, 1), got 1.5"), std::string::npos) << r.err;
  r = run({"experiment", "--cell", cell, "--relearn-every", "20", "--online", "thompson", "--quiet"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--relearn-every"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("relearn policy"), std::string::npos) << r.err;
  r = run({"experiment", "--cell", cell, "--online", "relearn", "--relearn-every", "0", "--quiet"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--relearn-every"), std::string::npos) << r.err;
}

// --approach-ab: the comparison in the JSON, both arms over the same picks; a count
// below 0 and a sharded run are refused, naming the option.
TEST(Cli, ExperimentApproachComparisonIsInTheJsonAndItsCountIsChecked) {
  const std::string cell = source("robots/platform1.cell.yaml");
  CliRun r = run({"experiment", "--cell", cell, "--baseline-attempts", "4", "--ab-attempts", "4", "--paired", "0",
                  "--approach-ab", "6", "--json", "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("approach_ab")) << r.out;
  const nlohmann::json& c = j["approach_ab"];
  EXPECT_EQ(c["pairs"], 6);
  EXPECT_EQ(c["both"].get<int>() + c["only_straight"].get<int>() + c["only_searched"].get<int>() +
                c["neither"].get<int>(),
            6);
  EXPECT_TRUE(c["straight_failures"].is_object());
  EXPECT_TRUE(c["searched"].contains("per_pick"));
  r = run({"experiment", "--cell", cell, "--approach-ab", "-1", "--quiet"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--approach-ab"), std::string::npos) << r.err;
  const std::string log = (testing::scratch_dir("cli_approach_ab") / "log.db").string();
  r = run({"experiment", "--cell", cell, "--shards", "2", "--log", log, "--approach-ab", "5", "--quiet"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("approach_ab_picks"), std::string::npos) << r.err;
}

// CLI11 reads "nan" and "inf" as numbers and its range checks let nan through: every
// number option of every command refuses both, naming the option, before anything runs;
// a budget beyond what a plan takes is refused by the planner's own options.
TEST(Cli, NumberOptionsRefuseNanAndInfAndNameTheOption) {
  const std::string cell = source("robots/platform1.cell.yaml");
  const std::string scan = source("benchmarks/data/platform1/binpick/scans/0000");
  struct Case {
    std::vector<std::string> args;
    std::string says;
  };
  const std::vector<Case> cases = {
      {{"experiment", "--cell", cell, "--budget-ms", "nan"}, "--budget-ms: must be a finite number > 0, got nan"},
      {{"experiment", "--cell", cell, "--grasp-budget-ms", "inf"}, "--grasp-budget-ms: must be a finite number > 0, got inf"},
      {{"experiment", "--cell", cell, "--n-crit", "-2"}, "--n-crit: must be a finite number > 0, got -2"},
      {{"experiment", "--cell", cell, "--budget-ms", "1e300"}, "budget_ms: must be a number of milliseconds in [0, 1e+09]"},
      {{"plan", "--cell", cell, "--scan", scan, "--budget-ms", "nan"}, "--budget-ms: must be a finite number, got nan"},
      {{"plan", "--cell", cell, "--scan", scan, "--budget-ms", "-inf"}, "--budget-ms: must be a finite number, got -inf"},
      {{"calibrate", "generate", "--cell", cell, "--out", "x.csv", "--outliers", "nan"}, "--outliers"},
  };
  for (const Case& c : cases) {
    const CliRun r = run(c.args);
    EXPECT_EQ(r.code, 2) << c.args[0] << " " << c.says << ": " << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
  }
}

TEST(Cli, UsageErrorsAreBadInput) {
  EXPECT_EQ(run({"filter", "--scan", "x"}).code, 2);  // --cell missing
  EXPECT_EQ(run({"no-such-command"}).code, 2);
  EXPECT_EQ(run({"--version"}).code, 0);
}

}  // namespace
}  // namespace binpick
