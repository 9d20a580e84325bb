// Sensor-to-robot ("hand-eye") calibration from a pose log.
//
// Hand mount (sensor on the tool, target fixed in the cell), for every pose i:
//
//   base_from_flange_i * flange_from_sensor * sensor_from_target_i = base_from_target   (1)
//
// with unknowns X = flange_from_sensor and Z = base_from_target. Fixed mount (sensor on a
// stand, target on the flange):
//
//   base_from_flange_i * flange_from_target = base_from_sensor * sensor_from_target_i
//
// which is (1) with flange_from_base_i in place of base_from_flange_i and unknowns
// X = base_from_sensor, Z = flange_from_target; one solver serves both.
//
// Pipeline:
//  1. Data checks that need no estimate: enough poses, enough rotation per motion,
//     motion rotation axes not all parallel, and screw congruence per motion pair
//     (the rotation angle of flange_i_from_flange_j equals that of sensor_i_from_sensor_j,
//     as the two are conjugate: A X = X B).
//  2. Closed-form start: rotation by Park & Martin, "Robot sensor calibration: solving
//     AX = XB on the Euclidean group", IEEE T-RA 10(5), 1994, doi:10.1109/70.326576
//     (log R_A = R_X log R_B over motion pairs, solved as an orthogonal Procrustes
//     problem), translation by linear least squares (R_A - I) t_X = R_X t_B - t_A.
//  3. Joint least squares over X and Z on SE(3) (Ceres, quaternion manifold) of the
//     measured sensor_from_target_i against its prediction X^-1 A_i^-1 Z, whitened by
//     the stated noise levels, with a robust loss.
//  4. Outliers flagged by their residuals (optionally removed and refit), covariance of
//     the result scaled by the residual variance, warnings on poorly observed directions.
//
// Usage:
//   HandEyeOptions opt;                       // noise levels, loss, thresholds
//   HandEyeResult r = calibrate_hand_eye(log.samples, SensorMount::Hand, opt);
//   if (r.status != HandEyeStatus::Solved) report(r.message);   // never use r.sensor_pose then
//   else use(r.sensor_pose, r.translation_std_mm, r.rotation_std_deg);
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "binpick/calibration/calibration_file.h"
#include "binpick/calibration/pose_log.h"
#include "binpick/core/pose.h"

namespace binpick {

enum class RobustLoss { None, Huber, Cauchy };
const char* to_string(RobustLoss loss);
// "none", "huber", "cauchy"; throws InputError(source, "", ...) otherwise.
RobustLoss parse_robust_loss(const std::string& text, const std::string& source);

struct HandEyeOptions {
  // Stated noise of the target measurement, per sensor axis (x, y, z): standard deviation
  // of the rotation error (degrees) and of the position error (millimetres). Residuals are
  // divided by these, so they set the rotation-vs-translation weighting.
  Eigen::Vector3d rotation_noise_deg = Eigen::Vector3d::Constant(0.05);
  Eigen::Vector3d translation_noise_mm = Eigen::Vector3d::Constant(0.5);
  RobustLoss loss = RobustLoss::Cauchy;
  // Scale of the robust loss in units of the stated noise (whitened residual norm). A good
  // pose's norm is about sqrt(6) = 2.4; at 5 the Cauchy loss still gives it 80% weight, so
  // clean logs lose no accuracy (measured against plain least squares), while gross errors
  // (norms in the hundreds) get next to none.
  double loss_scale = 5.0;

  // Data checks.
  int min_poses = 3;                 // fewer: not solvable (two motions with distinct axes)
  int recommended_poses = 10;        // fewer: a warning
  double min_motion_rotation_deg = 5.0;   // motion pairs rotating less carry no rotation information
  double min_axis_spread_deg = 5.0;       // all motion axes within this of one line: degenerate
  // A motion pair fails screw congruence when its robot and sensor rotation angles differ
  // by more than this (degrees; raised to 6 sqrt(2) times the largest rotation noise when
  // that is larger); a pose failing with most of its partners is suspect.
  double screw_tolerance_deg = 0.5;
  // More than this fraction of pairs failing screw congruence: the log is inconsistent
  // (rows of different stops mixed up) rather than a few outliers.
  double max_incongruent_fraction = 0.5;

