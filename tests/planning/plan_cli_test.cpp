// binpick plan through the executable: a scan directory written with save_scan, the
// human and JSON reports, the trajectory file, exit codes for solved, unsolved and bad
// input.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>

#include "binpick/cell/cell.h"
#include "binpick/objects/object_model.h"
#include "binpick/scene/scan.h"
#include "grasping/scene_util.h"
#include "support/scratch.h"

namespace binpick {
namespace {

namespace fs = std::filesystem;
using testing::add_surface_points;
using testing::flat_in_bin;
using testing::source;

struct CliRun {
  int code = -1;
  std::string out;
};

CliRun run(const std::string& args) {
  // Per process: ctest runs the tests of this suite in parallel processes.
  const std::string out_file = (testing::process_scratch_root() / "plan_cli_out.txt").string();
  const std::string cmd = std::string(BINPICK_EXE) + " " + args + " > " + out_file + " 2>&1";
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(out_file);
  std::stringstream s;
  s << in.rdbuf();
  r.out = s.str();
  return r;
}

class PlanCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(testing::process_scratch_root() / "plan_cli");
    fs::remove_all(*dir_);
    const Cell cell = load_cell(source("robots/platform1.cell.yaml"));
    const ObjectModel part = load_object_model(source("objects/t_part/object.yaml"));
    const JointVector q = cell.scan_poses.front().joints;
    Scan scan;
    scan.base_from_flange = cell.base_from_flange(q);
    const Pose base_from_sensor = cell.base_from_sensor(q);
    const Pose pose = flat_in_bin(cell, part, 0.03, -0.02, 0.4);
    std::vector<Eigen::Vector3f> points;
    add_surface_points(*part.mesh, pose, 0.003, &points);
    const Eigen::Vector3d half = cell.bin.inner_size / 2;
    for (double x = -half.x() + 0.002; x < half.x(); x += 0.003) {
      for (double y = -half.y() + 0.002; y < half.y(); y += 0.003) {
        points.push_back((cell.bin.base_from_bin * Eigen::Vector3d(x, y, 0)).cast<float>());
      }
    }
    for (auto& p : points) p = (base_from_sensor.inverse() * p.cast<double>()).cast<float>();
    scan.cloud = PointCloud::unorganised(std::move(points));
    scan.estimates = {{"t_part", PoseFrame::kBase, pose, 0.9}};
    save_scan((*dir_ / "good").string(), scan);
    Pose far = pose;
    far.translation().x() += 2.0;
    scan.estimates = {{"t_part", PoseFrame::kBase, far, 0.9}};
    save_scan((*dir_ / "unreachable").string(), scan);
    // The good scan's cloud in millimetres, as a sensor set to mm would write it.
    Scan mm = scan;
    mm.estimates = {{"t_part", PoseFrame::kBase, pose, 0.9}};
    for (auto& p : mm.cloud.points) p *= 1000.0f;
    save_scan((*dir_ / "millimetres").string(), mm);
    // The good scan taken (so the file says) 3 m to the side: a wrong flange pose.
    Scan moved = mm;
    moved.cloud = scan.cloud;
    moved.base_from_flange.translation().y() += 3.0;
    save_scan((*dir_ / "moved").string(), moved);
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static std::string cell() { return source("robots/platform1.cell.yaml"); }
  static fs::path* dir_;
};
fs::path* PlanCli::dir_ = nullptr;

TEST_F(PlanCli, SolvesAndWritesTheTrajectory) {
  const std::string traj = (*dir_ / "trajectory.json").string();
  const CliRun r = run("plan --cell " + cell() + " --scan " + (*dir_ / "good").string() + " --seed 3 --out " + traj);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("solved"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("chosen grasp"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("timings: map"), std::string::npos) << r.out;
  std::ifstream in(traj);
  ASSERT_TRUE(in.good());
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["joints"].size(), 6u);
  ASSERT_GE(j["waypoints"].size(), 3u);
  EXPECT_EQ(j["waypoints"][0]["stage"], "start");
  EXPECT_EQ(j["waypoints"].back()["stage"], "retreat");
  EXPECT_GT(j["motion_time_s"].get<double>(), 0);
}

TEST_F(PlanCli, JsonReportListsTriedGraspsAndTimings) {
  const CliRun r = run("plan --cell " + cell() + " --scan " + (*dir_ / "good").string() + " --json --planner RRT");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "solved");
  ASSERT_FALSE(j["tried"].empty());
  EXPECT_EQ(j["tried"].back()["status"], "solved");
  EXPECT_EQ(j["tried"].back()["grasp"], j["grasp"]);
  EXPECT_GT(j["timings_ms"]["filter"].get<double>(), 0);
  EXPECT_GT(j["trajectory"]["waypoint_count"].get<int>(), 2);
  // The waypoints themselves: time, joint values and stage each, as --out writes them.
  const nlohmann::json& w = j["trajectory"]["waypoints"];
  ASSERT_EQ(w.size(), j["trajectory"]["waypoint_count"].get<size_t>());
  EXPECT_EQ(w[0]["stage"], "start");
  EXPECT_EQ(w.back()["stage"], "retreat");
  EXPECT_EQ(w.back()["q"].size(), j["trajectory"]["joints"].size());
  for (size_t k = 1; k < w.size(); ++k) EXPECT_GE(w[k]["t"].get<double>(), w[k - 1]["t"].get<double>());
  EXPECT_DOUBLE_EQ(w.back()["t"].get<double>(), j["trajectory"]["motion_time_s"].get<double>());
  // Every estimate of a known object is a candidate, with its rank.
  ASSERT_FALSE(j["candidates"].empty());
  int solved = 0;
  for (const auto& c : j["candidates"]) {
    if (c["status"] == "solved") {
      ++solved;
      EXPECT_EQ(c["estimate_index"], j["estimate_index"]);
      EXPECT_GE(c["rank"].get<int>(), 0);
    }
  }
  EXPECT_EQ(solved, 1);
}

