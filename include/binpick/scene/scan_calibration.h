// Sensor calibration without a target, from the scans the cell takes anyway: the bin is a
// target of known geometry in the base frame (the cell file), seen in every scan.
//
//  1. register_bin: robust point-to-plane ICP of the scan's points (sensor frame) against
//     the faces of the bin's walls (BinGeometry::wall_shapes) at their cell-file pose,
//     from the sensor pose the current calibration gives. The floor is left out by
//     default (in production the parts cover it), but floor points and points on the
//     cell's static boxes (the table) are still matched to their own surfaces, so that
//     they never pull a wall. Only faces the sensor can see are matched (back faces are
//     culled): a wall's inner-face points never settle on its outer face. Correspondences are re-made every iteration within a gate
//     that shrinks from initial_gate_m to final_gate_m (by 0.6 once the pose settles at
//     a gate); residuals get Cauchy weights of scale gate / 4, down to loss_scale_m at
//     the end, so points on parts near a wall count little. Gauss-Newton on
//     the sensor pose (perturbation on the right, in the sensor frame); the covariance is
//     the weighted residual variance times the inverse normal matrix.
//  2. calibrate_from_scans: every registered scan is a view of the bin,
//     sensor_from_bin with its covariance, at the scan's flange pose; the views are
//     solved for flange_from_sensor by calibrate_from_target_views (hand_eye.h) with the
//     bin's cell-file pose as a prior. Scans from one scan pose only cannot separate the
//     mount from the bin's placement: the result then rests on the cell file's bin pose,
//     and says so.
//
// Cost: a 640 x 480 scan is thinned to candidate_points before matching and to
// max_points after the first gate, so one registration takes a few milliseconds.
//
//  3. Drift watch: the mount fitted to the last `window` registered scans with the bin
//     held at the cell file's pose (the bin has not moved; the question is whether the
//     sensor has), against the previous calibration: moved when the 6-D Mahalanobis
//     distance under the window's covariance (scaled by the residual variance, so by the
//     scans' real scatter) exceeds `threshold` and the change is at least
//     min_translation_mm or min_rotation_deg. A watch that tests after every scan needs a
//     stricter threshold than a single check (6.0: about 1e-5 per test for a chi with 6
//     degrees of freedom). When the whole window fails to register, the sensor has moved
//     beyond the registration's reach, and the watch says so (as it does when the window's
//     scans no longer fit one mount; a single check, when most scans fail to register). Compare with a previous
//     calibration made from scans of the same bin (calibrate --from-scans --out): the
//     bin's placement error in the cell file then cancels.
//
//   ScanCalibrationResult r = calibrate_from_scans(scans, ids, cell.bin, cell.static_geometry,
//                                                  cell.sensor.calibration.sensor_pose, {});
//   if (r.calibration.status == HandEyeStatus::Solved) use(r.calibration.sensor_pose);
//
//   DriftWatch watch(cell.bin, cell.static_geometry, cell.sensor.calibration.sensor_pose);
//   DriftCheck c = watch.add(scan, "0042");            // after every scan
//   if (c.moved) alarm(c.sentence);                    // "the sensor moved 2.1 mm / 0.3 deg"
#pragma once

#include <string>
#include <vector>

#include "binpick/calibration/hand_eye.h"
#include "binpick/core/shapes.h"
#include "binpick/scene/point_cloud.h"
#include "binpick/scene/scan.h"