  // Outliers: a pose is flagged when its residual, divided per part (rotation, translation)
  // by the robust median-based residual scale (never below the stated noise), has a norm
  // above outlier_threshold. An inlier's norm follows a chi distribution with 6 degrees of
  // freedom: 6.0 is exceeded by about 3 in a million good poses, while gross errors (a
  // wrong stop, a misdetected target) sit far beyond it.
  double outlier_threshold = 6.0;
  // Remove the flagged poses and solve again by plain weighted least squares.
  bool refit_without_outliers = false;
  // Typical residuals beyond this many times the stated noise: the log is inconsistent
  // (conventions, units, mount) rather than noisy.
  double max_residual_scale = 30.0;

  // Warnings on the uncertainty.
  double max_rotation_std_deg = 0.2;
  double max_translation_std_mm = 2.0;
  double max_correlation = 0.98;

  // Start the nonlinear fit here instead of the closed-form solution (X, Z); for tests.
  std::optional<std::pair<Pose, Pose>> initial_guess;
};

enum class HandEyeStatus {
  Solved,
  TooFewPoses,         // fewer than min_poses usable poses
  InsufficientRotation,  // no motion pair rotates enough (e.g. pure translation)
  ParallelAxes,        // all motion rotation axes parallel (e.g. a single rotation axis)
  Inconsistent,        // screw congruence fails for most motion pairs
  SolverFailed,        // Ceres did not converge or the covariance is rank deficient
};
const char* to_string(HandEyeStatus status);

// Residual of one pose after the fit: measured vs predicted sensor_from_target.
struct PoseResidual {
  std::string id;
  double rotation_deg = 0;
  double translation_mm = 0;
  double whitened_norm = 0;  // in units of the stated noise
  double whitened_rotation = 0;     // rotation part of it
  double whitened_translation = 0;  // translation part of it
  bool outlier = false;
};

struct ResidualStats {
  double rms_rotation_deg = 0;
  double max_rotation_deg = 0;
  double rms_translation_mm = 0;
  double max_translation_mm = 0;
};

struct HandEyeResult {
  HandEyeStatus status = HandEyeStatus::SolverFailed;
  std::string message;  // why the data were rejected, or a one-line summary
  SensorMount mount = SensorMount::Hand;

  Pose initial_sensor_pose = Pose::Identity();  // closed-form start (X)
  Pose sensor_pose = Pose::Identity();   // flange_from_sensor (hand) or base_from_sensor (fixed)
  Pose target_pose = Pose::Identity();   // base_from_target (hand) or flange_from_target (fixed)

  // Standard deviations of sensor_pose: rotation about, and position along, the axes of the
  // frame sensor_pose is expressed in (flange or base).
  Eigen::Vector3d rotation_std_deg = Eigen::Vector3d::Zero();
  Eigen::Vector3d translation_std_mm = Eigen::Vector3d::Zero();
  // 6x6 covariance of sensor_pose [rotation (rad), translation (m)] in that frame.
  Eigen::Matrix<double, 6, 6> sensor_covariance = Eigen::Matrix<double, 6, 6>::Zero();
  double residual_scale = 0;  // sqrt of the residual variance factor (1 = noise as stated)
  // What the poses used promise for the stated noise (predict_hand_eye at the result):
  // the achieved standard deviations are these times residual_scale.
  Eigen::Vector3d predicted_rotation_std_deg = Eigen::Vector3d::Zero();
  Eigen::Vector3d predicted_translation_std_mm = Eigen::Vector3d::Zero();

  std::vector<PoseResidual> residuals;  // one per input pose, in input order
  ResidualStats stats;                  // over the poses not flagged as outliers
  std::vector<std::string> outlier_ids;
  int poses_used = 0;  // in the final fit
  int motion_pairs = 0;
  int incongruent_pairs = 0;
  bool refit = false;  // outliers were removed and the problem solved again

