// `binpick calibrate stations`, `calibrate --from-scans` and `calibrate check`, run
// in-process as a technician would run them: the JSON, the files, and clear errors for
// bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "binpick/calibration/calibration_file.h"
#include "cli/cli_runner.h"
#include "grasping/scene_util.h"
#include "support/scratch.h"

namespace binpick {
namespace {

namespace fs = std::filesystem;
using testing::run_cli;
using testing::source;

std::string temp_file(const std::string& name) {
  return (testing::process_scratch_root() / ("stations_cli_" + name)).string();
}

TEST(CalibrateStationsCli, PrintsThePlanAsJsonAndWritesTheTemplate) {
  const std::string csv = temp_file("stations.csv");
  const auto r = run_cli({"calibrate", "stations", "--cell", source("robots/platform1.cell.yaml"), "--count", "8",
                          "--pool", "300", "--seed", "2", "--json", "--out", csv});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.at("stations").size(), 8u);
  for (const auto& s : j.at("stations")) {
    EXPECT_EQ(s.at("q").size(), 6u);
    EXPECT_EQ(s.at("base_from_flange").at("xyz").size(), 3u);
    EXPECT_EQ(s.at("base_from_flange").at("quat_wxyz").size(), 4u);
  }
  for (const char* k : {"rotation_deg", "translation_mm"}) {
    ASSERT_EQ(j.at("predicted_std").at(k).size(), 3u);
    for (double v : j.at("predicted_std").at(k)) EXPECT_GT(v, 0) << k;
  }
  EXPECT_GT(j.at("tour_motion_time_s").get<double>(), 0);
  EXPECT_EQ(j.at("pool").at("drawn"), 300);
  EXPECT_EQ(j.at("written"), csv);
  // The template has one row per station, in the JSON's order.
  std::ifstream in(csv);
  std::string line;
  int rows = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("id,", 0) == 0) continue;
    EXPECT_EQ(line.substr(0, line.find(',')), j.at("stations")[static_cast<size_t>(rows)].at("id").get<std::string>());
    ++rows;
  }
  EXPECT_EQ(rows, 8);
  // Unfilled, calibrate refuses it and says which line and column is empty.
  const auto c = run_cli({"calibrate", "--poses", csv});
  EXPECT_EQ(c.code, 2);
  EXPECT_NE(c.err.find("sensor_target_x"), std::string::npos) << c.err;
  EXPECT_NE(c.err.find("empty"), std::string::npos) << c.err;
  fs::remove(csv);

  // The text report names the prediction and the tour.
  const auto t = run_cli({"calibrate", "stations", "--cell", source("robots/platform1.cell.yaml"), "--count", "8",
                          "--pool", "300", "--seed", "2"});
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_NE(t.out.find("predicted std"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("tour:"), std::string::npos) << t.out;
}

TEST(CalibrateStationsCli, BadInputIsExitTwoWithTheReason) {
  const std::string cell = source("robots/platform1.cell.yaml");
  const auto fails = [](std::vector<std::string> args, const std::string& fragment) {
    const auto r = run_cli(args);
    EXPECT_EQ(r.code, 2) << r.out << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
  };
  fails({"calibrate", "stations", "--cell", cell, "--target", "1 2 3"}, "--target");
  fails({"calibrate", "stations", "--cell", cell, "--count", "2"}, "--count");
  fails({"calibrate", "stations", "--cell", cell, "--count", "20", "--pool", "10"}, "pool");
  fails({"calibrate", "stations", "--cell", cell, "--rotation-noise-deg", "0"}, "--rotation-noise-deg");
  fails({"calibrate", "stations", "--cell", cell, "--target", "5 0 0 1 0 0 0", "--count", "4", "--pool", "50"},
        "usable views");
  fails({"calibrate", "stations", "--cell", "no/such.cell.yaml"}, "no/such.cell.yaml");
  fails({"calibrate"}, "--poses");
}

// The shipped benchmark scans were taken with the sensor where platform 1's file puts it.
const char* kScans = "benchmarks/data/platform1/binpick";

