#include "binpick/sim/calibration_routine.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "binpick/cell/cell.h"
#include "binpick/core/error.h"
#include "binpick/grasping/robot_bodies.h"
#include "calibration/motion_pairs.h"
#include "sim/sim_random.h"

namespace binpick {
namespace {

constexpr double kDeg = M_PI / 180.0;
const char* const kSource = "calibration routine options";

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
  // The distances are clipped to the sensor's working range (the station planner does);
  // none of them in it is an error.
  if (o.max_distance_m < cell.sensor.min_range || o.min_distance_m > cell.sensor.max_range) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "distances [%g, %g] m do not overlap the sensor's range [%g, %g] m", o.min_distance_m,
                  o.max_distance_m, cell.sensor.min_range, cell.sensor.max_range);
    throw InputError(kSource, "distance", buf);
  }

  // The stations `binpick calibrate stations` plans, from the cell file's (nominal) mount.
  StationOptions so;
  so.count = o.stations;
  so.pool = o.max_candidates > 0 ? o.max_candidates : 40 * o.stations;
  so.seed = o.seed;
  so.base_from_target = o.base_from_target;
  so.max_tilt_deg = o.max_tilt_deg;
  so.max_yaw_deg = o.max_yaw_deg;
  so.min_distance_m = o.min_distance_m;
  so.max_distance_m = o.max_distance_m;
  so.max_jitter_m = o.max_jitter_m;
  so.rotation_noise_deg = Eigen::Vector3d::Constant(std::max(0.01, o.rotation_noise_deg));
  so.translation_noise_mm = Eigen::Vector3d::Constant(std::max(0.05, o.translation_noise_mm));
  so.selection = o.selection;
  const RobotBodies robot(cell);
  StationPlan plan;
  try {
    plan = plan_calibration_stations(cell, robot, so);
  } catch (const InputError& e) {
    throw InputError(kSource, "stations", e.what());
  }

  CalibrationRoutineResult result;
  result.flange_from_sensor = true_flange_from_sensor;
  result.base_from_target = plan.base_from_target;
  result.candidates = plan.pool;
  result.tour_motion_time_s = plan.tour_motion_time_s;
  result.predicted = plan.predicted;

  // What the robot did and the sensor saw, with the true mount; then the seeded errors:
  // the reporting error on the right of the flange pose, the measurement's rotation error
  // on the left and its position error in the sensor frame, and a gross error on a
  // seeded share of the stations.
  std::mt19937_64 rng(o.seed * 0x9e3779b97f4a7c15ULL + 17);
  const auto normal3 = [&rng] {
    const double x = sim_random::standard_normal(rng);
    const double y = sim_random::standard_normal(rng);
    const double z = sim_random::standard_normal(rng);
    return Eigen::Vector3d(x, y, z);
  };
  const int n = static_cast<int>(plan.stations.size());
  std::vector<bool> gross(static_cast<size_t>(n), false);
  const int n_out = static_cast<int>(std::lround(o.outlier_fraction * n));
  for (int k = 0; k < n_out;) {
    const size_t i = sim_random::uniform_index(rng, static_cast<std::uint64_t>(n));
    if (!gross[i]) {
      gross[i] = true;
      ++k;
    }
  }
  for (int k = 0; k < n; ++k) {
    const Station& planned = plan.stations[static_cast<size_t>(k)];
    CalibrationStation st;
    st.id = planned.id;
    st.joints = planned.joints;
    st.base_from_flange = planned.base_from_flange;
    st.sensor_from_target = (st.base_from_flange * true_flange_from_sensor).inverse() * result.base_from_target;
    st.outlier = gross[static_cast<size_t>(k)];
    PoseSample s;
    s.id = st.id;
    const Eigen::Vector3d flange_t = normal3() * o.robot_translation_noise_mm * 1e-3;
    const Eigen::Matrix3d flange_r = calib::rotation_exp(normal3() * o.robot_rotation_noise_deg * kDeg);
    s.base_from_flange = st.base_from_flange * pose_of(flange_t, flange_r);
    Eigen::Vector3d t = st.sensor_from_target.translation() + normal3() * o.translation_noise_mm * 1e-3;
    Eigen::Matrix3d r = calib::rotation_exp(normal3() * o.rotation_noise_deg * kDeg) * st.sensor_from_target.rotation();
    if (st.outlier) {
      // As the synthetic log's: a rotation of 8-20 deg, a shift of 20-80 mm, or both.
      const std::uint64_t kind = sim_random::uniform_index(rng, 3);
      if (kind != 1) {
        const Eigen::Vector3d axis = normal3().normalized();
        r = calib::rotation_exp(axis * sim_random::uniform(rng, 8, 20) * kDeg) * r;
      }
      if (kind != 0) {
        const Eigen::Vector3d dir = normal3().normalized();
        t += dir * sim_random::uniform(rng, 0.020, 0.080);
      }
      result.outlier_ids.push_back(st.id);
    }
    s.sensor_from_target = pose_of(t, r);
    result.samples.push_back(s);
    result.stations.push_back(st);
  }
  return result;
}

}  // namespace binpick