  std::vector<std::string> warnings;
};

HandEyeResult calibrate_hand_eye(const std::vector<PoseSample>& samples, SensorMount mount,
                                 const HandEyeOptions& options = {});

// The uncertainty a pose set will give, before any measurement: the information of the
// Ceres problem above (its whitened residuals' Jacobian J with respect to [X ; Z] in the
// covariance's tangent: rotation vector on the left in radians, translation in metres)
// at a nominal calibration, for the stated noise of `options` and no outliers. The
// achieved covariance of calibrate_hand_eye on the same poses is this times the squared
// residual scale (1 when the noise is as stated).
//
//   Eigen::Matrix<double, 12, 12> info = hand_eye_pose_information(a, mount, x, z, opt);  // one pose
//   HandEyePrediction p = predict_hand_eye(flange_poses, SensorMount::Hand, x, z, opt);
//   if (p.observable) show(p.rotation_std_deg, p.translation_std_mm);

// J^T J of one pose (base_from_flange) at the calibration (sensor_pose X, target_pose Z).
Eigen::Matrix<double, 12, 12> hand_eye_pose_information(const Pose& base_from_flange, SensorMount mount,
                                                        const Pose& sensor_pose, const Pose& target_pose,
                                                        const HandEyeOptions& options = {});

struct HandEyePrediction {
  bool observable = false;  // the summed information is of full rank
  Eigen::Matrix<double, 6, 6> sensor_covariance = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Vector3d rotation_std_deg = Eigen::Vector3d::Zero();
  Eigen::Vector3d translation_std_mm = Eigen::Vector3d::Zero();
  // Not observable: the directions of [X ; Z] the poses leave free, as sentences
  // ("rotation of the sensor about the flange z axis", ...).
  std::vector<std::string> unobservable;
};

// The marginal covariance of sensor_pose from the poses' summed information.
HandEyePrediction predict_hand_eye(const std::vector<Pose>& base_from_flange, SensorMount mount, const Pose& sensor_pose,
                                   const Pose& target_pose, const HandEyeOptions& options = {});
// The same from a summed information matrix (station design sums it incrementally).
HandEyePrediction predict_hand_eye(const Eigen::Matrix<double, 12, 12>& information, SensorMount mount);

// Calibration from views of a target whose pose in the base frame is known, within a
// prior, from another source: the bin of the cell file, registered in production scans
// (scene/scan_calibration.h). Hand mount: each view measures sensor_from_target with a
// covariance of its own (a registration's, of [rotation vector of the error on the left ;
// position error], sensor frame, rad and m). The fit is calibrate_hand_eye's steps 3-5
// (robust Ceres fit of X and Z on SE(3), outliers, covariance scaled by the residual
// variance) with the prior as six more residuals on Z, or Z held at it (`fixed`, for a
// drift check: the bin has not moved). Views from a single flange orientation cannot
// separate the mount from the target: the result then rests on the prior, and a warning
// names the directions only the prior fixes.
struct TargetView {
  std::string id;
  Pose base_from_flange = Pose::Identity();
  Pose sensor_from_target = Pose::Identity();
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Identity();
};

struct TargetPrior {
  Pose base_from_target = Pose::Identity();
  double rotation_std_deg = 0.1;   // how well the cell file knows the target's pose
  double translation_std_mm = 1.0;
  bool fixed = false;              // hold the target at the prior
};

// Starts from the first view; options' noise levels are not used (each view has its
// covariance). Throws InputError("target views", id, ...) for a non-finite pose or a
// covariance that is not positive definite.
HandEyeResult calibrate_from_target_views(const std::vector<TargetView>& views, const TargetPrior& prior,
                                          const HandEyeOptions& options = {});

// sqrt of the 99.73% quantile of chi-square with 6 degrees of freedom: the 6-D counterpart
// of "three standard deviations".
constexpr double kSignificantMahalanobis = 4.48;

// Difference between a new calibration and the previous one.
struct CalibrationDelta {
  double translation_mm = 0;
  double rotation_deg = 0;
  // Mahalanobis distance of the 6-D difference under the new covariance; the change is
  // significant when it exceeds kSignificantMahalanobis and one of the minimum figures.
  double mahalanobis = 0;
  bool significant = false;
  std::string sentence;  // "the sensor moved 2.1 mm / 0.3 deg" or "no significant change ..."
};

// `threshold` replaces kSignificantMahalanobis (a watch that tests every scan needs a
// stricter one).
CalibrationDelta compare_calibrations(const HandEyeResult& result, const Pose& previous_sensor_pose,
                                      double min_translation_mm = 0.1, double min_rotation_deg = 0.01,
                                      double threshold = kSignificantMahalanobis);

}  // namespace binpick
