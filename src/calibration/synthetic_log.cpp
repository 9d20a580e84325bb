#include "binpick/calibration/synthetic_log.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <random>

#include "binpick/core/error.h"
#include "calibration/motion_pairs.h"

namespace binpick {
namespace {

constexpr double kDeg = M_PI / 180.0;

Eigen::Matrix3d rot(const Eigen::Vector3d& axis, double angle) { return Eigen::AngleAxisd(angle, axis).toRotationMatrix(); }

Pose pose_of(const Eigen::Vector3d& t, const Eigen::Matrix3d& r) {
  Pose p = Pose::Identity();
  p.linear() = r;
  p.translation() = t;
  return p;
}

Eigen::Vector3d random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Vector3d v;
  do {
    v = Eigen::Vector3d(g(rng), g(rng), g(rng));
  } while (v.norm() < 1e-6);
  return v.normalized();
}

}  // namespace

const char* to_string(SyntheticMotion motion) {
  switch (motion) {
    case SyntheticMotion::General:
      return "general";
    case SyntheticMotion::PureTranslation:
      return "translation";
    case SyntheticMotion::SingleAxis:
      return "single-axis";
  }
  return "?";
}

SyntheticMotion parse_synthetic_motion(const std::string& text, const std::string& source) {
  if (text == "general") return SyntheticMotion::General;
  if (text == "translation") return SyntheticMotion::PureTranslation;
  if (text == "single-axis") return SyntheticMotion::SingleAxis;
  throw InputError(source, "", "motion must be 'general', 'translation' or 'single-axis', got '" + text + "'");
}

std::pair<Pose, Pose> default_synthetic_truth(SensorMount mount) {
  const Eigen::Vector3d ex = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d ey = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d ez = Eigen::Vector3d::UnitZ();
  if (mount == SensorMount::Hand) {
    // Sensor beside the gripper, looking along the tool axis, turned a quarter turn and
    // mounted slightly off square (as a real bracket is).
    const Pose flange_from_sensor =
        pose_of({0.062, -0.035, 0.095}, rot(ez, 90 * kDeg) * rot(ex, 1.5 * kDeg) * rot(ey, -2.0 * kDeg));
    const Pose base_from_target = pose_of({0.45, 0.05, 0.02}, rot(ez, 10 * kDeg) * rot(ex, 0.5 * kDeg));
    return {flange_from_sensor, base_from_target};
  }
  // Sensor on a stand 0.9 m above the floor looking down; target plate on the flange.
  const Pose base_from_sensor =
      pose_of({0.50, -0.02, 0.90}, rot(ez, -30 * kDeg) * rot(ex, 180 * kDeg) * rot(ey, 3 * kDeg));
  const Pose flange_from_target = pose_of({0.01, 0.02, 0.05}, rot(ez, 45 * kDeg) * rot(ex, 180 * kDeg));
  return {base_from_sensor, flange_from_target};
}

