#include "binpick/planning/calibration_stations.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <random>

#include "binpick/calibration/synthetic_log.h"
#include "binpick/cell/cell.h"
#include "binpick/core/error.h"
#include "binpick/grasping/robot_bodies.h"
#include "binpick/planning/grasp_planner.h"
#include "binpick/scene/collision_world.h"
#include "core/atomic_file.h"
#include "planning/static_world.h"

namespace binpick {
namespace {

constexpr double kDeg = M_PI / 180.0;
const char* const kSource = "station options";
constexpr double kFkTolerance = 1e-6;  // fk of an IK solution must reproduce its pose

using Info = Eigen::Matrix<double, 12, 12>;

std::string fmt(const char* f, double a, double b = 0, double c = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

bool poses_match(const Pose& a, const Pose& b) {
  return (a.translation() - b.translation()).norm() < kFkTolerance &&
         Eigen::AngleAxisd(a.rotation().transpose() * b.rotation()).angle() < kFkTolerance;
}

struct View {
  JointVector q;
  Pose base_from_flange;
  Pose sensor_from_target;
  double view_angle_deg = 0;
  Info info;
};

// log det of the sensor's 6x6 block of (info + ridge)^-1, the design criterion: by the
// Schur complement, minus log det of I_xx - I_xz I_zz^-1 I_zx.
double criterion(const Info& info, double ridge) {
  using M6 = Eigen::Matrix<double, 6, 6>;
  const M6 izz = info.bottomRightCorner<6, 6>() + ridge * M6::Identity();
  const M6 schur = info.topLeftCorner<6, 6>() + ridge * M6::Identity() -
                   info.topRightCorner<6, 6>() * Eigen::LDLT<M6>(izz).solve(info.bottomLeftCorner<6, 6>());
  const Eigen::Matrix<double, 6, 1> d = Eigen::LDLT<M6>(schur).vectorD();
  if (!(d.minCoeff() > 0)) return std::numeric_limits<double>::infinity();
  return -d.array().log().sum();
}

// Greedy D-optimal selection of `count` of `views`, then single exchanges while they
// lower the criterion.
std::vector<size_t> optimal_design(const std::vector<View>& views, int count, int passes) {
  Info mean = Info::Zero();
  for (const View& v : views) mean += v.info;
  // A ridge far below any view's information, so that the first picks have a finite
  // criterion; it does not change the choice once the problem is of full rank.
  const double ridge = 1e-9 * mean.trace() / (12.0 * static_cast<double>(views.size()));
  std::vector<size_t> chosen;
  std::vector<bool> used(views.size(), false);
  Info sum = Info::Zero();
  while (static_cast<int>(chosen.size()) < count) {
    size_t best = views.size();
    double best_c = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < views.size(); ++i) {
      if (used[i]) continue;
      const double c = criterion(sum + views[i].info, ridge);
      if (c < best_c) {
        best_c = c;
        best = i;
      }
    }
    if (best == views.size()) break;
    used[best] = true;
    chosen.push_back(best);
    sum += views[best].info;
  }
  for (int pass = 0; pass < passes; ++pass) {
    bool improved = false;
    for (size_t k = 0; k < chosen.size(); ++k) {
      const Info without = sum - views[chosen[k]].info;
      double best_c = criterion(sum, ridge) - 1e-9;
      size_t best = views.size();
      for (size_t i = 0; i < views.size(); ++i) {
        if (used[i]) continue;
        const double c = criterion(without + views[i].info, ridge);
        if (c < best_c) {
          best_c = c;
          best = i;
        }
      }
      if (best == views.size()) continue;
      used[chosen[k]] = false;
      used[best] = true;
      chosen[k] = best;
      sum = without + views[best].info;
      improved = true;
    }
    if (!improved) break;
  }
  return chosen;
}

// `count` of `n` indices, uniformly (a seeded partial Fisher-Yates shuffle).
std::vector<size_t> random_design(size_t n, int count, std::uint64_t seed) {
  std::vector<size_t> idx(n);
  std::iota(idx.begin(), idx.end(), size_t{0});
  std::mt19937_64 rng(seed ^ 0x5eedcafef00dULL);
  const size_t m = std::min(n, static_cast<size_t>(count));
  for (size_t k = 0; k < m; ++k) std::swap(idx[k], idx[k + rng() % (n - k)]);
  idx.resize(m);
  return idx;
}

// Rest-to-rest time of the joint-space line a -> b under the cell's limits.
double line_time(const Cell& cell, const JointVector& a, const JointVector& b) {
  return timed_path({a, b}, TrajectoryStage::kTransfer, cell.max_velocity, cell.max_acceleration).duration();
}

// A closed tour through nodes 1..n-1 from node 0: nearest neighbour, then 2-opt.
std::vector<size_t> short_tour(const std::vector<std::vector<double>>& cost) {
  const size_t n = cost.size();
  std::vector<size_t> tour{0};
  std::vector<bool> seen(n, false);
  seen[0] = true;
  while (tour.size() < n) {
    size_t best = n;
    for (size_t j = 0; j < n; ++j) {
      if (!seen[j] && (best == n || cost[tour.back()][j] < cost[tour.back()][best])) best = j;
    }
    seen[best] = true;
    tour.push_back(best);
  }
  tour.push_back(0);
  for (bool improved = true; improved;) {
    improved = false;
    for (size_t i = 1; i + 2 < tour.size(); ++i) {
      for (size_t k = i + 1; k + 1 < tour.size(); ++k) {
        const double before = cost[tour[i - 1]][tour[i]] + cost[tour[k]][tour[k + 1]];
        const double after = cost[tour[i - 1]][tour[k]] + cost[tour[i]][tour[k + 1]];
        if (after < before - 1e-12) {
          std::reverse(tour.begin() + static_cast<long>(i), tour.begin() + static_cast<long>(k) + 1);
          improved = true;
        }
      }
    }
  }
  return tour;
}

}  // namespace

void StationOptions::validate() const {
  if (count < 3 || count > 500) throw InputError(kSource, "count", "must be in [3, 500]");
  if (pool < count || pool > 100000) throw InputError(kSource, "pool", "must be in [count, 100000]");
  if (!(min_distance_m > 0) || !(max_distance_m >= min_distance_m) || !std::isfinite(max_distance_m)) {
    throw InputError(kSource, "distance", "need 0 < min_distance_m <= max_distance_m");
  }
  if (!(max_tilt_deg >= 0 && max_tilt_deg <= 60)) throw InputError(kSource, "max_tilt_deg", "must be in [0, 60]");
  if (!(max_yaw_deg >= 0 && max_yaw_deg <= 180)) throw InputError(kSource, "max_yaw_deg", "must be in [0, 180]");
  if (!(max_jitter_m >= 0 && max_jitter_m <= 0.2)) throw InputError(kSource, "max_jitter_m", "must be in [0, 0.2]");
  if (!(max_view_angle_deg > 0 && max_view_angle_deg <= 90)) {
    throw InputError(kSource, "max_view_angle_deg", "must be in (0, 90]");
  }
  if (!(rotation_noise_deg.minCoeff() > 0) || !rotation_noise_deg.allFinite()) {
    throw InputError(kSource, "rotation_noise_deg", "must be finite and > 0 for every axis");
  }
  if (!(translation_noise_mm.minCoeff() > 0) || !translation_noise_mm.allFinite()) {
    throw InputError(kSource, "translation_noise_mm", "must be finite and > 0 for every axis");
  }
  if (max_exchange_passes < 0 || max_exchange_passes > 100) {
    throw InputError(kSource, "max_exchange_passes", "must be in [0, 100]");
  }
  if (!(transition_budget_ms > 0) || !std::isfinite(transition_budget_ms)) {
    throw InputError(kSource, "transition_budget_ms", "must be finite and > 0");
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

StationPlan plan_calibration_stations(const Cell& cell, const RobotBodies& robot, const StationOptions& o) {
  o.validate();
  if (cell.sensor.calibration.mount != SensorMount::Hand) {
    throw InputError(cell.source, "sensor.calibration", "calibration stations need a hand-mounted sensor");
  }
  if (!cell.robot || !cell.ik) throw InputError(cell.source, "robot", "the cell has no robot or IK solver");
  const SensorInfo& sensor = cell.sensor;
  const double min_d = std::max(o.min_distance_m, sensor.min_range);
  const double max_d = std::min(o.max_distance_m, sensor.max_range);
  if (!(min_d <= max_d)) {
    throw InputError(kSource, "distance",
                     fmt("[%g, %g] m does not overlap the sensor's working range", o.min_distance_m, o.max_distance_m) +
                         fmt(" [%g, %g] m", sensor.min_range, sensor.max_range));
  }

  StationPlan plan;
  plan.base_from_target = o.base_from_target.value_or(default_calibration_target(cell));
  plan.flange_from_sensor = cell.sensor.calibration.sensor_pose;
  plan.start = !cell.scan_poses.empty() ? cell.scan_poses.front().joints : cell.home;
  plan.pool = o.pool;

  // The calibration runs with the bin emptied: its walls, floor and the cell's fixtures.
  const CollisionWorld world = planning_internal::cell_static_world(cell);
  RobotScratch scratch(robot, world);
  if (!cell.robot->within_limits(plan.start) || scratch.in_collision(plan.start)) {
    throw InputError(cell.source, cell.scan_poses.empty() ? "home" : "scan_poses",
                     "the tour's start configuration collides or is outside the joint limits");
  }

  // 1. The pool of views, with the nominal mount.
  SyntheticLogOptions g;
  g.poses = o.pool;
  g.seed = o.seed;
  g.mount = SensorMount::Hand;
  g.motion = SyntheticMotion::General;
  g.max_tilt_deg = o.max_tilt_deg;
  g.max_yaw_deg = o.max_yaw_deg;
  g.min_distance_m = min_d;
  g.max_distance_m = max_d;
  g.max_jitter_m = o.max_jitter_m;
  g.sensor_pose = plan.flange_from_sensor;
  g.target_pose = plan.base_from_target;
  const SyntheticLog drawn = generate_synthetic_log(g);
  HandEyeOptions noise;
  noise.rotation_noise_deg = o.rotation_noise_deg;
  noise.translation_noise_mm = o.translation_noise_mm;

  std::vector<View> views;
  std::vector<JointVector> solutions;
  const double tan_x = std::tan(sensor.fov_x_deg * kDeg / 2), tan_y = std::tan(sensor.fov_y_deg * kDeg / 2);
  for (const PoseSample& c : drawn.samples) {
    const Eigen::Vector3d p = c.sensor_from_target.translation();
    // The target's face normal (its z) against the line of sight, in the sensor frame.
    const Eigen::Vector3d normal = c.sensor_from_target.rotation().col(2);
    const double view_angle = std::acos(std::clamp(normal.dot(-p.normalized()), -1.0, 1.0)) / kDeg;
    if (p.z() < sensor.min_range || p.z() > sensor.max_range || std::abs(p.x() / p.z()) >= tan_x ||
        std::abs(p.y() / p.z()) >= tan_y || view_angle > o.max_view_angle_deg) {
      ++plan.out_of_view;
      continue;
    }
    cell.ik->solve(c.base_from_flange, &solutions);
    const JointVector* best = nullptr;
    bool reachable = false;
    double best_d = std::numeric_limits<double>::infinity();
    for (const JointVector& q : solutions) {
      if (!cell.robot->within_limits(q) || !poses_match(cell.base_from_flange(q), c.base_from_flange)) continue;
      reachable = true;
      const double d = (q - plan.start).norm();
      if (d < best_d && !scratch.in_collision(q)) {
        best_d = d;
        best = &q;
      }
    }
    if (!reachable) {
      ++plan.unreachable;
      continue;
    }
    if (best == nullptr) {
      ++plan.in_collision;
      continue;
    }
    View v;
    v.q = *best;
    v.base_from_flange = cell.base_from_flange(v.q);
    v.sensor_from_target = (v.base_from_flange * plan.flange_from_sensor).inverse() * plan.base_from_target;
    v.view_angle_deg = view_angle;
    v.info = hand_eye_pose_information(v.base_from_flange, SensorMount::Hand, plan.flange_from_sensor,
                                       plan.base_from_target, noise);
    views.push_back(std::move(v));
  }
  plan.usable = static_cast<int>(views.size());

  const GraspPlanner planner(robot);
  MotionOptions motion;
  motion.seed = o.seed;
  for (;;) {
    if (static_cast<int>(views.size()) < o.count) {
      const int worst = std::max({plan.out_of_view, plan.unreachable, plan.in_collision});
      const char* reason = worst == plan.out_of_view    ? "out of the sensor's view"
                           : worst == plan.unreachable ? "out of the robot's reach"
                                                       : "in collision";
      throw InputError(kSource, "count",
                       fmt("only %.0f usable views of %.0f drawn for %.0f stations", static_cast<double>(views.size()),
                           o.pool, o.count) +
                           " (most were " + reason + "): draw a larger pool, widen the tilts or distances, or move the target");
    }
    // 2. The design.
    const std::vector<size_t> chosen = o.selection == StationSelection::kOptimal
                                           ? optimal_design(views, o.count, o.max_exchange_passes)
                                           : random_design(views.size(), o.count, o.seed);
    // 3. The tour, then its motions.
    std::vector<const JointVector*> nodes{&plan.start};
    for (size_t i : chosen) nodes.push_back(&views[i].q);
    std::vector<std::vector<double>> cost(nodes.size(), std::vector<double>(nodes.size(), 0.0));
    for (size_t i = 0; i < nodes.size(); ++i) {
      for (size_t j = i + 1; j < nodes.size(); ++j) cost[i][j] = cost[j][i] = line_time(cell, *nodes[i], *nodes[j]);
    }
    const std::vector<size_t> tour = short_tour(cost);
    plan.transitions.clear();
    plan.tour_motion_time_s = 0;
    size_t failed = views.size();
    for (size_t k = 0; k + 1 < tour.size(); ++k) {
      const GraspPlan m = planner.plan_motion(*nodes[tour[k]], *nodes[tour[k + 1]], scratch, motion, o.transition_budget_ms);
      if (m.status != PlanStatus::kSolved) {
        failed = chosen[(tour[k + 1] != 0 ? tour[k + 1] : tour[k]) - 1];
        break;
      }
      plan.tour_motion_time_s += m.trajectory.duration();
      plan.transitions.push_back(m.trajectory);
    }
    if (failed != views.size()) {
      views.erase(views.begin() + static_cast<long>(failed));
      ++plan.dropped_for_transitions;
      continue;
    }
    plan.stations.clear();
    Info sum = Info::Zero();
    for (size_t k = 1; k + 1 < tour.size(); ++k) {
      const View& v = views[chosen[tour[k] - 1]];
      Station s;
      char id[32];
      std::snprintf(id, sizeof id, "s%02d", static_cast<int>(k));
      s.id = id;
      s.joints = v.q;
      s.base_from_flange = v.base_from_flange;
      s.sensor_from_target = v.sensor_from_target;
      s.view_angle_deg = v.view_angle_deg;
      plan.stations.push_back(s);
      sum += v.info;
    }
    plan.predicted = predict_hand_eye(sum, SensorMount::Hand);
    return plan;
  }
}

std::string format_station_template(const StationPlan& plan) {
  std::string out =
      "# binpick calibration stations: drive the robot to each row's joints (rad) in order, and log\n"
      "# the flange pose it reports (base_flange_*, here the planned one) and the target pose the\n"
      "# sensor measures (sensor_target_*, left empty) at each stop; then binpick calibrate --poses.\n";
  const std::vector<std::string>& names = pose_log_columns();
  for (size_t i = 0; i < names.size(); ++i) out += (i ? "," : "") + names[i];
  const long dof = plan.stations.empty() ? 0 : plan.stations.front().joints.size();
  for (long j = 0; j < dof; ++j) out += ",joint_" + std::to_string(j + 1);
  out += "\n";
  char buf[64];
  for (const Station& s : plan.stations) {
    out += s.id;
    const Eigen::Vector3d t = s.base_from_flange.translation();
    const auto q = quat_wxyz(s.base_from_flange);
    for (double v : {t.x(), t.y(), t.z(), q[0], q[1], q[2], q[3]}) {
      std::snprintf(buf, sizeof buf, ",%.17g", v);
      out += buf;
    }
    out += ",,,,,,,";
    for (long j = 0; j < s.joints.size(); ++j) {
      std::snprintf(buf, sizeof buf, ",%.17g", s.joints[j]);
      out += buf;
    }
    out += "\n";
  }
  return out;
}

void write_station_template(const StationPlan& plan, const std::string& path) {
  write_file_atomically(path, format_station_template(plan));
}

}  // namespace binpick
