#include "binpick/planning/trajectory.h"

#include <gtest/gtest.h>

#include <random>

#include "binpick/planning/grasp_planner.h"
#include "planning/planning_scenes.h"
#include "planning/sweep_bounds.h"

namespace binpick {
namespace {

Trajectory random_trajectory(std::mt19937_64& rng, int transfer, int approach) {
  std::uniform_real_distribution<double> big(-0.8, 0.8), small(-0.02, 0.02);
  Trajectory t;
  JointVector q = JointVector::Zero(6);
  append_waypoint(&t, q, TrajectoryStage::kTransfer);
  for (int k = 0; k < transfer; ++k) {
    for (int j = 0; j < 6; ++j) q[j] += big(rng);
    append_waypoint(&t, q, TrajectoryStage::kTransfer);
  }
  for (int k = 0; k < approach; ++k) {
    for (int j = 0; j < 6; ++j) q[j] += small(rng);
    append_waypoint(&t, q, TrajectoryStage::kApproach);
  }
  return t;
}

TEST(TimeLaw, RespectsVelocityAndAccelerationLimits) {
  const std::vector<double> v = {3.0, 2.5, 3.5, 5.0, 5.5, 7.0}, a = {16, 13, 16, 18, 18, 29};
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    Trajectory t = random_trajectory(rng, 1 + trial % 4, trial % 3 == 0 ? 0 : 15);
    time_parameterize(&t, v, a);
    ASSERT_EQ(t.times.size(), t.waypoints.size());
    EXPECT_GT(t.duration(), 0);
    for (size_t k = 1; k < t.times.size(); ++k) EXPECT_GT(t.times[k], t.times[k - 1]);
    // The waypoints are reached at their times.
    for (size_t k = 0; k < t.waypoints.size(); ++k) {
      EXPECT_LT((t.position_at(t.times[k]) - t.waypoints[k]).cwiseAbs().maxCoeff(), 1e-9) << k;
    }
    // Sampled velocity within limits everywhere; acceleration (finite differences of the
    // velocity) within limits on transfer segments, where each segment is rest to rest.
    const double dt = 1e-4;
    JointVector v0, v1;
    for (double s = 0; s + dt < t.duration(); s += dt * 7) {
      t.position_at(s, &v0);
      t.position_at(s + dt, &v1);
      for (int j = 0; j < 6; ++j) {
        EXPECT_LE(std::abs(v0[j]), v[static_cast<size_t>(j)] * (1 + 1e-9)) << "t " << s << " joint " << j;
      }
      const bool transfer = s + dt < t.times[static_cast<size_t>(t.stage_begin(TrajectoryStage::kApproach) < 0
                                                                     ? t.waypoints.size() - 1
                                                                     : t.stage_begin(TrajectoryStage::kApproach))];
      if (transfer) {
        for (int j = 0; j < 6; ++j) {
          EXPECT_LE(std::abs(v1[j] - v0[j]) / dt, a[static_cast<size_t>(j)] * (1 + 1e-3) + 1e-6) << "t " << s;
        }
      }
    }
    // Rest to rest: zero velocity at the ends.
    t.position_at(0, &v0);
    EXPECT_EQ(v0.cwiseAbs().maxCoeff(), 0);
  }
}

TEST(TimeLaw, SlowestJointSetsTheSegmentTime) {
  Trajectory t;
  JointVector q = JointVector::Zero(2);
  append_waypoint(&t, q, TrajectoryStage::kTransfer);
  q << 2.0, 0.1;  // joint 1: long trapezoid at v = 1, a = 1 -> 2/1 + 1/1 = 3 s
  append_waypoint(&t, q, TrajectoryStage::kTransfer);
  time_parameterize(&t, {1.0, 1.0}, {1.0, 1.0});
  EXPECT_NEAR(t.duration(), 3.0, 1e-12);
  q << 2.0, 0.1 + 0.25;  // triangle: 2 sqrt(0.25 / 1) = 1 s
  append_waypoint(&t, q, TrajectoryStage::kTransfer);
  time_parameterize(&t, {1.0, 1.0}, {1.0, 1.0});
  EXPECT_NEAR(t.duration(), 4.0, 1e-12);
  EXPECT_NEAR(t.path_length(), std::sqrt(4.0 + 0.01) + 0.25, 1e-12);
  // A repeated waypoint is dropped.
  append_waypoint(&t, q, TrajectoryStage::kApproach);
  EXPECT_EQ(t.waypoints.size(), 3u);
  // timed_path: the same path as one stage, timed alike.
  const Trajectory same = timed_path(t.waypoints, TrajectoryStage::kPlace, {1.0, 1.0}, {1.0, 1.0});
  EXPECT_EQ(same.waypoints, t.waypoints);
  EXPECT_EQ(same.segment_stage, std::vector<TrajectoryStage>(2, TrajectoryStage::kPlace));
  EXPECT_NEAR(same.duration(), 4.0, 1e-12);
  EXPECT_NEAR(timed_path({q}, TrajectoryStage::kPlace, {1.0, 1.0}, {1.0, 1.0}).duration(), 0.0, 0.0);
}

// Oracle: the sweep bound is never below the true motion of the bodies' corner points
// along a straight joint-space segment.
TEST(SweepBounds, BoundTheTrueMotionOfEveryBodyPoint) {
  auto& d = testing::planning_data();
  const GraspPlanner planner(*d.robot);
  const auto bounds = planning_internal::compute_sweep_bounds(*d.robot);
  for (double r : planner.joint_radii()) EXPECT_GT(r, 0.05);
  std::mt19937_64 rng(3);
  std::vector<std::vector<Eigen::Vector3d>> points(d.robot->bodies().size());
  for (size_t b = 0; b < points.size(); ++b) {
    for (const PlacedShape& s : d.robot->bodies().body(b).shapes) planning_internal::shape_points(s, &points[b]);
  }
  std::vector<Pose> p0, p1;
  double tightest = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const JointVector a = random_configuration(*d.cell.robot, rng);
    JointVector b = a;
    std::uniform_real_distribution<double> step(-0.05, 0.05);
    for (int j = 0; j < b.size(); ++j) b[j] += step(rng);
    const double bound = planner.sweep_bound(a, b);
    d.robot->body_poses(a, &p0);
    d.robot->body_poses(b, &p1);
    for (size_t body = 0; body < points.size(); ++body) {
      double per_body = 0;
      for (int i = 0; i < a.size(); ++i) per_body += bounds.radius[body][static_cast<size_t>(i)] * std::abs(b[i] - a[i]);
      EXPECT_LE(per_body, bound + 1e-12);
      for (const auto& p : points[body]) {
        // The chord is shorter than the arc; the arc is what the bound covers.
        const double moved = ((p1[body] * p) - (p0[body] * p)).norm();
        EXPECT_LE(moved, per_body + 1e-9) << "body " << body << " trial " << trial;
        tightest = std::max(tightest, moved / bound);
      }
    }
  }
  // Not absurdly loose either: some point moves at least a fifth of the bound.
  EXPECT_GT(tightest, 0.2);
}

}  // namespace
}  // namespace binpick