SyntheticLog generate_synthetic_log(const SyntheticLogOptions& o) {
  const std::string src = "synthetic log options";
  if (o.poses < 1 || o.poses > 100000) throw InputError(src, "poses", "must be in [1, 100000]");
  if (!(o.min_distance_m > 0) || !(o.max_distance_m >= o.min_distance_m)) {
    throw InputError(src, "distance", "need 0 < min_distance_m <= max_distance_m");
  }
  for (double v : {o.rotation_noise_deg, o.translation_noise_mm, o.robot_rotation_noise_deg,
                   o.robot_translation_noise_mm, o.max_tilt_deg, o.max_yaw_deg, o.max_jitter_m}) {
    if (!(v >= 0) || !std::isfinite(v)) throw InputError(src, "noise/tilt", "values must be finite and >= 0");
  }
  if (!(o.outlier_fraction >= 0 && o.outlier_fraction <= 1)) throw InputError(src, "outlier_fraction", "must be in [0, 1]");

  SyntheticLog log;
  log.mount = o.mount;
  const auto truth = default_synthetic_truth(o.mount);
  log.sensor_pose = o.sensor_pose.value_or(truth.first);
  log.target_pose = o.target_pose.value_or(truth.second);
  const Pose& x = log.sensor_pose;
  const Pose& z = log.target_pose;

  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> dist(o.min_distance_m, o.max_distance_m);
  std::normal_distribution<double> g(0.0, 1.0);

  // One fixed orientation for pure translation, away from the symmetric nominal.
  const Eigen::Matrix3d fixed_r = rot(Eigen::Vector3d::UnitZ(), 12 * kDeg) * rot(Eigen::Vector3d::UnitX(), M_PI) *
                                  rot(Eigen::Vector3d::UnitX(), 8 * kDeg);
  for (int i = 0; i < o.poses; ++i) {
    const double tilt_x = o.motion == SyntheticMotion::General ? unit(rng) * o.max_tilt_deg * kDeg : 0.0;
    const double tilt_y = o.motion == SyntheticMotion::General ? unit(rng) * o.max_tilt_deg * kDeg : 0.0;
    const double yaw = o.motion == SyntheticMotion::PureTranslation ? 0.0 : unit(rng) * o.max_yaw_deg * kDeg;
    const double d = dist(rng);
    const Eigen::Vector3d jitter(unit(rng) * o.max_jitter_m, unit(rng) * o.max_jitter_m, 0.0);
    const Eigen::Matrix3d r = o.motion == SyntheticMotion::PureTranslation
                                  ? fixed_r
                                  : Eigen::Matrix3d(rot(Eigen::Vector3d::UnitZ(), yaw) * rot(Eigen::Vector3d::UnitX(), M_PI) *
                                                    rot(Eigen::Vector3d::UnitX(), tilt_x) *
                                                    rot(Eigen::Vector3d::UnitY(), tilt_y));
    const Pose target_from_sensor = pose_of(jitter - d * r.col(2), r);
    const Pose sensor_from_target = target_from_sensor.inverse();
    Pose base_from_flange;
    if (o.mount == SensorMount::Hand) {
      // Z = base_from_target, X = flange_from_sensor.
      base_from_flange = z * target_from_sensor * x.inverse();
    } else {
      // X = base_from_sensor, Z = flange_from_target.
      base_from_flange = x * sensor_from_target * z.inverse();
    }

    PoseSample s;
    char id[32];
    std::snprintf(id, sizeof id, "p%03d", i + 1);
    s.id = id;
    const Eigen::Vector3d n_r(g(rng), g(rng), g(rng));
    const Eigen::Vector3d n_t(g(rng), g(rng), g(rng));
    const Eigen::Vector3d m_r(g(rng), g(rng), g(rng));
    const Eigen::Vector3d m_t(g(rng), g(rng), g(rng));
    s.sensor_from_target = pose_of(sensor_from_target.translation() + n_t * o.translation_noise_mm * 1e-3,
                                   calib::rotation_exp(n_r * o.rotation_noise_deg * kDeg) * sensor_from_target.rotation());
    s.base_from_flange = base_from_flange * pose_of(m_t * o.robot_translation_noise_mm * 1e-3,
                                                    calib::rotation_exp(m_r * o.robot_rotation_noise_deg * kDeg));
    log.samples.push_back(s);
  }

  const int n_out = static_cast<int>(std::lround(o.outlier_fraction * o.poses));
  if (n_out > 0) {
    std::vector<int> order(o.poses);
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    order.resize(n_out);
    std::sort(order.begin(), order.end());
    std::uniform_real_distribution<double> angle(8.0, 20.0);
    std::uniform_real_distribution<double> offset(0.020, 0.080);
    std::uniform_int_distribution<int> kind(0, 2);  // rotation, position, both
    for (int i : order) {
      PoseSample& s = log.samples[i];
      const int k = kind(rng);
      Pose err = Pose::Identity();
      if (k != 1) err.linear() = rot(random_unit(rng), angle(rng) * kDeg);
      if (k != 0) err.translation() = random_unit(rng) * offset(rng);
      s.sensor_from_target = pose_of(s.sensor_from_target.translation() + err.translation(),
                                     err.rotation() * s.sensor_from_target.rotation());
      log.outlier_ids.push_back(s.id);
    }
  }
  return log;
}

}  // namespace binpick
