#include "binpick/sim/calibration_routine.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>

#include "binpick/calibration/synthetic_log.h"
#include "binpick/cell/cell.h"
#include "binpick/core/error.h"

namespace binpick {
namespace {

constexpr double kDeg = M_PI / 180.0;
const char* const kSource = "calibration routine options";

// fk of the IK solution must reproduce the asked-for flange pose this closely.
constexpr double kFkTolerance = 1e-6;

double rotation_angle(const Eigen::Matrix3d& r) { return Eigen::AngleAxisd(r).angle(); }

bool poses_match(const Pose& a, const Pose& b) {
  return (a.translation() - b.translation()).norm() < kFkTolerance &&
         rotation_angle(a.rotation().transpose() * b.rotation()) < kFkTolerance;
}

// The configuration among `solutions` nearest to `from` (joint-space Euclidean distance).
const JointVector& nearest(const std::vector<JointVector>& solutions, const JointVector& from) {
  size_t best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < solutions.size(); ++k) {
    const double d = (solutions[k] - from).norm();
    if (d < best_d) {
      best_d = d;
      best = k;
    }
  }
  return solutions[best];
}

// The target's origin seen by the sensor: within the working range and the field of view.
bool target_in_view(const Cell& cell, const Pose& sensor_from_target) {
  const Eigen::Vector3d p = sensor_from_target.translation();
  const SensorInfo& s = cell.sensor;
  if (p.z() < s.min_range || p.z() > s.max_range) return false;
  return std::abs(p.x() / p.z()) < std::tan(s.fov_x_deg * kDeg / 2) &&
         std::abs(p.y() / p.z()) < std::tan(s.fov_y_deg * kDeg / 2);
}

Pose pose_of(const Eigen::Vector3d& t, const Eigen::Matrix3d& r) {
  Pose p = Pose::Identity();
  p.linear() = r;
  p.translation() = t;
  return p;
}

}  // namespace

void CalibrationRoutineOptions::validate() const {
  if (stations < 3 || stations > 1000) throw InputError(kSource, "stations", "must be in [3, 1000]");
  if (max_candidates < 0) throw InputError(kSource, "max_candidates", "must be >= 0 (0: 40 per station)");
  if (max_candidates > 0 && max_candidates < stations) {
    throw InputError(kSource, "max_candidates", "must be >= stations");
  }
  if (!(min_distance_m > 0) || !(max_distance_m >= min_distance_m) || !std::isfinite(max_distance_m)) {
    throw InputError(kSource, "distance", "need 0 < min_distance_m <= max_distance_m");
  }
  if (!(max_tilt_deg >= 0 && max_tilt_deg <= 60)) throw InputError(kSource, "max_tilt_deg", "must be in [0, 60]");
  if (!(max_yaw_deg >= 0 && max_yaw_deg <= 180)) throw InputError(kSource, "max_yaw_deg", "must be in [0, 180]");
  if (!(max_jitter_m >= 0 && max_jitter_m <= 0.2)) throw InputError(kSource, "max_jitter_m", "must be in [0, 0.2]");
  const std::pair<const char*, double> noise[] = {{"rotation_noise_deg", rotation_noise_deg},
                                                  {"translation_noise_mm", translation_noise_mm},
                                                  {"robot_rotation_noise_deg", robot_rotation_noise_deg},
                                                  {"robot_translation_noise_mm", robot_translation_noise_mm}};
  for (const auto& [name, v] : noise) {
    if (!(v >= 0) || !std::isfinite(v)) throw InputError(kSource, name, "must be finite and >= 0");
  }
  if (!(outlier_fraction >= 0 && outlier_fraction <= 0.5)) {
    throw InputError(kSource, "outlier_fraction", "must be in [0, 0.5]");
  }
  if (base_from_target && !base_from_target->matrix().allFinite()) {
    throw InputError(kSource, "base_from_target", "pose is not finite");
  }
}