// A calibration file 2 mm and 0.3 deg off platform 1's.
std::string off_calibration() {
  SensorCalibration c = load_sensor_calibration(source("robots/platform1.calib.yaml"));
  Pose move = Pose::Identity();
  move.linear() = Eigen::AngleAxisd(0.3 * M_PI / 180, Eigen::Vector3d::UnitX()).toRotationMatrix();
  move.translation() = Eigen::Vector3d(0.002, 0, 0);
  c.sensor_pose = c.sensor_pose * move;
  const std::string path = temp_file("off.calib.yaml");
  save_sensor_calibration(c, path);
  return path;
}

TEST(CalibrateFromScansCli, SolvesTheMountFromTheBinAndReportsTheChange) {
  const std::string off = off_calibration();
  const std::string out = temp_file("scans.calib.yaml");
  const auto r = run_cli({"calibrate", "--from-scans", source(kScans), "--cell", source("robots/platform1.cell.yaml"),
                          "--previous", off, "--out", out, "--json", "--date", "2026-12-18T00:00:00Z"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("scans"), 10);
  EXPECT_EQ(j.at("scans_used"), 10);
  EXPECT_EQ(j.at("status"), "solved");
  // Started from the off file, it lands on the mount the scans were taken with.
  const SensorCalibration truth = load_sensor_calibration(source("robots/platform1.calib.yaml"));
  const SensorCalibration written = load_sensor_calibration(out);
  EXPECT_LT((written.sensor_pose.translation() - truth.sensor_pose.translation()).norm(), 2e-4);
  EXPECT_EQ(written.method, "bin-registration ceres-se3");
  EXPECT_NEAR(j.at("previous_delta").at("translation_mm").get<double>(), 2.3, 0.4);
  // One scan pose: the answer rests on the bin's pose in the cell file, and says so.
  bool says = false;
  for (const auto& w : j.at("warnings")) says = says || w.get<std::string>().find("rests") != std::string::npos;
  EXPECT_TRUE(says) << j.at("warnings");
  fs::remove(off);
  fs::remove(out);
}

TEST(CalibrateCheckCli, NoChangeIsExitZeroAMoveIsExitOne) {
  const std::string cell = source("robots/platform1.cell.yaml");
  const auto same = run_cli({"calibrate", "check", "--from-scans", source(kScans), "--cell", cell, "--previous",
                             source("robots/platform1.calib.yaml")});
  EXPECT_EQ(same.code, 0) << same.out << same.err;
  EXPECT_NE(same.out.find("no significant change"), std::string::npos) << same.out;
  const std::string off = off_calibration();
  const auto moved =
      run_cli({"calibrate", "check", "--from-scans", source(kScans), "--cell", cell, "--previous", off, "--json"});
  EXPECT_EQ(moved.code, 1) << moved.err;
  const nlohmann::json j = nlohmann::json::parse(moved.out);
  EXPECT_TRUE(j.at("moved").get<bool>());
  EXPECT_NE(j.at("sentence").get<std::string>().find("the sensor moved"), std::string::npos) << j.at("sentence");
  fs::remove(off);
}

TEST(CalibrateFromScansCli, BadInputIsExitTwoWithTheReason) {
  const std::string cell = source("robots/platform1.cell.yaml");
  const auto fails = [](std::vector<std::string> args, const std::string& fragment) {
    const auto r = run_cli(args);
    EXPECT_EQ(r.code, 2) << r.out << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
  };
  fails({"calibrate", "--from-scans", source(kScans)}, "--cell");
  fails({"calibrate", "--from-scans", "no/such/scans", "--cell", cell}, "no/such/scans");
  fails({"calibrate", "--from-scans", source(kScans), "--cell", cell, "--poses", "p.csv"}, "not both");
  fails({"calibrate", "--from-scans", source(kScans), "--cell", cell, "--mount", "fixed"}, "hand-mounted");
  fails({"calibrate", "check", "--from-scans", source(kScans), "--cell", cell}, "--previous");
  fails({"calibrate", "check", "--from-scans", source(kScans), "--cell", cell, "--previous", "no/such.calib.yaml"},
        "no/such.calib.yaml");
}

}  // namespace
}  // namespace binpick