TEST_F(PlanCli, NoPlanExitsOne) {
  // The scan's only estimate lies 2 m outside the bin: skipped, named, nothing planned.
  const CliRun r = run("plan --cell " + cell() + " --scan " + (*dir_ / "unreachable").string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("no_object"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("estimate 0 (t_part) lies outside the bin"), std::string::npos) << r.out;
}

// Planned as "solved" before: into an empty bin. A cloud in the wrong units is the
// input's fault (exit 2); a scan with nothing in the bin cannot be picked from (exit 1).
TEST_F(PlanCli, ScanInTheWrongUnitsOrPlaceIsNeverPlannedOn) {
  CliRun r = run("plan --cell " + cell() + " --scan " + (*dir_ / "millimetres").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find((*dir_ / "millimetres" / "cloud.pcd").string()), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("the cloud looks like millimetres"), std::string::npos) << r.out;
  r = run("plan --cell " + cell() + " --scan " + (*dir_ / "moved").string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("no_points_in_bin"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("base_from_flange"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("chosen grasp"), std::string::npos) << r.out;
  // filter, the diagnostic, refuses the same cloud and reports the same problem.
  r = run("filter --cell " + cell() + " --scan " + (*dir_ / "millimetres").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("the cloud looks like millimetres"), std::string::npos) << r.out;
  r = run("filter --cell " + cell() + " --scan " + (*dir_ / "moved").string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("no point of the cloud lies in the bin"), std::string::npos) << r.out;
}

TEST_F(PlanCli, BadInputExitsTwoWithAClearMessage) {
  CliRun r = run("plan --cell " + cell() + " --scan " + (*dir_ / "good").string() + " --planner Nope");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("planner"), std::string::npos) << r.out;
  r = run("plan --cell " + cell() + " --scan " + (*dir_ / "missing").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("scan.yaml"), std::string::npos) << r.out;
  r = run("plan --cell " + cell() + " --scan " + (*dir_ / "good").string() + " --budget-ms -5");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--budget-ms"), std::string::npos) << r.out;
}


// --- Scans without a scan directory: a lone cloud, a map file, and the flange poses -------

const std::string kShipped = source("benchmarks/data/platform1/binpick/0000");

// The shipped scan's estimates alone, as a user would keep them next to a lone cloud.
std::string estimates_file() {
  std::ifstream in(kShipped + "/scan.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const fs::path path = testing::process_scratch_root() / "estimates.yaml";
  const size_t from = text.find("estimates:");
  const size_t to = text.find("ground_truth:");
  std::ofstream(path) << text.substr(from, to == std::string::npos ? std::string::npos : to - from);
  return path.string();
}

std::string grasp_of(const std::string& json_text) {
  const nlohmann::json j = nlohmann::json::parse(json_text);
  return j["status"].get<std::string>() + " " + j["grasp"].get<std::string>() + " " +
         std::to_string(j["estimate_index"].get<int>());
}

TEST(PlanCliFiles, ALoneCloudWithItsFlangePlansAsItsScanDirectoryDoes) {
  const std::string cell = source("robots/platform1.cell.yaml");
  const CliRun dir = run("plan --cell " + cell + " --scan " + kShipped + " --json");
  ASSERT_EQ(dir.code, 0) << dir.out;
  const std::string est = estimates_file();
  const CliRun by_name = run("plan --cell " + cell + " --cloud " + kShipped + "/cloud.pcd --scan-pose above_bin --estimates " +
                             est + " --json");
  ASSERT_EQ(by_name.code, 0) << by_name.out;
  EXPECT_EQ(grasp_of(by_name.out), grasp_of(dir.out));
  // The flange pose as `cell poses` prints it.
  const CliRun poses = run("cell poses " + cell + " --json");
  ASSERT_EQ(poses.code, 0) << poses.out;
  const nlohmann::json p = nlohmann::json::parse(poses.out);
  ASSERT_EQ(p["poses"].size(), 2u);
  EXPECT_EQ(p["poses"][1]["name"], "above_bin");
  const Scan shipped = load_scan(kShipped);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(p["poses"][1]["xyz"][a].get<double>(), shipped.base_from_flange.translation()[a], 1e-6);
  const std::string flange = p["poses"][1]["flange"];
  const CliRun by_pose =
      run("plan --cell " + cell + " --cloud " + kShipped + "/cloud.pcd --flange \"" + flange + "\" --estimates " + est + " --json");
  ASSERT_EQ(by_pose.code, 0) << by_pose.out;
  EXPECT_EQ(grasp_of(by_pose.out), grasp_of(dir.out));
}

TEST(PlanCliFiles, AnOctomapOfTheSceneReplacesTheCloud) {
  const std::string cell = source("robots/platform1.cell.yaml");
  const fs::path bt = testing::scratch_dir() / "scene.bt";
  ASSERT_EQ(run("filter --cell " + cell + " --scan " + kShipped + " --save-map " + bt.string()).code, 0);
  const std::string est = estimates_file();
  const CliRun r = run("plan --cell " + cell + " --map " + bt.string() + " --map-frame bin --estimates " + est + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(nlohmann::json::parse(r.out)["status"], "solved");
  // The map says nothing on standard error (octomap's own reader would).
  const CliRun quiet = run("plan --cell " + cell + " --map " + bt.string() + " --map-frame bin --estimates " + est);
  EXPECT_EQ(quiet.out.find("Reading binary octree"), std::string::npos) << quiet.out;
  EXPECT_EQ(quiet.out.find("done."), std::string::npos) << quiet.out;
  // The same file taken as a base-frame map lies outside the bin: bad input, named.
  const CliRun wrong = run("plan --cell " + cell + " --map " + bt.string() + " --estimates " + est);
  EXPECT_EQ(wrong.code, 2) << wrong.out;
  EXPECT_NE(wrong.out.find(bt.string()), std::string::npos) << wrong.out;
  EXPECT_NE(wrong.out.find("frame"), std::string::npos) << wrong.out;
}

TEST(PlanCliFiles, FlagsThatDoNotFitTogetherAreBadInputNamingTheFlag) {
  const std::string cell = source("robots/platform1.cell.yaml");
  const std::string cloud = kShipped + "/cloud.pcd";
  struct Case {
    std::string args, says;
  };
  const std::vector<Case> cases = {
      {"--cloud " + cloud, "--cloud: needs the flange pose"},
      {"--scan " + kShipped + " --cloud " + cloud, "--cloud: is for a scan without a directory"},
      {"--cloud " + cloud + " --flange \"0 0 0.5 1 0 0 0\" --scan-pose above_bin", "--flange: give --flange or --scan-pose"},
      {"--cloud " + cloud + " --scan-pose nowhere", "no scan pose 'nowhere' (it has: above_bin)"},
      {"--cloud " + cloud + " --flange \"0 0 nan 1 0 0 0\"", "--flange"},
      {"--scan " + cloud, "is a file, expected a scan directory"},
      {"", "give a scan"},
  };
  for (const Case& c : cases) {
    const CliRun r = run("plan --cell " + cell + " " + c.args);
    EXPECT_EQ(r.code, 2) << c.args << ": " << r.out;
    EXPECT_NE(r.out.find(c.says), std::string::npos) << c.args << ": " << r.out;
  }
}

}  // namespace
}  // namespace binpick
