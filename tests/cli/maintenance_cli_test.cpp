// `binpick maintenance` and `binpick experiment --miscalibrate`, run in-process as a user
// would run them.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "binpick/calibration/calibration_file.h"
#include "binpick/calibration/pose_log.h"
#include "cli/cli_runner.h"
#include "grasping/scene_util.h"
#include "support/scratch.h"

namespace binpick {
namespace {

namespace fs = std::filesystem;
using testing::run_cli;
using testing::source;

// A scratch folder per process (ctest runs tests of this file in parallel).
fs::path scratch(const std::string& name) {
  const fs::path dir = testing::process_scratch_root() / "maintenance_cli" / name;
  fs::remove_all(dir);
  fs::create_directories(dir.parent_path());
  return dir;
}

TEST(MaintenanceCli, RunsTheStoryAndWritesFilesCalibrateReads) {
  const fs::path out = scratch("story");
  const auto r = run_cli({"maintenance", "--cell", source("robots/platform1.cell.yaml"), "--miscalibrate",
                          "5,-4,0,1.5,1,0", "--attempts", "12", "--stations", "12", "--seed", "3", "--out",
                          out.string(), "--date", "2026-12-13T00:00:00Z", "--json", "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* phase : {"before", "moved", "recalibrated"}) {
    SCOPED_TRACE(phase);
    ASSERT_TRUE(j.contains(phase));
    EXPECT_GE(j[phase]["trials"].get<int>(), 12);
    const double p = j[phase]["p_hat"].get<double>();
    EXPECT_LE(j[phase]["ci95"][0].get<double>(), p);
    EXPECT_GE(j[phase]["ci95"][1].get<double>(), p);
    EXPECT_TRUE(j["failure_reasons"].contains(phase));
  }
  EXPECT_EQ(j["attempts_per_phase"], 12);
  EXPECT_EQ(j["sensor_move"]["shift_mm"][0], 5.0);
  EXPECT_EQ(j["sensor_move"]["tilt_deg"][0], 1.5);
  EXPECT_NEAR(j["file_error"]["translation_mm"].get<double>(), std::sqrt(41.0), 1e-9);
  EXPECT_EQ(j["calibration"]["status"], "solved");
  EXPECT_EQ(j["calibration"]["stations"], 12);
  EXPECT_LT(j["calibration"]["error"]["translation_mm"].get<double>(), 1.0);
  EXPECT_LT(j["calibration"]["error"]["rotation_deg"].get<double>(), 0.2);
  for (const char* k : {"drop", "recovery", "residual", "timings", "wall_s"}) EXPECT_TRUE(j.contains(k)) << k;

  // The pose log is what `binpick calibrate` reads; solving it again gives the same mount.
  const std::string poses = j["poses"].get<std::string>();
  const std::string calib = j["calibration_file"].get<std::string>();
  EXPECT_EQ(read_pose_log(poses).samples.size(), 12u);
  const SensorCalibration written = load_sensor_calibration(calib);
  const auto c = run_cli({"calibrate", "--poses", poses, "--json"});
  ASSERT_EQ(c.code, 0) << c.err;
  const nlohmann::json cj = nlohmann::json::parse(c.out);
  const auto& xyz = cj["sensor_in_flange"]["xyz"];
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(xyz[k].get<double>(), written.sensor_pose.translation()(k), 2e-4) << k;

  // The text form prints the three phases.
  const auto t = run_cli({"maintenance", "--cell", source("robots/platform1.cell.yaml"), "--miscalibrate",
                          "0,0,0,0,0,0", "--attempts", "4", "--stations", "8", "--out", scratch("text").string(),
                          "--quiet"});
  ASSERT_EQ(t.code, 0) << t.err;
  for (const char* s : {"before", "moved", "recalibrated", "calibration routine", "pose log"}) {
    EXPECT_NE(t.out.find(s), std::string::npos) << s << "\n" << t.out;
  }
}

TEST(MaintenanceCli, RecalibratesFromProductionScansWithoutATarget) {
  const fs::path out = scratch("scans");
  const auto r = run_cli({"maintenance", "--cell", source("robots/platform1.cell.yaml"), "--miscalibrate",
                          "3,-2,1,0.5,0.5,0.3", "--attempts", "12", "--method", "scans", "--scans", "20",
                          "--watch-scans", "15", "--seed", "4", "--out", out.string(), "--json", "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["calibration"]["method"], "scans");
  EXPECT_EQ(j["calibration"]["status"], "solved");
  EXPECT_EQ(j["calibration"]["scans"], 20);
  EXPECT_GE(j["calibration"]["scans_used"].get<int>(), 18);
  EXPECT_LT(j["calibration"]["error"]["translation_mm"].get<double>(), 1.0);
  EXPECT_LT(j["calibration"]["error"]["rotation_deg"].get<double>(), 0.1);
  // The watch saw the unmoved sensor quietly, then flagged the move within 20 scans.
  EXPECT_EQ(j["drift_watch"]["quiet_scans"], 15);
  EXPECT_EQ(j["drift_watch"]["false_alarms"], 0);
  const int flagged = j["drift_watch"]["flagged_after_scans"].get<int>();
  EXPECT_GE(flagged, 1);
  EXPECT_LE(flagged, 20);
  EXPECT_FALSE(j.contains("poses"));  // no pose log without the routine
  EXPECT_TRUE(fs::exists(j["calibration_file"].get<std::string>()));
}

TEST(MaintenanceCli, ExperimentTakesAMiscalibration) {
  const auto r = run_cli({"experiment", "--cell", source("robots/platform1.cell.yaml"), "--miscalibrate",
                          "2,0,0,0,0.5,0", "--baseline-attempts", "4", "--ab-attempts", "6", "--seed", "2", "--json",
                          "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["sensor_move"]["shift_mm"][0], 2.0);
  EXPECT_EQ(j["sensor_move"]["tilt_deg"][1], 0.5);
}

TEST(MaintenanceCli, BadFlagsAreInputErrors) {
  const std::string cell = source("robots/platform1.cell.yaml");
  const std::string out = scratch("bad").string();
  auto fails = [&](std::vector<std::string> args, const std::string& needle) {
    const auto r = run_cli(args);
    EXPECT_NE(r.code, 0) << args[0];
    EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
  };
  fails({"maintenance", "--cell", cell, "--miscalibrate", "1,2", "--out", out}, "--miscalibrate");
  fails({"maintenance", "--cell", cell, "--miscalibrate", "1,2,3,4,5,x", "--out", out}, "six numbers");
  fails({"maintenance", "--cell", cell, "--out", out}, "--miscalibrate");
  fails({"maintenance", "--cell", cell, "--miscalibrate", "1,0,0,0,0,0", "--attempts", "0", "--out", out},
        "--attempts");
  fails({"maintenance", "--cell", cell, "--miscalibrate", "1,0,0,0,0,0", "--outliers", "0.9", "--out", out},
        "outlier_fraction");
  fails({"maintenance", "--cell", cell, "--miscalibrate", "1,0,0,0,0,0", "--noise-mm", "-1", "--out", out},
        "translation_noise_mm");
  fails({"experiment", "--cell", cell, "--miscalibrate", "0,0,0,90,0,0"}, "30 degrees");
}

}  // namespace
}  // namespace binpick