Pose default_calibration_target(const Cell& cell) {
  Pose bin_from_target = Pose::Identity();
  bin_from_target.linear() = Eigen::AngleAxisd(10 * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return cell.bin.base_from_bin * bin_from_target;
}

CalibrationRoutineResult run_calibration_routine(const Cell& cell, const Pose& true_flange_from_sensor,
                                                 const CalibrationRoutineOptions& o) {
  o.validate();
  if (cell.sensor.calibration.mount != SensorMount::Hand) {
    throw InputError(cell.source, "sensor.calibration", "the calibration routine needs a hand-mounted sensor");
  }
  if (!cell.robot || !cell.ik) throw InputError(cell.source, "robot", "the cell has no robot or IK solver");
  if (!true_flange_from_sensor.matrix().allFinite()) {
    throw InputError(kSource, "flange_from_sensor", "pose is not finite");
  }
  if (o.min_distance_m < cell.sensor.min_range || o.max_distance_m > cell.sensor.max_range) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "distances [%g, %g] m must lie in the sensor's range [%g, %g] m", o.min_distance_m,
                  o.max_distance_m, cell.sensor.min_range, cell.sensor.max_range);
    throw InputError(kSource, "distance", buf);
  }

  CalibrationRoutineResult result;
  result.flange_from_sensor = true_flange_from_sensor;
  result.base_from_target = o.base_from_target.value_or(default_calibration_target(cell));
  const int max_candidates = o.max_candidates > 0 ? o.max_candidates : 40 * o.stations;

  // The synthetic log's station geometry with this cell's truth, noise-free.
  SyntheticLogOptions g;
  g.poses = max_candidates;
  g.seed = o.seed;
  g.mount = SensorMount::Hand;
  g.motion = SyntheticMotion::General;
  g.max_tilt_deg = o.max_tilt_deg;
  g.max_yaw_deg = o.max_yaw_deg;
  g.min_distance_m = o.min_distance_m;
  g.max_distance_m = o.max_distance_m;
  g.max_jitter_m = o.max_jitter_m;
  g.sensor_pose = true_flange_from_sensor;
  g.target_pose = result.base_from_target;
  const SyntheticLog clean = generate_synthetic_log(g);

  const double rim_z = (cell.bin.base_from_bin * Eigen::Vector3d(0, 0, cell.bin.inner_size.z())).z();
  JointVector previous = !cell.scan_poses.empty() ? cell.scan_poses.front().joints : cell.home;
  std::vector<int> chosen;
  std::vector<JointVector> solutions;
  for (int i = 0; i < max_candidates && static_cast<int>(chosen.size()) < o.stations; ++i) {
    const PoseSample& c = clean.samples[static_cast<size_t>(i)];
    result.candidates = i + 1;
    if (!target_in_view(cell, c.sensor_from_target)) continue;
    const Pose base_from_sensor = c.base_from_flange * true_flange_from_sensor;
    if (base_from_sensor.translation().z() <= rim_z) continue;
    if (cell.ik->solve(c.base_from_flange, &solutions) == 0) continue;
    const JointVector q = nearest(solutions, previous);
    if (!cell.robot->within_limits(q)) continue;
    const Pose fk = cell.base_from_flange(q);
    if (!poses_match(fk, c.base_from_flange)) continue;

    CalibrationStation st;
    char id[16];
    std::snprintf(id, sizeof id, "s%02d", static_cast<int>(chosen.size()) + 1);
    st.id = id;
    st.joints = q;
    st.base_from_flange = fk;
    st.sensor_from_target = (fk * true_flange_from_sensor).inverse() * result.base_from_target;
    result.stations.push_back(st);
    chosen.push_back(i);
    previous = q;
  }
  if (static_cast<int>(chosen.size()) < o.stations) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "only %zu of %d stations reachable after %d candidates: move the target, lower the tilts or "
                  "the distances, or ask for fewer stations",
                  chosen.size(), o.stations, max_candidates);
    throw InputError(kSource, "stations", buf);
  }

  // The same draw with noise and outliers, over the candidates up to the last station.
  g.poses = chosen.back() + 1;
  g.rotation_noise_deg = o.rotation_noise_deg;
  g.translation_noise_mm = o.translation_noise_mm;
  g.robot_rotation_noise_deg = o.robot_rotation_noise_deg;
  g.robot_translation_noise_mm = o.robot_translation_noise_mm;
  g.outlier_fraction = o.outlier_fraction;
  const SyntheticLog noisy = generate_synthetic_log(g);
  const std::set<std::string> outliers(noisy.outlier_ids.begin(), noisy.outlier_ids.end());

  for (size_t k = 0; k < chosen.size(); ++k) {
    const size_t i = static_cast<size_t>(chosen[k]);
    const PoseSample& c = clean.samples[i];
    const PoseSample& n = noisy.samples[i];
    CalibrationStation& st = result.stations[k];
    // The noisy draw's errors, carried over to what the robot really reached: the
    // reporting error on the right of the flange pose, the measurement's rotation error
    // on the left and its position error added in the sensor frame.
    const Pose flange_error = c.base_from_flange.inverse() * n.base_from_flange;
    const Eigen::Matrix3d meas_rotation_error = n.sensor_from_target.rotation() * c.sensor_from_target.rotation().transpose();
    const Eigen::Vector3d meas_position_error = n.sensor_from_target.translation() - c.sensor_from_target.translation();
    st.outlier = outliers.count(n.id) != 0;
    PoseSample s;
    s.id = st.id;
    s.base_from_flange = st.base_from_flange * flange_error;
    s.sensor_from_target = pose_of(st.sensor_from_target.translation() + meas_position_error,
                                   meas_rotation_error * st.sensor_from_target.rotation());
    result.samples.push_back(s);
    if (st.outlier) result.outlier_ids.push_back(st.id);
  }
  return result;
}

}  // namespace binpick