namespace binpick {

struct BinRegistrationOptions {
  int candidate_points = 20000;  // the cloud thinned to about this many before matching
  int max_points = 3000;         // matched points kept for the fit
  int min_points = 300;          // fewer matched: the registration fails
  double initial_gate_m = 0.02;  // must exceed the error of the starting pose at the bin
  double final_gate_m = 0.004;
  int max_iterations = 60;
  double loss_scale_m = 0.001;
  bool use_floor = false;
  double max_rms_mm = 3.0;  // a fit worse than this failed (wrong bin, wrong frame)
  // Fewer of the points first matched (at initial_gate_m) fit at the end: a wrong match.
  double min_inlier_fraction = 0.5;
  // Throws InputError("registration options", field, constraint).
  void validate() const;
};

struct BinRegistration {
  bool ok = false;
  std::string message;  // why not, or a one-line summary
  Pose base_from_sensor = Pose::Identity();
  Pose sensor_from_bin = Pose::Identity();
  // Of sensor_from_bin, in TargetView's convention (hand_eye.h).
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Identity();
  int points_used = 0;
  double rms_mm = 0;
  int iterations = 0;
  // Sensor-frame directions the bin's seen faces leave free ("position along the sensor x
  // axis"); the registration fails when any is.
  std::vector<std::string> unobservable;
};

BinRegistration register_bin(const PointCloud& cloud_in_sensor, const BinGeometry& bin,
                             const std::vector<PlacedShape>& static_geometry, const Pose& base_from_sensor_guess,
                             const BinRegistrationOptions& options = {});

struct ScanCalibrationOptions {
  BinRegistrationOptions registration;
  HandEyeOptions solver;  // robust loss, outlier threshold, warnings (noise levels unused)
  // How well the cell file knows the bin's pose; bin_fixed holds it exactly (a drift
  // check: the bin has not moved, the question is whether the sensor has).
  double bin_rotation_std_deg = 0.1;
  double bin_translation_std_mm = 1.0;
  bool bin_fixed = false;
};

struct SkippedScanView {
  std::string id;
  std::string reason;
};

struct ScanCalibrationResult {
  HandEyeResult calibration;  // target_pose is the bin's pose found
  int scans = 0;
  int scans_used = 0;  // registered and in the fit
  std::vector<SkippedScanView> skipped;
  std::vector<BinRegistration> registrations;  // one per scan, in input order
};

// `ids` names the scans (one per scan); flange_from_sensor_guess is the calibration the
// registrations start from (the cell file's). Throws InputError for bad options or
// mismatched lengths.
ScanCalibrationResult calibrate_from_scans(const std::vector<Scan>& scans, const std::vector<std::string>& ids,
                                           const BinGeometry& bin, const std::vector<PlacedShape>& static_geometry,
                                           const Pose& flange_from_sensor_guess,
                                           const ScanCalibrationOptions& options = {});

struct DriftWatchOptions {
  int window = 10;  // registered scans fitted together
  double threshold = 6.0;
  double min_translation_mm = 0.3;
  double min_rotation_deg = 0.05;
  ScanCalibrationOptions calibration;  // registration and solver; the bin is held fixed
  // Throws InputError("drift watch options", field, constraint).
  void validate() const;
};

struct DriftCheck {
  bool checked = false;  // a full window was fitted (or failed to register)
  bool moved = false;
  std::string sentence;  // "the sensor moved 2.1 mm / 0.3 deg", "no significant change (...)"
  CalibrationDelta delta;
  Pose flange_from_sensor = Pose::Identity();  // the window's mount
  int scans_in_window = 0;
  int scans_seen = 0;
  int scans_skipped = 0;  // not registered, over the watch's life
};

class DriftWatch {
 public:
  DriftWatch(const BinGeometry& bin, std::vector<PlacedShape> static_geometry, const Pose& previous_flange_from_sensor,
             const DriftWatchOptions& options = {});
  // Registers the scan (from the previous calibration) and, once `window` scans are
  // registered, fits the last `window` and compares them with the previous calibration.
  DriftCheck add(const Scan& scan, const std::string& id);

 private:
  BinGeometry bin_;
  std::vector<PlacedShape> statics_;
  Pose previous_;
  DriftWatchOptions options_;
  std::vector<TargetView> views_;  // the last `window` registered
  int seen_ = 0, skipped_ = 0, failed_in_a_row_ = 0;
};

// One check over all of `scans` as one window: `binpick calibrate check`.
DriftCheck check_drift(const std::vector<Scan>& scans, const std::vector<std::string>& ids, const BinGeometry& bin,
                       const std::vector<PlacedShape>& static_geometry, const Pose& previous_flange_from_sensor,
                       const DriftWatchOptions& options = {});

}  // namespace binpick
