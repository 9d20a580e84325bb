// Calibration from production scans: the simulated cell's scans of real piles, taken
// with a moved sensor, registered against the bin of the cell file.
#include "binpick/scene/scan_calibration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "binpick/core/error.h"
#include "binpick/grasping/robot_bodies.h"
#include "binpick/planning/calibration_stations.h"
#include "binpick/sim/pile_simulator.h"
#include "binpick/sim/simulated_scanner.h"
#include "sim/sim_test_util.h"

namespace binpick {
namespace {

using testing::platform1;
using testing::t_part;

constexpr double kDeg = M_PI / 180.0;

double translation_mm(const Pose& a, const Pose& b) { return (a.translation() - b.translation()).norm() * 1e3; }
double rotation_deg(const Pose& a, const Pose& b) {
  return Eigen::AngleAxisd(a.rotation().transpose() * b.rotation()).angle() / kDeg;
}

// The file's mount moved by a few mm and most of a degree (the maintenance story's size).
Pose moved_mount(const Cell& cell, double scale = 1.0) {
  Pose move = Pose::Identity();
  move.linear() = (Eigen::AngleAxisd(scale * 0.5 * kDeg, Eigen::Vector3d::UnitX()) *
                   Eigen::AngleAxisd(scale * 0.5 * kDeg, Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(scale * 0.3 * kDeg, Eigen::Vector3d::UnitZ()))
                      .toRotationMatrix();
  move.translation() = scale * Eigen::Vector3d(0.003, -0.002, 0.001);
  return cell.sensor.calibration.sensor_pose * move;
}

// `count` production scans of one pile, a part picked between scans.
struct ScanRun {
  std::vector<Scan> scans;
  std::vector<std::string> ids;
  std::vector<Pose> true_base_from_sensor;
};

ScanRun production_scans(const Cell& cell, const Pose& true_mount, int count, std::uint64_t seed,
                         const ObjectModel& part = t_part()) {
  PileOptions po;
  po.part_count = 12;
  PileSimulator pile(cell, {&part}, po, seed);
  pile.fill();
  ScannerOptions so;
  so.downsample = 2;
  so.true_flange_from_sensor = true_mount;
  const SimulatedScanner scanner(cell, so);
  std::mt19937_64 rng(seed);
  ScanRun run;
  for (int k = 0; k < count; ++k) {
    SimulatedScan s = scanner.scan(pile, rng);
    run.true_base_from_sensor.push_back(s.base_from_sensor);
    run.scans.push_back(std::move(s.scan));
    run.ids.push_back("scan" + std::to_string(k));
    pile.remove(pile.parts().front().id);
  }
  return run;
}

TEST(BinRegistration, FindsTheTrueSensorPoseFromTheFilesGuess) {
  const Cell& cell = platform1();
  const Pose truth = moved_mount(cell);
  const ScanRun run = production_scans(cell, truth, 3, 5);
  for (size_t k = 0; k < run.scans.size(); ++k) {
    SCOPED_TRACE(k);
    const Pose guess = run.scans[k].base_from_flange * cell.sensor.calibration.sensor_pose;
    ASSERT_GT(translation_mm(guess, run.true_base_from_sensor[k]), 3.0);
    const BinRegistration r = register_bin(run.scans[k].cloud, cell.bin, cell.static_geometry, guess);
    ASSERT_TRUE(r.ok) << r.message;
    EXPECT_LT(translation_mm(r.base_from_sensor, run.true_base_from_sensor[k]), 0.5);
    EXPECT_LT(rotation_deg(r.base_from_sensor, run.true_base_from_sensor[k]), 0.05);
    EXPECT_TRUE(r.sensor_from_bin.isApprox(r.base_from_sensor.inverse() * cell.bin.base_from_bin, 1e-9));
    EXPECT_GE(r.points_used, BinRegistrationOptions{}.min_points);
    EXPECT_TRUE(r.unobservable.empty());
    EXPECT_GT(r.covariance.diagonal().minCoeff(), 0);
  }
}

TEST(ScanCalibration, TwentyScansRecoverTheMovedMount) {
  const Cell& cell = platform1();
  const Pose truth = moved_mount(cell);
  const ScanRun run = production_scans(cell, truth, 20, 6);
  const ScanCalibrationResult r =
      calibrate_from_scans(run.scans, run.ids, cell.bin, cell.static_geometry, cell.sensor.calibration.sensor_pose);
  ASSERT_EQ(r.calibration.status, HandEyeStatus::Solved) << r.calibration.message;
  EXPECT_EQ(r.scans, 20);
  EXPECT_EQ(r.scans_used, 20);
  EXPECT_LT(translation_mm(r.calibration.sensor_pose, truth), 1.0);
  EXPECT_LT(rotation_deg(r.calibration.sensor_pose, truth), 0.1);
  // One scan pose: the mount rests on the bin of the cell file, and the result says so.
  bool says = false;
  for (const std::string& w : r.calibration.warnings) says = says || w.find("rests") != std::string::npos;
  EXPECT_TRUE(says);
}

TEST(ScanCalibration, PlatformTwosFarSensorAndThickWallsToo) {
  // Platform 2 scans from about 1 m: the same move puts the bin some 17 mm off at the
  // start, more than half its walls' thickness, so a match that did not cull the faces
  // the sensor cannot see would pull the inner faces' points onto the outer ones.
  const Cell& cell = testing::platform2();
  const Pose truth = moved_mount(cell);
  const ScanRun run = production_scans(cell, truth, 10, 13, testing::bent_sheet());
  const ScanCalibrationResult r =
      calibrate_from_scans(run.scans, run.ids, cell.bin, cell.static_geometry, cell.sensor.calibration.sensor_pose);
  ASSERT_EQ(r.calibration.status, HandEyeStatus::Solved) << r.calibration.message;
  EXPECT_EQ(r.scans_used, 10);
  EXPECT_TRUE(r.calibration.outlier_ids.empty());
  EXPECT_LT(translation_mm(r.calibration.sensor_pose, truth), 1.0);
  EXPECT_LT(rotation_deg(r.calibration.sensor_pose, truth), 0.1);
}

TEST(ScanCalibration, ScansThatDoNotShowTheBinAreSkippedWithTheReason) {
  const Cell& cell = platform1();
  ScanRun run = production_scans(cell, cell.sensor.calibration.sensor_pose, 2, 7);
  // A cloud in millimetres instead of metres: nothing lies near the bin.
  for (Eigen::Vector3f& p : run.scans[1].cloud.points) p *= 1000.0f;
  const ScanCalibrationResult r =
      calibrate_from_scans(run.scans, run.ids, cell.bin, cell.static_geometry, cell.sensor.calibration.sensor_pose);
  ASSERT_EQ(r.skipped.size(), 1u);
  EXPECT_EQ(r.skipped[0].id, "scan1");
  EXPECT_NE(r.skipped[0].reason.find("points near the bin"), std::string::npos) << r.skipped[0].reason;
  EXPECT_EQ(r.scans_used, 1);
  // With no scan left there is nothing to solve.
  const ScanCalibrationResult none = calibrate_from_scans({run.scans[1]}, {"mm"}, cell.bin, cell.static_geometry,
                                                          cell.sensor.calibration.sensor_pose);
  EXPECT_EQ(none.calibration.status, HandEyeStatus::TooFewPoses);
  EXPECT_THROW(calibrate_from_scans(run.scans, {"one"}, cell.bin, cell.static_geometry,
                                    cell.sensor.calibration.sensor_pose),
               InputError);
}

TEST(ScanCalibration, ScansFromSeveralOrientationsSeparateTheMountFromTheBinsPlacement) {
  // The bin stands 2 mm and 0.15 deg from where the cell file says. Scans from one scan
  // pose put that error into the mount; scans from stations around the bin (tilted
  // views) tell the two apart, and the bin's pose comes out of the fit too.
  const Cell& truth_cell = platform1();
  Cell file_cell = truth_cell;
  Pose bin_error = Pose::Identity();
  bin_error.linear() = Eigen::AngleAxisd(0.15 * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  bin_error.translation() = Eigen::Vector3d(0.002, 0, 0);
  file_cell.bin.base_from_bin = truth_cell.bin.base_from_bin * bin_error;
  const Pose mount = truth_cell.sensor.calibration.sensor_pose;

  PileOptions po;
  po.part_count = 6;
  PileSimulator pile(truth_cell, {&t_part()}, po, 12);
  pile.fill();
  ScannerOptions so;
  so.downsample = 2;
  const SimulatedScanner scanner(truth_cell, so);
  std::mt19937_64 rng(12);
  StationOptions st;
  st.count = 12;
  st.pool = 400;
  st.max_tilt_deg = 25;
  const RobotBodies robot(truth_cell);
  const StationPlan stations = plan_calibration_stations(truth_cell, robot, st);
  std::vector<Scan> scans;
  std::vector<std::string> ids;
  for (const Station& s : stations.stations) {
    scans.push_back(scanner.scan(pile.parts(), s.joints, rng).scan);
    ids.push_back(s.id);
  }
  ScanCalibrationOptions o;
  o.bin_translation_std_mm = 5;  // a loose prior: the data must decide
  o.bin_rotation_std_deg = 0.5;
  const ScanCalibrationResult r = calibrate_from_scans(scans, ids, file_cell.bin, file_cell.static_geometry, mount, o);
  ASSERT_EQ(r.calibration.status, HandEyeStatus::Solved) << r.calibration.message;
  EXPECT_GE(r.scans_used, 8) << (r.skipped.empty() ? "" : r.skipped.front().reason);
  EXPECT_LT(translation_mm(r.calibration.sensor_pose, mount), 0.5);
  EXPECT_LT(rotation_deg(r.calibration.sensor_pose, mount), 0.05);
  EXPECT_LT(translation_mm(r.calibration.target_pose, truth_cell.bin.base_from_bin), 0.5);
  for (const std::string& w : r.calibration.warnings) EXPECT_EQ(w.find("rests"), std::string::npos) << w;

  // As many scans from the first station alone: the file's bin error goes into the
  // mount, and the result says it rests on the file.
  std::vector<Scan> one;
  for (size_t k = 0; k < scans.size(); ++k) {
    one.push_back(scanner.scan(pile.parts(), stations.stations.front().joints, rng).scan);
    pile.remove(pile.parts().front().id);
  }
  const ScanCalibrationResult single =
      calibrate_from_scans(one, ids, file_cell.bin, file_cell.static_geometry, mount, o);
  ASSERT_EQ(single.calibration.status, HandEyeStatus::Solved) << single.calibration.message;
  bool rests = false;
  for (const std::string& w : single.calibration.warnings) rests = rests || w.find("rests") != std::string::npos;
  EXPECT_TRUE(rests);
  EXPECT_GT(translation_mm(single.calibration.sensor_pose, mount), translation_mm(r.calibration.sensor_pose, mount));
}

// A small move: 1 mm and 0.2 deg (the drift watch's goal).
Pose small_move(const Cell& cell) {
  Pose move = Pose::Identity();
  move.linear() = Eigen::AngleAxisd(0.2 * kDeg, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  move.translation() = Eigen::Vector3d(0.6, -0.6, 0.529).normalized() * 0.001;
  return cell.sensor.calibration.sensor_pose * move;
}

TEST(DriftWatch, NoAlarmOnAnUnmovedSensorThenAMillimetreMoveIsFlaggedWithinTwentyScans) {
  const Cell& cell = platform1();
  PileOptions po;
  po.part_count = 12;
  PileSimulator pile(cell, {&t_part()}, po, 8);
  pile.fill();
  ScannerOptions so;
  so.downsample = 2;
  const SimulatedScanner unmoved(cell, so);
  so.true_flange_from_sensor = small_move(cell);
  const SimulatedScanner moved(cell, so);
  std::mt19937_64 rng(8);
  DriftWatch watch(cell.bin, cell.static_geometry, cell.sensor.calibration.sensor_pose);
  int checks = 0;
  const int quiet_scans = 300;
  for (int k = 0; k < quiet_scans; ++k) {
    const DriftCheck c = watch.add(unmoved.scan(pile, rng).scan, std::to_string(k));
    checks += c.checked ? 1 : 0;
    ASSERT_FALSE(c.moved) << "false alarm at scan " << k << ": " << c.sentence;
    pile.remove(pile.parts().front().id);
  }
  EXPECT_EQ(checks, quiet_scans - DriftWatchOptions{}.window + 1);
  int flagged_after = -1;
  DriftCheck last;
  for (int k = 0; k < 20 && flagged_after < 0; ++k) {
    last = watch.add(moved.scan(pile, rng).scan, "moved" + std::to_string(k));
    if (last.moved) flagged_after = k + 1;
    pile.remove(pile.parts().front().id);
  }
  ASSERT_GT(flagged_after, 0) << last.sentence;
  EXPECT_NE(last.sentence.find("the sensor moved"), std::string::npos) << last.sentence;
  EXPECT_EQ(last.scans_skipped, 0);
}

TEST(DriftWatch, OneCheckOverScansMeasuresTheMove) {
  const Cell& cell = platform1();
  const Pose truth = small_move(cell);
  const ScanRun run = production_scans(cell, truth, 20, 9);
  const DriftCheck c = check_drift(run.scans, run.ids, cell.bin, cell.static_geometry, cell.sensor.calibration.sensor_pose);
  ASSERT_TRUE(c.checked);
  EXPECT_TRUE(c.moved) << c.sentence;
  EXPECT_NEAR(c.delta.translation_mm, 1.0, 0.2);
  EXPECT_NEAR(c.delta.rotation_deg, 0.2, 0.03);
  EXPECT_LT(translation_mm(c.flange_from_sensor, truth), 0.2);
  // Against the true mount: no change.
  const DriftCheck same = check_drift(run.scans, run.ids, cell.bin, cell.static_geometry, truth);
  EXPECT_FALSE(same.moved) << same.sentence;
  // A sensor moved beyond the registration's reach (8 cm against a 2 cm gate) is flagged
  // too: most scans do not register, or those that do disagree (what it says of the size
  // of the move is not a measurement).
  Pose far = cell.sensor.calibration.sensor_pose;
  far.translation().x() += 0.08;
  const DriftCheck lost = check_drift(run.scans, run.ids, cell.bin, cell.static_geometry, far);
  EXPECT_TRUE(lost.moved) << lost.sentence << " skipped " << lost.scans_skipped;
  EXPECT_TRUE(lost.sentence.find("beyond") != std::string::npos ||
              lost.sentence.find("do not fit one mount") != std::string::npos || lost.delta.translation_mm > 5)
      << lost.sentence << " (" << lost.scans_skipped << " skipped)";
}

}  // namespace
}  // namespace binpick
