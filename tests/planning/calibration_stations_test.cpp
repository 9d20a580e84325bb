// Calibration stations: usable views, an optimal design that beats random stations on
// the same pool, a tour of planned collision-free transitions, and the pose-log template.
#include "binpick/planning/calibration_stations.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "binpick/calibration/pose_log.h"
#include "binpick/core/error.h"
#include "binpick/planning/grasp_planner.h"
#include "planning/planning_scenes.h"

namespace binpick {
namespace {

using testing::planning_data;

constexpr double kDeg = M_PI / 180.0;

StationOptions small(int count, int pool, std::uint64_t seed) {
  StationOptions o;
  o.count = count;
  o.pool = pool;
  o.seed = seed;
  return o;
}

const StationPlan& optimal_plan() {
  static const StationPlan plan =
      plan_calibration_stations(planning_data().cell, *planning_data().robot, small(20, 1000, 1));
  return plan;
}

TEST(CalibrationStations, EveryStationSeesTheTargetIsReachableAndFree) {
  const Cell& cell = planning_data().cell;
  const StationPlan& plan = optimal_plan();
  ASSERT_EQ(plan.stations.size(), 20u);
  EXPECT_EQ(plan.pool, 1000);
  EXPECT_GE(plan.usable, 20);
  EXPECT_EQ(plan.usable + plan.out_of_view + plan.unreachable + plan.in_collision, plan.pool);
  const CollisionWorld world(cell.bin, cell.static_geometry, BinMap(cell.bin));
  RobotScratch scratch(*planning_data().robot, world);
  std::set<std::string> ids;
  for (const Station& s : plan.stations) {
    SCOPED_TRACE(s.id);
    EXPECT_TRUE(ids.insert(s.id).second);
    ASSERT_EQ(s.joints.size(), cell.robot->dof());
    EXPECT_TRUE(cell.robot->within_limits(s.joints));
    EXPECT_TRUE(cell.base_from_flange(s.joints).isApprox(s.base_from_flange, 1e-9));
    EXPECT_FALSE(scratch.in_collision(s.joints));
    // The target in the working range and field of view of the (nominal) sensor.
    const Pose sensor_from_target = (s.base_from_flange * plan.flange_from_sensor).inverse() * plan.base_from_target;
    EXPECT_TRUE(sensor_from_target.isApprox(s.sensor_from_target, 1e-9));
    const Eigen::Vector3d p = sensor_from_target.translation();
    EXPECT_GE(p.z(), cell.sensor.min_range);
    EXPECT_LE(p.z(), cell.sensor.max_range);
    EXPECT_LT(std::abs(p.x() / p.z()), std::tan(cell.sensor.fov_x_deg * kDeg / 2));
    EXPECT_LT(std::abs(p.y() / p.z()), std::tan(cell.sensor.fov_y_deg * kDeg / 2));
    EXPECT_LE(s.view_angle_deg, StationOptions{}.max_view_angle_deg);
  }
  ASSERT_TRUE(plan.predicted.observable);
  EXPECT_GT(plan.predicted.rotation_std_deg.minCoeff(), 0);
  EXPECT_GT(plan.predicted.translation_std_mm.minCoeff(), 0);
}

TEST(CalibrationStations, TheTourIsPlannedAndPassesTheIndependentDenseCheck) {
  const Cell& cell = planning_data().cell;
  const StationPlan& plan = optimal_plan();
  ASSERT_EQ(plan.transitions.size(), plan.stations.size() + 1);
  const GraspPlanner planner(*planning_data().robot);
  const CollisionWorld world(cell.bin, cell.static_geometry, BinMap(cell.bin));
  RobotScratch scratch(*planning_data().robot, world);
  double total = 0;
  for (size_t k = 0; k < plan.transitions.size(); ++k) {
    SCOPED_TRACE(k);
    const Trajectory& t = plan.transitions[k];
    const JointVector& from = k == 0 ? plan.start : plan.stations[k - 1].joints;
    const JointVector& to = k == plan.stations.size() ? plan.start : plan.stations[k].joints;
    ASSERT_FALSE(t.empty());
    EXPECT_LT((t.waypoints.front() - from).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((t.waypoints.back() - to).cwiseAbs().maxCoeff(), 1e-12);
    // Four times finer than the planner's own check.
    const TrajectoryCheck c = planner.check(t, from, scratch, 0.0025);
    EXPECT_TRUE(c.ok) << c.problem;
    total += t.duration();
  }
  EXPECT_NEAR(plan.tour_motion_time_s, total, 1e-9);
  EXPECT_GT(total, 0);
  // The tour is ordered: visiting the same stations interleaved (every other one first)
  // takes longer, on the rest-to-rest times of the joint-space lines.
  const auto tour_time = [&](const std::vector<size_t>& order) {
    double sum = 0;
    JointVector at = plan.start;
    for (size_t k : order) {
      Trajectory t;
      append_waypoint(&t, at, TrajectoryStage::kTransfer);
      append_waypoint(&t, plan.stations[k].joints, TrajectoryStage::kTransfer);
      time_parameterize(&t, cell.max_velocity, cell.max_acceleration);
      sum += t.duration();
      at = plan.stations[k].joints;
    }
    return sum;
  };
  std::vector<size_t> in_order, interleaved;
  for (size_t k = 0; k < plan.stations.size(); ++k) in_order.push_back(k);
  for (size_t k = 0; k < plan.stations.size(); k += 2) interleaved.push_back(k);
  for (size_t k = 1; k < plan.stations.size(); k += 2) interleaved.push_back(k);
  EXPECT_LT(tour_time(in_order), tour_time(interleaved));
}

TEST(CalibrationStations, TheDesignBeatsRandomStationsAndNearsTheBound) {
  // Same pool (seed), same count, same stated noise; over several pools. The rotation of
  // the sensor about an axis cannot be known better than sigma / sqrt(n) (its rotation
  // measured directly n times, the target's pose known): the design must come close.
  for (std::uint64_t seed : {1, 2, 3}) {
    SCOPED_TRACE(seed);
    StationOptions o = small(20, 1000, seed);
    const StationPlan best = seed == 1 ? optimal_plan()
                                       : plan_calibration_stations(planning_data().cell, *planning_data().robot, o);
    o.selection = StationSelection::kRandom;
    const StationPlan random = plan_calibration_stations(planning_data().cell, *planning_data().robot, o);
    ASSERT_TRUE(best.predicted.observable);
    ASSERT_TRUE(random.predicted.observable);
    EXPECT_EQ(best.usable, random.usable);
    for (int k = 0; k < 3; ++k) {
      EXPECT_LT(best.predicted.rotation_std_deg(k), random.predicted.rotation_std_deg(k)) << k;
      EXPECT_LT(best.predicted.translation_std_mm(k), random.predicted.translation_std_mm(k)) << k;
    }
    EXPECT_LT(1.2 * best.predicted.rotation_std_deg.norm(), random.predicted.rotation_std_deg.norm());
    EXPECT_LT(1.2 * best.predicted.translation_std_mm.norm(), random.predicted.translation_std_mm.norm());
    const double bound = o.rotation_noise_deg.x() / std::sqrt(20.0);
    EXPECT_LT(best.predicted.rotation_std_deg.head<2>().maxCoeff(), 1.1 * bound);
  }
}

TEST(CalibrationStations, AFixtureInTheWayIsAvoided) {
  // A beam over the bin at the height the flange passes: views whose arm or tool would
  // hit it are rejected, and no station or transition touches it.
  Cell cell = planning_data().cell;
  const Pose& bin = cell.bin.base_from_bin;
  Pose at = bin;
  at.translation() += Eigen::Vector3d(0.0, 0.15, 0.75);
  cell.static_geometry.push_back(testing::box_at("beam", at, Eigen::Vector3d(1.2, 0.08, 0.08)));
  const RobotBodies robot(cell);
  const StationPlan plan = plan_calibration_stations(cell, robot, small(12, 600, 4));
  EXPECT_GT(plan.in_collision, 0);
  const CollisionWorld world(cell.bin, cell.static_geometry, BinMap(cell.bin));
  RobotScratch scratch(robot, world);
  const GraspPlanner planner(robot);
  for (const Station& s : plan.stations) EXPECT_FALSE(scratch.in_collision(s.joints)) << s.id;
  for (size_t k = 0; k < plan.transitions.size(); ++k) {
    const JointVector& from = k == 0 ? plan.start : plan.stations[k - 1].joints;
    const TrajectoryCheck c = planner.check(plan.transitions[k], from, scratch, 0.0025);
    EXPECT_TRUE(c.ok) << k << ": " << c.problem;
  }
}

TEST(CalibrationStations, SameOptionsSameStationsOtherSeedOthers) {
  const StationOptions o = small(8, 300, 7);
  const StationPlan a = plan_calibration_stations(planning_data().cell, *planning_data().robot, o);
  const StationPlan b = plan_calibration_stations(planning_data().cell, *planning_data().robot, o);
  EXPECT_EQ(format_station_template(a), format_station_template(b));
  EXPECT_EQ(a.tour_motion_time_s, b.tour_motion_time_s);
  StationOptions other = o;
  other.seed = 8;
  const StationPlan c = plan_calibration_stations(planning_data().cell, *planning_data().robot, other);
  EXPECT_NE(format_station_template(a), format_station_template(c));
}

TEST(CalibrationStations, TheTemplateIsAPoseLogOnceTheControllerFillsItIn) {
  const StationPlan plan = plan_calibration_stations(planning_data().cell, *planning_data().robot, small(6, 200, 3));
  const std::string csv = format_station_template(plan);
  // Unfilled: a clear error naming the line and the column.
  try {
    parse_pose_log(csv, "stations.csv");
    FAIL() << "an unfilled template parsed";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("stations.csv"), std::string::npos) << m;
    EXPECT_NE(m.find("sensor_target_x"), std::string::npos) << m;
    EXPECT_NE(m.find("empty"), std::string::npos) << m;
  }
  // Filled with what the sensor sees: read back without warnings, flange poses intact.
  std::string filled;
  size_t row = 0;
  size_t pos = 0;
  while (pos < csv.size()) {
    const size_t end = csv.find('\n', pos);
    std::string line = csv.substr(pos, end - pos);
    pos = end + 1;
    const size_t gap = line.find(",,,,,,,");
    if (line[0] != '#' && gap != std::string::npos) {
      const Pose& t = plan.stations[row++].sensor_from_target;
      const auto q = quat_wxyz(t);
      char buf[256];
      std::snprintf(buf, sizeof buf, ",%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g", t.translation().x(),
                    t.translation().y(), t.translation().z(), q[0], q[1], q[2], q[3]);
      line = line.substr(0, gap) + buf + line.substr(gap + 7);
    }
    filled += line + "\n";
  }
  ASSERT_EQ(row, plan.stations.size());
  const PoseLog log = parse_pose_log(filled, "stations.csv");
  EXPECT_TRUE(log.warnings.empty()) << log.warnings.front();
  ASSERT_EQ(log.samples.size(), plan.stations.size());
  for (size_t k = 0; k < log.samples.size(); ++k) {
    EXPECT_EQ(log.samples[k].id, plan.stations[k].id);
    EXPECT_TRUE(log.samples[k].base_from_flange.isApprox(plan.stations[k].base_from_flange, 1e-12));
  }
}

TEST(CalibrationStations, BadOptionsAndImpossibleRequestsAreInputErrors) {
  const Cell& cell = planning_data().cell;
  const RobotBodies& robot = *planning_data().robot;
  auto throws = [&](auto&& edit) {
    StationOptions o = small(6, 100, 1);
    edit(o);
    EXPECT_THROW(plan_calibration_stations(cell, robot, o), InputError);
  };
  throws([](StationOptions& o) { o.count = 2; });
  throws([](StationOptions& o) { o.pool = 3; });
  throws([](StationOptions& o) { o.max_tilt_deg = 75; });
  throws([](StationOptions& o) { o.min_distance_m = 0.7, o.max_distance_m = 0.6; });
  throws([](StationOptions& o) { o.rotation_noise_deg.x() = 0; });
  throws([](StationOptions& o) { o.translation_noise_mm.z() = std::nan(""); });
  throws([](StationOptions& o) { o.max_view_angle_deg = 0; });
  // Out of reach: the error names the counts and the reason.
  StationOptions o = small(6, 100, 1);
  Pose far = Pose::Identity();
  far.translation() = Eigen::Vector3d(3.0, 0, 0);
  o.base_from_target = far;
  try {
    plan_calibration_stations(cell, robot, o);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("only 0 usable views of 100"), std::string::npos) << m;
    EXPECT_NE(m.find("reach"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace binpick
