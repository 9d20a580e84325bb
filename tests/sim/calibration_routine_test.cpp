// The simulated calibration routine: reachable stations on the cell's robot, a pose log
// the calibration layer reads and solves back to the true mount.
#include "binpick/sim/calibration_routine.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "binpick/calibration/calibrate_command.h"
#include "binpick/calibration/calibration_file.h"
#include "binpick/calibration/hand_eye.h"
#include "binpick/calibration/pose_log.h"
#include "binpick/core/error.h"
#include "sim/sim_test_util.h"
#include "support/scratch.h"

namespace binpick {
namespace {

using testing::platform1;

constexpr double kDeg = M_PI / 180.0;

// The sensor after a maintenance: the file's mount moved by a few mm and a degree.
Pose moved_mount(const Cell& cell) {
  Pose move = Pose::Identity();
  move.linear() = (Eigen::AngleAxisd(0.8 * kDeg, Eigen::Vector3d::UnitX()) *
                   Eigen::AngleAxisd(-0.6 * kDeg, Eigen::Vector3d::UnitY()))
                      .toRotationMatrix();
  move.translation() = Eigen::Vector3d(0.004, -0.002, 0.001);
  return cell.sensor.calibration.sensor_pose * move;
}

double translation_error_mm(const Pose& a, const Pose& b) { return (a.translation() - b.translation()).norm() * 1e3; }
double rotation_error_deg(const Pose& a, const Pose& b) {
  return Eigen::AngleAxisd(a.rotation().transpose() * b.rotation()).angle() / kDeg;
}

std::string temp_path(const std::string& name) {
  return (testing::process_scratch_root() / ("routine_" + name)).string();
}

HandEyeOptions solver_for(const CalibrationRoutineOptions& o) {
  HandEyeOptions h;
  // The stated noise: the measurement's plus the flange error's swing at the distance.
  const double r = std::max(0.01, std::hypot(o.rotation_noise_deg, o.robot_rotation_noise_deg));
  const double t = std::max(0.05, std::hypot(o.translation_noise_mm, o.robot_translation_noise_mm,
                                             o.robot_rotation_noise_deg * kDeg * o.max_distance_m * 1e3));
  h.rotation_noise_deg = Eigen::Vector3d::Constant(r);
  h.translation_noise_mm = Eigen::Vector3d::Constant(t);
  return h;
}

TEST(CalibrationRoutine, StationsAreReachableAndTheLogIsWhatTheRobotDid) {
  const Cell& cell = platform1();
  const Pose truth = moved_mount(cell);
  CalibrationRoutineOptions o;
  o.stations = 16;
  o.seed = 5;
  o.rotation_noise_deg = o.translation_noise_mm = o.robot_rotation_noise_deg = o.robot_translation_noise_mm = 0;
  const CalibrationRoutineResult r = run_calibration_routine(cell, truth, o);
  ASSERT_EQ(r.stations.size(), 16u);
  ASSERT_EQ(r.samples.size(), 16u);
  EXPECT_GE(r.candidates, 16);
  EXPECT_TRUE(r.base_from_target.isApprox(default_calibration_target(cell)));
  const double rim_z = (cell.bin.base_from_bin * Eigen::Vector3d(0, 0, cell.bin.inner_size.z())).z();
  double max_tilt_deg = 0;
  for (size_t i = 0; i < r.stations.size(); ++i) {
    const CalibrationStation& s = r.stations[i];
    SCOPED_TRACE(s.id);
    ASSERT_EQ(s.joints.size(), cell.robot->dof());
    EXPECT_TRUE(cell.robot->within_limits(s.joints));
    // The logged flange pose is fk of the configuration (noise-free here).
    const Pose fk = cell.base_from_flange(s.joints);
    EXPECT_LT(translation_error_mm(fk, r.samples[i].base_from_flange), 1e-6);
    EXPECT_LT(rotation_error_deg(fk, r.samples[i].base_from_flange), 1e-6);
    // The measured target is the true target seen by the true sensor at that configuration.
    const Pose expected = (fk * truth).inverse() * r.base_from_target;
    EXPECT_LT(translation_error_mm(expected, r.samples[i].sensor_from_target), 1e-6);
    EXPECT_LT(rotation_error_deg(expected, r.samples[i].sensor_from_target), 1e-6);
    // In the working range, above the bin.
    const double z = r.samples[i].sensor_from_target.translation().z();
    EXPECT_GE(z, cell.sensor.min_range);
    EXPECT_LE(z, cell.sensor.max_range);
    EXPECT_GT((fk * truth).translation().z(), rim_z);
    EXPECT_EQ(r.samples[i].id, s.id);
    // The sensor's viewing axis against the target's normal (pointing down at it).
    const Eigen::Vector3d view = (fk * truth).rotation().col(2);
    max_tilt_deg = std::max(max_tilt_deg, std::acos(std::min(1.0, -view.dot(r.base_from_target.rotation().col(2)))) / kDeg);
  }
  // Tilted stations (the problem is well posed), within the asked-for tilts.
  EXPECT_GT(max_tilt_deg, 5.0);
  EXPECT_LT(max_tilt_deg, std::sqrt(2.0) * o.max_tilt_deg + 1e-6);
  // Noise-free: the solver recovers the true mount exactly (oracle).
  const HandEyeResult h = calibrate_hand_eye(r.samples, SensorMount::Hand, solver_for(o));
  ASSERT_EQ(h.status, HandEyeStatus::Solved) << h.message;
  EXPECT_LT(translation_error_mm(h.sensor_pose, truth), 1e-4);
  EXPECT_LT(rotation_error_deg(h.sensor_pose, truth), 1e-5);
  EXPECT_LT(translation_error_mm(h.target_pose, r.base_from_target), 1e-4);
}

TEST(CalibrationRoutine, ItsCsvIsReadByCalibrateAndRecoversTheMountWithinTheNoise) {
  const Cell& cell = platform1();
  const Pose truth = moved_mount(cell);
  CalibrationRoutineOptions o;
  o.stations = 24;
  o.seed = 11;
  o.translation_noise_mm = 0.3;
  o.rotation_noise_deg = 0.05;
  o.robot_translation_noise_mm = 0.1;
  o.robot_rotation_noise_deg = 0.01;
  const CalibrationRoutineResult r = run_calibration_routine(cell, truth, o);
  const std::string csv = temp_path("poses.csv");
  write_pose_log(r.samples, csv);
  const PoseLog log = read_pose_log(csv);
  ASSERT_EQ(log.samples.size(), r.samples.size());
  EXPECT_TRUE(log.warnings.empty());

  const HandEyeResult h = calibrate_hand_eye(log.samples, SensorMount::Hand, solver_for(o));
  ASSERT_EQ(h.status, HandEyeStatus::Solved) << h.message;
  // The error lies within 4.5 standard deviations of the solver's covariance (itself
  // from the stated noise; 4.5 is about the 99.9% point of a chi with 3 degrees of
  // freedom), and that covariance is what this much noise over 24 stations gives.
  const double t_err = translation_error_mm(h.sensor_pose, truth);
  const double r_err = rotation_error_deg(h.sensor_pose, truth);
  EXPECT_LT(t_err, 4.5 * h.translation_std_mm.norm()) << "std " << h.translation_std_mm.transpose();
  EXPECT_LT(r_err, 4.5 * h.rotation_std_deg.norm()) << "std " << h.rotation_std_deg.transpose();
  EXPECT_LT(h.translation_std_mm.maxCoeff(), 2.0 * o.translation_noise_mm);
  EXPECT_LT(h.rotation_std_deg.maxCoeff(), 2.0 * o.rotation_noise_deg);
  // Far better than the file the cell had before the routine.
  EXPECT_LT(t_err, 0.25 * translation_error_mm(cell.sensor.calibration.sensor_pose, truth));
  EXPECT_LT(r_err, 0.25 * rotation_error_deg(cell.sensor.calibration.sensor_pose, truth));

  // `binpick calibrate` reads the same file unchanged and writes the new mount.
  CalibrateCommandOptions c;
  c.poses_path = csv;
  c.out_path = temp_path("new.calib.yaml");
  c.solver = solver_for(o);
  c.date = "2026-12-13T00:00:00Z";
  std::ostringstream out, err;
  ASSERT_EQ(run_calibrate(c, out, err), 0) << err.str();
  const SensorCalibration written = load_sensor_calibration(c.out_path);
  EXPECT_LT(translation_error_mm(written.sensor_pose, h.sensor_pose), 1e-3);
  std::filesystem::remove(csv);
  std::filesystem::remove(c.out_path);
}

TEST(CalibrationRoutine, OutliersAreLoggedAndFlagged) {
  const Cell& cell = platform1();
  const Pose truth = moved_mount(cell);
  CalibrationRoutineOptions o;
  o.stations = 30;
  o.seed = 3;
  o.outlier_fraction = 0.15;
  const CalibrationRoutineResult r = run_calibration_routine(cell, truth, o);
  ASSERT_FALSE(r.outlier_ids.empty());
  int marked = 0;
  for (const CalibrationStation& s : r.stations) marked += s.outlier ? 1 : 0;
  EXPECT_EQ(marked, static_cast<int>(r.outlier_ids.size()));
  HandEyeOptions h_opt = solver_for(o);
  h_opt.refit_without_outliers = true;
  const HandEyeResult h = calibrate_hand_eye(r.samples, SensorMount::Hand, h_opt);
  ASSERT_EQ(h.status, HandEyeStatus::Solved) << h.message;
  for (const std::string& id : r.outlier_ids) {
    EXPECT_NE(std::find(h.outlier_ids.begin(), h.outlier_ids.end(), id), h.outlier_ids.end()) << id;
  }
  EXPECT_LT(translation_error_mm(h.sensor_pose, truth), 4.5 * h.translation_std_mm.norm());
  EXPECT_LT(rotation_error_deg(h.sensor_pose, truth), 4.5 * h.rotation_std_deg.norm());
}

TEST(CalibrationRoutine, UnreachableCandidatesAreSkipped) {
  // A target at the edge of the arm's reach with steep tilts: some candidates fail IK.
  const Cell& cell = platform1();
  CalibrationRoutineOptions o;
  o.stations = 8;
  o.seed = 2;
  o.max_tilt_deg = 40;
  o.max_yaw_deg = 120;
  Pose target = default_calibration_target(cell);
  target.translation() += Eigen::Vector3d(0.12, 0.08, 0);
  o.base_from_target = target;
  const CalibrationRoutineResult r = run_calibration_routine(cell, moved_mount(cell), o);
  EXPECT_GT(r.candidates, o.stations);
  for (const CalibrationStation& s : r.stations) EXPECT_TRUE(cell.robot->within_limits(s.joints)) << s.id;

  // Out of reach altogether: an InputError naming the counts.
  target.translation() = Eigen::Vector3d(2.5, 0, 0);
  o.base_from_target = target;
  o.max_candidates = 50;
  try {
    run_calibration_routine(cell, moved_mount(cell), o);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("only 0 usable views of 50 drawn for 8 stations"), std::string::npos) << e.what();
  }
}

TEST(CalibrationRoutine, PlannedStationsBeatRandomOnesAsPredicted) {
  // The same pool (seed), count and noise; the stations chosen by the design or at
  // random among the usable views. The achieved standard deviations (from the noisy
  // logs) follow the prediction, and so do the actual errors, pooled over the seeds.
  const Cell& cell = platform1();
  const Pose truth = moved_mount(cell);
  double std_planned = 0, std_random = 0, err_planned = 0, err_random = 0;
  for (std::uint64_t seed : {31, 32, 33, 34}) {
    SCOPED_TRACE(seed);
    CalibrationRoutineOptions o;
    o.stations = 20;
    o.seed = seed;
    o.max_candidates = 1000;
    const CalibrationRoutineResult planned = run_calibration_routine(cell, truth, o);
    o.selection = StationSelection::kRandom;
    const CalibrationRoutineResult random = run_calibration_routine(cell, truth, o);
    ASSERT_TRUE(planned.predicted.observable);
    ASSERT_TRUE(random.predicted.observable);
    EXPECT_LT(planned.predicted.translation_std_mm.norm(), random.predicted.translation_std_mm.norm());
    const HandEyeResult hp = calibrate_hand_eye(planned.samples, SensorMount::Hand, solver_for(o));
    const HandEyeResult hr = calibrate_hand_eye(random.samples, SensorMount::Hand, solver_for(o));
    ASSERT_EQ(hp.status, HandEyeStatus::Solved) << hp.message;
    ASSERT_EQ(hr.status, HandEyeStatus::Solved) << hr.message;
    std_planned += hp.translation_std_mm.norm();
    std_random += hr.translation_std_mm.norm();
    err_planned += std::pow(translation_error_mm(hp.sensor_pose, truth), 2);
    err_random += std::pow(translation_error_mm(hr.sensor_pose, truth), 2);
  }
  EXPECT_LT(1.15 * std_planned, std_random);
  EXPECT_LT(err_planned, err_random);
}

TEST(CalibrationRoutine, PlatformTwosLongerRangeClipsTheDistances) {
  // Platform 2's sensor works from 0.50 m: the default 0.40 to 0.60 m become 0.50 to 0.60.
  const Cell& cell = testing::platform2();
  CalibrationRoutineOptions o;
  o.stations = 8;
  o.seed = 4;
  o.rotation_noise_deg = o.translation_noise_mm = o.robot_rotation_noise_deg = o.robot_translation_noise_mm = 0;
  const CalibrationRoutineResult r = run_calibration_routine(cell, cell.sensor.calibration.sensor_pose, o);
  ASSERT_EQ(r.stations.size(), 8u);
  for (const PoseSample& s : r.samples) {
    EXPECT_GE(s.sensor_from_target.translation().z(), cell.sensor.min_range) << s.id;
    EXPECT_LE(s.sensor_from_target.translation().z(), o.max_distance_m + o.max_jitter_m) << s.id;
  }
  const HandEyeResult h = calibrate_hand_eye(r.samples, SensorMount::Hand, solver_for(o));
  ASSERT_EQ(h.status, HandEyeStatus::Solved) << h.message;
  EXPECT_LT(translation_error_mm(h.sensor_pose, cell.sensor.calibration.sensor_pose), 1e-3);
}

TEST(CalibrationRoutine, SameSeedSameLogOtherSeedOtherLog) {
  const Cell& cell = platform1();
  CalibrationRoutineOptions o;
  o.stations = 10;
  o.seed = 9;
  o.outlier_fraction = 0.1;
  const CalibrationRoutineResult a = run_calibration_routine(cell, moved_mount(cell), o);
  const CalibrationRoutineResult b = run_calibration_routine(cell, moved_mount(cell), o);
  EXPECT_EQ(format_pose_log(a.samples), format_pose_log(b.samples));
  EXPECT_EQ(a.outlier_ids, b.outlier_ids);
  o.seed = 10;
  const CalibrationRoutineResult c = run_calibration_routine(cell, moved_mount(cell), o);
  EXPECT_NE(format_pose_log(a.samples), format_pose_log(c.samples));
}

TEST(CalibrationRoutine, BadOptionsAreInputErrors) {
  const Cell& cell = platform1();
  const Pose truth = cell.sensor.calibration.sensor_pose;
  auto throws = [&](auto&& edit) {
    CalibrationRoutineOptions o;
    edit(o);
    EXPECT_THROW(run_calibration_routine(cell, truth, o), InputError);
  };
  throws([](CalibrationRoutineOptions& o) { o.stations = 2; });
  throws([](CalibrationRoutineOptions& o) { o.translation_noise_mm = -1; });
  throws([](CalibrationRoutineOptions& o) { o.rotation_noise_deg = std::nan(""); });
  throws([](CalibrationRoutineOptions& o) { o.outlier_fraction = 0.8; });
  throws([](CalibrationRoutineOptions& o) { o.max_tilt_deg = 90; });
  throws([](CalibrationRoutineOptions& o) { o.min_distance_m = 0.6, o.max_distance_m = 0.5; });
  // Beyond the sensor's working range (platform 1: 0.25 to 0.90 m).
  throws([](CalibrationRoutineOptions& o) { o.min_distance_m = 1.0, o.max_distance_m = 1.2; });
  throws([](CalibrationRoutineOptions& o) { o.max_candidates = 5; });
  Pose bad = Pose::Identity();
  bad.translation().x() = std::nan("");
  EXPECT_THROW(run_calibration_routine(cell, bad, CalibrationRoutineOptions{}), InputError);
}

}  // namespace
}  // namespace binpick
