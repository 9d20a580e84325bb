#include "binpick/calibration/hand_eye.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "binpick/calibration/synthetic_log.h"
#include "binpick/core/error.h"

namespace binpick {
namespace {

constexpr double kDeg = M_PI / 180.0;

double rot_err_deg(const Pose& a, const Pose& b) { return rotation_distance(a, b) / kDeg; }
double trans_err_mm(const Pose& a, const Pose& b) { return translation_distance(a, b) * 1000.0; }

// Prints a pose at full precision so that a failing case can be pasted into a test.
std::string dump(const Pose& p) { return format_pose(p); }

bool has_warning(const HandEyeResult& r, const std::string& fragment) {
  return std::any_of(r.warnings.begin(), r.warnings.end(),
                     [&](const std::string& w) { return w.find(fragment) != std::string::npos; });
}

SyntheticLogOptions noisy(int poses, std::uint64_t seed) {
  SyntheticLogOptions o;
  o.poses = poses;
  o.seed = seed;
  o.rotation_noise_deg = 0.05;
  o.translation_noise_mm = 0.5;
  return o;
}

class NoiseFree : public ::testing::TestWithParam<SensorMount> {};

TEST_P(NoiseFree, RecoveredTo1e9) {
  SyntheticLogOptions o;
  o.poses = 15;
  o.seed = 11;
  o.mount = GetParam();
  const SyntheticLog log = generate_synthetic_log(o);
  const HandEyeResult r = calibrate_hand_eye(log.samples, o.mount);
  ASSERT_EQ(r.status, HandEyeStatus::Solved) << r.message;
  EXPECT_LT(translation_distance(r.sensor_pose, log.sensor_pose), 1e-9) << dump(r.sensor_pose);
  EXPECT_LT(rotation_distance(r.sensor_pose, log.sensor_pose), 1e-9) << dump(r.sensor_pose);
  EXPECT_LT(translation_distance(r.target_pose, log.target_pose), 1e-9) << dump(r.target_pose);
  EXPECT_LT(rotation_distance(r.target_pose, log.target_pose), 1e-9) << dump(r.target_pose);
  // Oracle: the closed-form start is exact on exact data too.
  EXPECT_LT(translation_distance(r.initial_sensor_pose, log.sensor_pose), 1e-9);
  EXPECT_LT(rotation_distance(r.initial_sensor_pose, log.sensor_pose), 1e-9);
  EXPECT_TRUE(r.outlier_ids.empty());
  EXPECT_LT(r.stats.max_translation_mm, 1e-6);
  EXPECT_EQ(r.poses_used, 15);
}

INSTANTIATE_TEST_SUITE_P(Mounts, NoiseFree, ::testing::Values(SensorMount::Hand, SensorMount::Fixed));

class Losses : public ::testing::TestWithParam<RobustLoss> {};

TEST_P(Losses, CeresRefinesAPerturbedStartTo1e9) {
  SyntheticLogOptions o;
  o.poses = 12;
  o.seed = 5;
  const SyntheticLog log = generate_synthetic_log(o);
  HandEyeOptions opt;
  opt.loss = GetParam();
  // Start 2 cm and about 6 deg away from the truth, so that the result is Ceres' work.
  Pose x0 = log.sensor_pose;
  x0.translation() += Eigen::Vector3d(0.02, -0.01, 0.005);
  x0.linear() = Eigen::AngleAxisd(6 * kDeg, Eigen::Vector3d(1, 2, -1).normalized()).toRotationMatrix() * x0.linear();
  Pose z0 = log.target_pose;
  z0.translation() += Eigen::Vector3d(-0.03, 0.0, 0.01);
  opt.initial_guess = std::make_pair(x0, z0);
  const HandEyeResult r = calibrate_hand_eye(log.samples, SensorMount::Hand, opt);
  ASSERT_EQ(r.status, HandEyeStatus::Solved) << r.message;
  EXPECT_LT(translation_distance(r.sensor_pose, log.sensor_pose), 1e-9) << dump(r.sensor_pose);
  EXPECT_LT(rotation_distance(r.sensor_pose, log.sensor_pose), 1e-9) << dump(r.sensor_pose);
  EXPECT_LT(translation_distance(r.target_pose, log.target_pose), 1e-9);
}

INSTANTIATE_TEST_SUITE_P(All, Losses, ::testing::Values(RobustLoss::None, RobustLoss::Huber, RobustLoss::Cauchy));

TEST(HandEye, ErrorShrinksAsPosesGrow) {
  // Mean error over seeds; the standard deviation of the estimate falls like 1/sqrt(n).
  auto mean_error = [](int poses) {
    double t = 0;
    double r = 0;
    const int seeds = 6;
    for (int s = 0; s < seeds; ++s) {
      const SyntheticLog log = generate_synthetic_log(noisy(poses, 100 + s));
      const HandEyeResult res = calibrate_hand_eye(log.samples, SensorMount::Hand);
      EXPECT_EQ(res.status, HandEyeStatus::Solved) << res.message;
      t += trans_err_mm(res.sensor_pose, log.sensor_pose) / seeds;
      r += rot_err_deg(res.sensor_pose, log.sensor_pose) / seeds;
    }
    return std::make_pair(t, r);
  };
  const auto e10 = mean_error(10);
  const auto e40 = mean_error(40);
  const auto e120 = mean_error(120);
  EXPECT_LT(e40.first, e10.first);
  EXPECT_LT(e120.first, e40.first);
  EXPECT_LT(e40.second, e10.second);
  EXPECT_LT(e120.second, e40.second);
  // Roughly 1/sqrt(n): 12x the poses, at least 2x smaller.
  EXPECT_LT(e120.first, 0.5 * e10.first);
  EXPECT_LT(e120.second, 0.5 * e10.second);
}

TEST(HandEye, StandardDeviationsMatchTheActualErrors) {
  // Normalised errors (error / reported std) pooled over seeds and axes have unit RMS when
  // the covariance is scaled right; a factor of 2 (the quaternion tangent) would show.
  double sum_t = 0;
  double sum_r = 0;
  int count = 0;
  for (int s = 0; s < 25; ++s) {
    const SyntheticLog log = generate_synthetic_log(noisy(30, 500 + s));
    const HandEyeResult r = calibrate_hand_eye(log.samples, SensorMount::Hand);
    ASSERT_EQ(r.status, HandEyeStatus::Solved) << r.message;
    const Eigen::Vector3d dt = (r.sensor_pose.translation() - log.sensor_pose.translation()) * 1000.0;
    const Eigen::AngleAxisd aa(r.sensor_pose.rotation() * log.sensor_pose.rotation().transpose());
    const Eigen::Vector3d dr = aa.axis() * aa.angle() / kDeg;
    for (int k = 0; k < 3; ++k) {
      sum_t += std::pow(dt(k) / r.translation_std_mm(k), 2);
      sum_r += std::pow(dr(k) / r.rotation_std_deg(k), 2);
      ++count;
    }
  }
  const double rms_t = std::sqrt(sum_t / count);
  const double rms_r = std::sqrt(sum_r / count);
  EXPECT_GT(rms_t, 0.6);
  EXPECT_LT(rms_t, 1.5);
  EXPECT_GT(rms_r, 0.6);
  EXPECT_LT(rms_r, 1.5);
}

TEST(HandEye, ResidualScaleMatchesTheStatedNoise) {
  const SyntheticLog log = generate_synthetic_log(noisy(40, 9));
  const HandEyeResult r = calibrate_hand_eye(log.samples, SensorMount::Hand);
  ASSERT_EQ(r.status, HandEyeStatus::Solved);
  EXPECT_GT(r.residual_scale, 0.75);
  EXPECT_LT(r.residual_scale, 1.25);
  // Per-pose translation residual: sqrt(3) * 0.5 mm in the mean square.
  EXPECT_GT(r.stats.rms_translation_mm, 0.6);
  EXPECT_LT(r.stats.rms_translation_mm, 1.1);
  EXPECT_FALSE(has_warning(r, "too optimistic"));
}

TEST(HandEye, UnderstatedNoiseIsWarnedAbout) {
  const SyntheticLog log = generate_synthetic_log(noisy(30, 10));
  HandEyeOptions opt;
  opt.translation_noise_mm = Eigen::Vector3d::Constant(0.05);  // 10x too small
  const HandEyeResult r = calibrate_hand_eye(log.samples, SensorMount::Hand, opt);
  ASSERT_EQ(r.status, HandEyeStatus::Solved);
  EXPECT_TRUE(has_warning(r, "too optimistic"));
  EXPECT_TRUE(r.outlier_ids.empty()) << r.warnings.back();
}

TEST(HandEye, TenPercentOutliersMoveTheResultLessThanTheNoise) {
  SyntheticLogOptions o = noisy(40, 21);
  const SyntheticLog clean = generate_synthetic_log(o);
  o.outlier_fraction = 0.1;
  const SyntheticLog dirty = generate_synthetic_log(o);
  ASSERT_EQ(dirty.outlier_ids.size(), 4u);
  const HandEyeResult rc = calibrate_hand_eye(clean.samples, SensorMount::Hand);
  const HandEyeResult rd = calibrate_hand_eye(dirty.samples, SensorMount::Hand);
  ASSERT_EQ(rc.status, HandEyeStatus::Solved);
  ASSERT_EQ(rd.status, HandEyeStatus::Solved) << rd.message;
  EXPECT_LT(trans_err_mm(rd.sensor_pose, rc.sensor_pose), 0.5) << dump(rd.sensor_pose);
  EXPECT_LT(rot_err_deg(rd.sensor_pose, rc.sensor_pose), 0.05) << dump(rd.sensor_pose);
  EXPECT_EQ(rd.outlier_ids, dirty.outlier_ids);
  EXPECT_TRUE(rc.outlier_ids.empty());
  EXPECT_TRUE(has_warning(rd, "flagged as outliers"));
  for (const PoseResidual& e : rd.residuals) {
    const bool truly = std::count(dirty.outlier_ids.begin(), dirty.outlier_ids.end(), e.id) > 0;
    EXPECT_EQ(e.outlier, truly) << e.id;
  }
}

TEST(HandEye, RefitDropsOutliers) {
  SyntheticLogOptions o = noisy(30, 22);
  o.outlier_fraction = 0.1;
  const SyntheticLog log = generate_synthetic_log(o);
  HandEyeOptions opt;
  opt.refit_without_outliers = true;
  const HandEyeResult r = calibrate_hand_eye(log.samples, SensorMount::Hand, opt);
  ASSERT_EQ(r.status, HandEyeStatus::Solved) << r.message;
  EXPECT_TRUE(r.refit);
  EXPECT_EQ(r.poses_used, 27);
  EXPECT_EQ(r.outlier_ids, log.outlier_ids);
  EXPECT_LT(trans_err_mm(r.sensor_pose, log.sensor_pose), 1.0);
  EXPECT_LT(rot_err_deg(r.sensor_pose, log.sensor_pose), 0.1);
  // Without refit the same log uses every pose.
  const HandEyeResult plain = calibrate_hand_eye(log.samples, SensorMount::Hand);
  EXPECT_FALSE(plain.refit);
  EXPECT_EQ(plain.poses_used, 30);
}

TEST(HandEye, WithoutRobustLossOutliersDoMoveTheResult) {
  // The reason for the robust loss: the same log fitted by plain least squares is off by
  // far more than the noise.
  SyntheticLogOptions o = noisy(40, 21);
  o.outlier_fraction = 0.1;
  const SyntheticLog log = generate_synthetic_log(o);
  HandEyeOptions opt;
  opt.loss = RobustLoss::None;
  const HandEyeResult r = calibrate_hand_eye(log.samples, SensorMount::Hand, opt);
  ASSERT_EQ(r.status, HandEyeStatus::Solved);
  EXPECT_GT(trans_err_mm(r.sensor_pose, log.sensor_pose), 1.0);
}

TEST(HandEye, PureTranslationIsReportedNotSolved) {
  SyntheticLogOptions o = noisy(20, 3);
  o.motion = SyntheticMotion::PureTranslation;
  const HandEyeResult r = calibrate_hand_eye(generate_synthetic_log(o).samples, SensorMount::Hand);
  EXPECT_EQ(r.status, HandEyeStatus::InsufficientRotation);
  EXPECT_NE(r.message.find("pure translation"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("tilt the sensor"), std::string::npos) << r.message;
}

TEST(HandEye, SingleRotationAxisIsReportedNotSolved) {
  for (SensorMount mount : {SensorMount::Hand, SensorMount::Fixed}) {
    SyntheticLogOptions o = noisy(20, 4);
    o.mount = mount;
    o.motion = SyntheticMotion::SingleAxis;
    const HandEyeResult r = calibrate_hand_eye(generate_synthetic_log(o).samples, mount);
    EXPECT_EQ(r.status, HandEyeStatus::ParallelAxes) << r.message;
    EXPECT_NE(r.message.find("single rotation axis"), std::string::npos) << r.message;
  }
}

TEST(HandEye, TooFewPosesReportsTheMinimum) {
  const SyntheticLog log = generate_synthetic_log(noisy(2, 1));
  const HandEyeResult r = calibrate_hand_eye(log.samples, SensorMount::Hand);
  EXPECT_EQ(r.status, HandEyeStatus::TooFewPoses);
  EXPECT_NE(r.message.find("at least 3"), std::string::npos) << r.message;
}

TEST(HandEye, FewPosesWarn) {
  const SyntheticLog log = generate_synthetic_log(noisy(6, 2));
  const HandEyeResult r = calibrate_hand_eye(log.samples, SensorMount::Hand);
  ASSERT_EQ(r.status, HandEyeStatus::Solved) << r.message;
  EXPECT_TRUE(has_warning(r, "recommended"));
}

TEST(HandEye, InvertedSensorPosesAreInconsistent) {
  // A convention mix-up: target_from_sensor logged where sensor_from_target is expected.
  // B_i^-1 B_j is conjugate to B_i B_j^-1, so every pair passes screw congruence; the
  // residuals of the fit give it away.
  SyntheticLog log = generate_synthetic_log(noisy(20, 6));
  for (PoseSample& s : log.samples) s.sensor_from_target = s.sensor_from_target.inverse();
  const HandEyeResult r = calibrate_hand_eye(log.samples, SensorMount::Hand);
  EXPECT_EQ(r.status, HandEyeStatus::Inconsistent);
  EXPECT_NE(r.message.find("check the conventions"), std::string::npos) << r.message;
}

TEST(HandEye, InvertedFlangePosesAreInconsistent) {
  // flange_from_base logged where base_from_flange is expected.
  SyntheticLog log = generate_synthetic_log(noisy(20, 6));
  for (PoseSample& s : log.samples) s.base_from_flange = s.base_from_flange.inverse();
  const HandEyeResult r = calibrate_hand_eye(log.samples, SensorMount::Hand);
  EXPECT_EQ(r.status, HandEyeStatus::Inconsistent);
  EXPECT_NE(r.message.find("check the conventions"), std::string::npos) << r.message;
}

TEST(HandEye, MismatchedRowsFailScrewCongruence) {
  // The sensor measurements are shifted by one stop against the flange poses.
  SyntheticLog log = generate_synthetic_log(noisy(20, 6));
  const std::vector<PoseSample> original = log.samples;
  for (size_t i = 0; i < log.samples.size(); ++i) {
    log.samples[i].sensor_from_target = original[(i + 1) % original.size()].sensor_from_target;
  }
  const HandEyeResult r = calibrate_hand_eye(log.samples, SensorMount::Hand);
  EXPECT_EQ(r.status, HandEyeStatus::Inconsistent);
  EXPECT_GT(r.incongruent_pairs, r.motion_pairs / 2);
  EXPECT_NE(r.message.find("screw congruence"), std::string::npos) << r.message;
}

TEST(HandEye, WrongMountFailsScrewCongruence) {
  SyntheticLogOptions o = noisy(20, 7);
  o.mount = SensorMount::Fixed;
  const HandEyeResult r = calibrate_hand_eye(generate_synthetic_log(o).samples, SensorMount::Hand);
  EXPECT_NE(r.status, HandEyeStatus::Solved);
}

TEST(HandEye, SmallTiltsGiveAPoorlyObservedWarning) {
  SyntheticLogOptions o = noisy(20, 8);
  o.max_tilt_deg = 2.0;
  HandEyeOptions opt;
  opt.min_axis_spread_deg = 0.5;
  const HandEyeResult r = calibrate_hand_eye(generate_synthetic_log(o).samples, SensorMount::Hand, opt);
  ASSERT_EQ(r.status, HandEyeStatus::Solved) << r.message;
  EXPECT_TRUE(has_warning(r, "poorly observed") || has_warning(r, "strongly correlated"));
  // With proper tilts the same checks stay quiet.
  const HandEyeResult good = calibrate_hand_eye(generate_synthetic_log(noisy(20, 8)).samples, SensorMount::Hand);
  EXPECT_FALSE(has_warning(good, "poorly observed"));
  EXPECT_FALSE(has_warning(good, "strongly correlated"));
}

TEST(HandEye, SameInputSameResult) {
  SyntheticLogOptions o = noisy(25, 31);
  o.outlier_fraction = 0.1;
  const SyntheticLog log = generate_synthetic_log(o);
  const HandEyeResult a = calibrate_hand_eye(log.samples, SensorMount::Hand);
  const HandEyeResult b = calibrate_hand_eye(log.samples, SensorMount::Hand);
  EXPECT_EQ(format_pose(a.sensor_pose), format_pose(b.sensor_pose));
  EXPECT_EQ(a.outlier_ids, b.outlier_ids);
  EXPECT_EQ(a.translation_std_mm, b.translation_std_mm);
}

TEST(HandEye, BadOptionsAreInputErrors) {
  const SyntheticLog log = generate_synthetic_log(noisy(10, 1));
  HandEyeOptions opt;
  opt.translation_noise_mm = Eigen::Vector3d(0.5, 0.0, 0.5);
  EXPECT_THROW(calibrate_hand_eye(log.samples, SensorMount::Hand, opt), InputError);
  opt = HandEyeOptions{};
  opt.loss_scale = -1;
  EXPECT_THROW(calibrate_hand_eye(log.samples, SensorMount::Hand, opt), InputError);
  EXPECT_THROW(parse_robust_loss("tukey", "--loss"), InputError);
  EXPECT_EQ(parse_robust_loss("huber", "--loss"), RobustLoss::Huber);
}

std::vector<Pose> flange_poses(const std::vector<PoseSample>& samples) {
  std::vector<Pose> a;
  for (const PoseSample& s : samples) a.push_back(s.base_from_flange);
  return a;
}

TEST(HandEyePrediction, IsTheAchievedCovarianceWithoutTheResidualScale) {
  for (SensorMount mount : {SensorMount::Hand, SensorMount::Fixed}) {
    SyntheticLogOptions o = noisy(30, 21);
    o.mount = mount;
    const SyntheticLog log = generate_synthetic_log(o);
    const HandEyeResult r = calibrate_hand_eye(log.samples, mount);
    ASSERT_EQ(r.status, HandEyeStatus::Solved) << r.message;
    const HandEyePrediction p = predict_hand_eye(flange_poses(log.samples), mount, r.sensor_pose, r.target_pose);
    ASSERT_TRUE(p.observable);
    EXPECT_TRUE(p.unobservable.empty());
    for (int k = 0; k < 3; ++k) {
      // Ceres' covariance at the fit and the information at zero residual differ only
      // by the residuals' effect on the Jacobian.
      EXPECT_NEAR(p.rotation_std_deg(k) * r.residual_scale, r.rotation_std_deg(k), 0.02 * r.rotation_std_deg(k));
      EXPECT_NEAR(p.translation_std_mm(k) * r.residual_scale, r.translation_std_mm(k), 0.02 * r.translation_std_mm(k));
      EXPECT_NEAR(r.predicted_rotation_std_deg(k), p.rotation_std_deg(k), 0.02 * p.rotation_std_deg(k));
      EXPECT_NEAR(r.predicted_translation_std_mm(k), p.translation_std_mm(k), 0.02 * p.translation_std_mm(k));
    }
  }
}

TEST(HandEyePrediction, ScalesWithTheStatedNoiseAndNeverGrowsWithMorePoses) {
  const SyntheticLog log = generate_synthetic_log(noisy(40, 22));
  const std::vector<Pose> a = flange_poses(log.samples);
  HandEyeOptions twice;
  twice.rotation_noise_deg *= 2;
  twice.translation_noise_mm *= 2;
  const HandEyePrediction p1 = predict_hand_eye(a, SensorMount::Hand, log.sensor_pose, log.target_pose);
  const HandEyePrediction p2 = predict_hand_eye(a, SensorMount::Hand, log.sensor_pose, log.target_pose, twice);
  EXPECT_TRUE(p2.rotation_std_deg.isApprox(2 * p1.rotation_std_deg, 1e-6));
  EXPECT_TRUE(p2.translation_std_mm.isApprox(2 * p1.translation_std_mm, 1e-6));
  const std::vector<Pose> half(a.begin(), a.begin() + 20);
  const HandEyePrediction fewer = predict_hand_eye(half, SensorMount::Hand, log.sensor_pose, log.target_pose);
  for (int k = 0; k < 3; ++k) {
    EXPECT_GT(fewer.rotation_std_deg(k), p1.rotation_std_deg(k));
    EXPECT_GT(fewer.translation_std_mm(k), p1.translation_std_mm(k));
  }
  // The per-pose information sums to what predict_hand_eye uses.
  Eigen::Matrix<double, 12, 12> info = Eigen::Matrix<double, 12, 12>::Zero();
  for (const Pose& p : a) info += hand_eye_pose_information(p, SensorMount::Hand, log.sensor_pose, log.target_pose);
  EXPECT_TRUE(predict_hand_eye(info, SensorMount::Hand).rotation_std_deg.isApprox(p1.rotation_std_deg, 1e-12));
}

TEST(HandEyePrediction, NamesWhatDegeneratePosesLeaveFree) {
  SyntheticLogOptions o = noisy(20, 23);
  o.rotation_noise_deg = o.translation_noise_mm = 0;
  o.motion = SyntheticMotion::PureTranslation;
  SyntheticLog log = generate_synthetic_log(o);
  HandEyePrediction p = predict_hand_eye(flange_poses(log.samples), SensorMount::Hand, log.sensor_pose, log.target_pose);
  EXPECT_FALSE(p.observable);
  // One orientation throughout: the sensor's position on the flange is free.
  ASSERT_EQ(p.unobservable.size(), 3u);
  for (const std::string& u : p.unobservable) EXPECT_EQ(u.rfind("position of the sensor along the flange", 0), 0u) << u;
  o.motion = SyntheticMotion::SingleAxis;
  log = generate_synthetic_log(o);
  p = predict_hand_eye(flange_poses(log.samples), SensorMount::Hand, log.sensor_pose, log.target_pose);
  EXPECT_FALSE(p.observable);
  ASSERT_FALSE(p.unobservable.empty());
  for (const std::string& u : p.unobservable) EXPECT_NE(u.find("position of the sensor"), std::string::npos) << u;
}

TEST(CompareCalibrations, ReportsAMoveAndNoChange) {
  const SyntheticLog log = generate_synthetic_log(noisy(40, 41));
  const HandEyeResult r = calibrate_hand_eye(log.samples, SensorMount::Hand);
  ASSERT_EQ(r.status, HandEyeStatus::Solved);
  // The previous calibration was 2 mm along y and 0.3 deg about z away.
  Pose previous = r.sensor_pose;
  previous.translation() += Eigen::Vector3d(0.0, 0.002, 0.0);
  previous.linear() = Eigen::AngleAxisd(0.3 * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix() * previous.linear();
  const CalibrationDelta moved = compare_calibrations(r, previous);
  EXPECT_NEAR(moved.translation_mm, 2.0, 1e-9);
  EXPECT_NEAR(moved.rotation_deg, 0.3, 1e-9);
  EXPECT_TRUE(moved.significant);
  EXPECT_EQ(moved.sentence, "the sensor moved 2.0 mm / 0.3 deg");

  const CalibrationDelta same = compare_calibrations(r, log.sensor_pose);
  EXPECT_FALSE(same.significant) << same.sentence << " mahalanobis " << same.mahalanobis;
  EXPECT_EQ(same.sentence.rfind("no significant change", 0), 0u) << same.sentence;
}

TEST(CompareCalibrations, TinyChangeOnExactDataIsNotSignificant) {
  SyntheticLogOptions o;
  o.poses = 12;
  const SyntheticLog log = generate_synthetic_log(o);
  const HandEyeResult r = calibrate_hand_eye(log.samples, SensorMount::Hand);
  ASSERT_EQ(r.status, HandEyeStatus::Solved);
  Pose previous = r.sensor_pose;
  previous.translation().x() += 1e-5;  // 0.01 mm: far beyond the (zero) std, below the minimum
  EXPECT_FALSE(compare_calibrations(r, previous).significant);
  previous.translation().x() += 1e-3;
  EXPECT_TRUE(compare_calibrations(r, previous).significant);
}

}  // namespace
}  // namespace binpick
