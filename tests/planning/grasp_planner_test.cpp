#include "binpick/planning/grasp_planner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <thread>

#include "binpick/core/error.h"
#include "planning/leg_planning.h"
#include "planning/motion_checker.h"
#include "planning/planning_scenes.h"
#include "planning/sweep_bounds.h"
#include "planning/transfer_roadmap.h"

namespace binpick {
namespace {

using testing::box_at;
using testing::flat_in_bin;
using testing::planning_data;
using testing::scan_joints;
using planning_internal::MotionChecker;
using testing::scene_with;

// One pick: the scene, its pick world and the filter's verdict.
struct Pick {
  PickScene scene;
  CollisionWorld world;
  GraspFilterResult filtered;
};

Pick make_pick(const ObjectModel& part, const Pose& pose, const std::vector<PlacedShape>& obstacles = {}) {
  auto& d = planning_data();
  PickScene scene = scene_with(d.cell, part, pose, obstacles);
  CollisionWorld world = make_pick_world(scene.world, part, pose, 0.003);
  RobotScratch scratch(*d.robot, world);
  GraspFilterOptions fo;
  fo.reference = scan_joints();
  GraspFilterResult r = GraspFilter(*d.robot, fo).filter(part, pose, scratch);
  return Pick{std::move(scene), std::move(world), std::move(r)};
}

const FeasibleGrasp* find_feasible(const GraspFilterResult& r, int grasp_index) {
  for (const FeasibleGrasp& f : r.feasible) {
    if (f.grasp_index == grasp_index) return &f;
  }
  return nullptr;
}

GraspPlan plan(const Pick& pick, const ObjectModel& part, const FeasibleGrasp& f, const MotionOptions& o = {},
               double budget_ms = 2000) {
  auto& d = planning_data();
  RobotScratch scratch(*d.robot, pick.world);
  const GraspPlanner planner(*d.robot);
  return planner.plan(part.grasps.grasps[static_cast<size_t>(f.grasp_index)], f, scan_joints(), scratch, o, budget_ms);
}

const Pose kPartPose() { return flat_in_bin(planning_data().cell, planning_data().part, 0.03, -0.02, 0.4); }

// An obstacle on the straight joint-space line from the scan configuration to the
// pre-grasp of `f`: a 6 cm cube around the TCP where the line passes well above the
// lift (the vertical way in and out stays free), so only the transfer must detour.
PlacedShape blocker(const FeasibleGrasp& f, const ObjectModel& part) {
  auto& d = planning_data();
  const TcpInfo& tcp = d.cell.tool.tcp(part.grasps.grasps[static_cast<size_t>(f.grasp_index)].tool);
  const double lift_top = f.base_from_tcp.translation().z() + 0.10 + 0.25;  // lifted tool and wrist
  for (double u = 0.5; u > 0.05; u -= 0.05) {
    const JointVector q = scan_joints() + u * (f.q_pregrasp - scan_joints());
    Pose p = Pose::Identity();
    p.translation() = d.cell.base_from_tcp(q, tcp).translation();
    if (p.translation().z() - 0.03 > lift_top) return box_at("blocker", p, Eigen::Vector3d::Constant(0.06));
  }
  ADD_FAILURE() << "the straight line never passes above the lift";
  return box_at("blocker", Pose::Identity(), Eigen::Vector3d::Constant(0.01));
}

// The scene every detour test plans in: the free scene's first feasible grasp with an
// obstacle on its direct line (grasp_index -1 when the free scene has no feasible grasp).
struct BlockedPick {
  Pick pick;
  int grasp_index = -1;
};
BlockedPick blocked_pick() {
  auto& d = planning_data();
  const Pick free = make_pick(d.part, kPartPose());
  if (free.filtered.feasible.empty()) return {make_pick(d.part, kPartPose()), -1};
  const FeasibleGrasp& first = free.filtered.feasible.front();
  return {make_pick(d.part, kPartPose(), {blocker(first, d.part)}), first.grasp_index};
}

TEST(GraspPlanner, FreeSceneTakesTheDirectLineAndEndsAtTheLift) {
  auto& d = planning_data();
  const Pick pick = make_pick(d.part, kPartPose());
  ASSERT_FALSE(pick.filtered.feasible.empty());
  const FeasibleGrasp& f = pick.filtered.feasible.front();
  const GraspPlan p = plan(pick, d.part, f);
  ASSERT_EQ(p.status, PlanStatus::kSolved) << p.message;
  EXPECT_TRUE(p.direct);
  const Trajectory& t = p.trajectory;
  EXPECT_EQ(t.waypoints.front(), scan_joints());
  // Stages in order: transfer, approach, retreat.
  ASSERT_GE(t.stage_begin(TrajectoryStage::kApproach), 1);
  EXPECT_GT(t.stage_begin(TrajectoryStage::kRetreat), t.stage_begin(TrajectoryStage::kApproach));
  const TcpInfo& tcp = d.cell.tool.tcp(d.part.grasps.grasps[static_cast<size_t>(f.grasp_index)].tool);
  const auto& grasp_q = t.waypoints[static_cast<size_t>(t.stage_begin(TrajectoryStage::kRetreat))];
  EXPECT_LT(translation_distance(d.cell.base_from_tcp(grasp_q, tcp), f.base_from_tcp), 1e-6);
  Pose lift = f.base_from_tcp;
  lift.translation().z() += 0.10;
  EXPECT_LT(translation_distance(d.cell.base_from_tcp(t.waypoints.back(), tcp), lift), 1e-6);
  EXPECT_LT(rotation_distance(d.cell.base_from_tcp(t.waypoints.back(), tcp), lift), 1e-6);
  // Consecutive approach/retreat waypoints stay on one IK branch.
  for (size_t k = static_cast<size_t>(t.stage_begin(TrajectoryStage::kApproach)); k + 1 < t.waypoints.size(); ++k) {
    EXPECT_LE((t.waypoints[k + 1] - t.waypoints[k]).cwiseAbs().maxCoeff(), 0.25);
  }
  EXPECT_GT(t.duration(), 0.0);
  EXPECT_NEAR(t.times.back(), t.duration(), 0);
}

TEST(GraspPlanner, DetoursAroundAnObstacleOnTheDirectLine) {
  auto& d = planning_data();
  const Pick free = make_pick(d.part, kPartPose());
  ASSERT_FALSE(free.filtered.feasible.empty());
  const Pick pick = make_pick(d.part, kPartPose(), {blocker(free.filtered.feasible.front(), d.part)});
  const FeasibleGrasp* f = find_feasible(pick.filtered, free.filtered.feasible.front().grasp_index);
  ASSERT_NE(f, nullptr) << "the obstacle must leave the grasp itself feasible";
  const GraspPlan p = plan(pick, d.part, *f);
  ASSERT_EQ(p.status, PlanStatus::kSolved) << p.message;
  EXPECT_FALSE(p.direct);
  EXPECT_GE(p.trajectory.stage_begin(TrajectoryStage::kApproach), 2) << "a detour has an intermediate waypoint";

  // The independent check agrees with the result, and rejects the straight line the
  // planner had to avoid (an injected bad trajectory).
  RobotScratch scratch(*d.robot, pick.world);
  const GraspPlanner planner(*d.robot);
  EXPECT_TRUE(planner.check(p.trajectory, scan_joints(), scratch, 0.005).ok);
  Trajectory bad;
  append_waypoint(&bad, scan_joints(), TrajectoryStage::kTransfer);
  append_waypoint(&bad, f->q_pregrasp, TrajectoryStage::kTransfer);
  time_parameterize(&bad, d.cell.max_velocity, d.cell.max_acceleration);
  const TrajectoryCheck c = planner.check(bad, scan_joints(), scratch, 0.005);
  EXPECT_FALSE(c.ok);
  EXPECT_EQ(c.segment, 0);
  EXPECT_NE(c.problem.find("collides"), std::string::npos) << c.problem;
}

// The blocker leaves the way in from above free: the transfer joins it (over the
// pre-grasp at the scan's height, then straight down) instead of asking the planner.
// Unsimplified, every waypoint after the start lies on that vertical line; without the
// option the planner detours, at the cost of more checks.
// The robot turned aside from the scan pose (joint 1 by 0.9 rad), its TCP as high: a
// transfer start from which the straight joint-space line to a pre-grasp sweeps across
// the bin diagonally.
JointVector turned_start() {
  JointVector q = scan_joints();
  q[0] += 0.9;
  return q;
}

// An obstacle on the straight joint-space line from `start` to the pre-grasp of `f`,
// where the line is halfway down from the start's TCP height to the pre-grasp's, and
// how far that point lies from the vertical above the pre-grasp.
std::pair<PlacedShape, double> halfway_down(const JointVector& start, const FeasibleGrasp& f, const ObjectModel& part) {
  auto& d = planning_data();
  const TcpInfo& tcp = d.cell.tool.tcp(part.grasps.grasps[static_cast<size_t>(f.grasp_index)].tool);
  const Eigen::Vector3d pre = d.cell.base_from_tcp(f.q_pregrasp, tcp).translation();
  const double mid_z = (d.cell.base_from_tcp(start, tcp).translation().z() + pre.z()) / 2;
  Pose p = Pose::Identity();
  for (double u = 0.02; u < 1; u += 0.02) {
    p.translation() = d.cell.base_from_tcp(start + u * (f.q_pregrasp - start), tcp).translation();
    if (p.translation().z() < mid_z) break;
  }
  return {box_at("halfway", p, Eigen::Vector3d::Constant(0.04)), (p.translation() - pre).head<2>().norm()};
}

// An obstacle halfway down the direct line, away from the vertical above the
// pre-grasp: the transfer joins the way in from above (over the pre-grasp at the
// start's TCP height, then straight down) instead of asking the planner. Unsimplified,
// every waypoint after the start lies on that vertical; without the option the planner
// detours, at the cost of more checks.
TEST(GraspPlanner, ABlockedTransferComesInFromAboveThePreGraspBeforeThePlanner) {
  auto& d = planning_data();
  const JointVector start = turned_start();
  const Pick free = make_pick(d.part, kPartPose());
  ASSERT_FALSE(free.filtered.feasible.empty());
  const FeasibleGrasp& first = free.filtered.feasible.front();
  const auto [obstacle, off_vertical] = halfway_down(start, first, d.part);
  ASSERT_GT(off_vertical, 0.15) << "the direct line must pass far from the way down";
  const Pick pick = make_pick(d.part, kPartPose(), {obstacle});
  const FeasibleGrasp* f = find_feasible(pick.filtered, first.grasp_index);
  ASSERT_NE(f, nullptr) << "the obstacle must leave the grasp itself feasible";
  RobotScratch scratch(*d.robot, pick.world);
  const planning_internal::SweepBounds bounds = planning_internal::compute_sweep_bounds(*d.robot);
  MotionChecker checker(scratch, *d.cell.robot, bounds.joint_radius, 0.005);
  ASSERT_TRUE(checker.valid(start));
  ASSERT_FALSE(checker.motion(start, f->q_pregrasp)) << "the direct line must be blocked";

  const GraspPlanner planner(*d.robot);
  const Grasp& grasp = d.part.grasps.grasps[static_cast<size_t>(f->grasp_index)];
  const TcpInfo& tcp = d.cell.tool.tcp(grasp.tool);
  MotionOptions o;
  o.simplify = false;
  const GraspPlan p = planner.plan(grasp, *f, start, scratch, o, 2000);
  ASSERT_EQ(p.status, PlanStatus::kSolved) << p.message;
  EXPECT_FALSE(p.direct);
  EXPECT_TRUE(p.transfer_from_above) << p.message;
  EXPECT_NE(p.message.find("from above"), std::string::npos) << p.message;
  const Trajectory& t = p.trajectory;
  const int approach = t.stage_begin(TrajectoryStage::kApproach);
  ASSERT_GE(approach, 2) << "the join and the way down";
  const Pose pre = d.cell.base_from_tcp(t.waypoints[static_cast<size_t>(approach)], tcp);
  const double top_z = d.cell.base_from_tcp(start, tcp).translation().z();
  for (int k = 1; k < approach; ++k) {
    const Pose at = d.cell.base_from_tcp(t.waypoints[static_cast<size_t>(k)], tcp);
    EXPECT_LT((at.translation() - pre.translation()).head<2>().norm(), 1e-6) << "waypoint " << k;
    EXPECT_GT(at.translation().z(), pre.translation().z()) << "waypoint " << k;
    EXPECT_LT(at.translation().z(), top_z + 1e-6) << "waypoint " << k;
    EXPECT_LT(rotation_distance(at, pre), 1e-6) << "waypoint " << k;
  }
  EXPECT_TRUE(planner.check(t, start, scratch, 0.0025).ok) << "densely, at half the resolution";

  o.ways_from_above = false;
  const GraspPlan planned = planner.plan(grasp, *f, start, scratch, o, 2000);
  ASSERT_EQ(planned.status, PlanStatus::kSolved) << planned.message;
  EXPECT_FALSE(planned.transfer_from_above);
  EXPECT_FALSE(planned.direct);
  EXPECT_LT(p.state_checks, planned.state_checks);
}

// With the way in from above off and a roadmap given, the blocked transfer goes through
// the roadmap (built in the static world, checked in this pick's) before the planner is
// asked, and the whole plan passes the dense check; without it the planner plans.
TEST(GraspPlanner, ABlockedTransferGoesThroughTheRoadmapBeforeThePlanner) {
  auto& d = planning_data();
  const BlockedPick b = blocked_pick();
  ASSERT_GE(b.grasp_index, 0);
  const FeasibleGrasp* f = find_feasible(b.pick.filtered, b.grasp_index);
  ASSERT_NE(f, nullptr);
  const planning_internal::SweepBounds bounds = planning_internal::compute_sweep_bounds(*d.robot);
  const BinMap empty(d.cell.bin);
  const CollisionWorld static_world(d.cell.bin, d.cell.static_geometry, empty);
  RobotScratch static_scratch(*d.robot, static_world);
  MotionChecker static_checker(static_scratch, *d.cell.robot, bounds.joint_radius, 0.005);
  TransferRoadmapOptions ro;
  ro.ik_nodes = ro.uniform_nodes = 150;
  MotionOptions o;
  o.ways_from_above = false;
  o.roadmap = std::make_shared<const TransferRoadmap>(static_checker, d.cell, bounds.joint_radius,
                                                      std::vector<JointVector>{scan_joints()}, ro);
  const GraspPlan p = plan(b.pick, d.part, *f, o);
  ASSERT_EQ(p.status, PlanStatus::kSolved) << p.message;
  EXPECT_FALSE(p.direct);
  EXPECT_TRUE(p.transfer_roadmap) << p.message;
  EXPECT_NE(p.message.find("through the cell's roadmap"), std::string::npos) << p.message;
  RobotScratch scratch(*d.robot, b.pick.world);
  const GraspPlanner planner(*d.robot);
  EXPECT_TRUE(planner.check(p.trajectory, scan_joints(), scratch, 0.0025).ok) << "densely, at half the resolution";
  o.roadmap.reset();
  const GraspPlan planned = plan(b.pick, d.part, *f, o);
  ASSERT_EQ(planned.status, PlanStatus::kSolved) << planned.message;
  EXPECT_FALSE(planned.transfer_roadmap);
  EXPECT_NE(planned.message.find(o.planner + " transfer"), std::string::npos) << planned.message;
}

// A map-only check (a kept way's, checked in full once) leaves out the static geometry
// and the robot itself, but not the map: a motion through a static box passes it, one
// that takes the tool into the part in the map does not.
TEST(GraspPlanner, AMapOnlyCheckLeavesOutAllButTheMap) {
  auto& d = planning_data();
  const Pick free = make_pick(d.part, kPartPose());
  ASSERT_FALSE(free.filtered.feasible.empty());
  const Pick pick = make_pick(d.part, kPartPose(), {blocker(free.filtered.feasible.front(), d.part)});
  const FeasibleGrasp* f = find_feasible(pick.filtered, free.filtered.feasible.front().grasp_index);
  ASSERT_NE(f, nullptr);
  RobotScratch scratch(*d.robot, pick.world);
  const GraspPlanner planner(*d.robot);
  using Scope = GraspPlanner::CheckScope;
  auto line = [&](const JointVector& to) {
    Trajectory t;
    append_waypoint(&t, scan_joints(), TrajectoryStage::kTransfer);
    append_waypoint(&t, to, TrajectoryStage::kTransfer);
    time_parameterize(&t, d.cell.max_velocity, d.cell.max_acceleration);
    return t;
  };
  const Trajectory through_box = line(f->q_pregrasp);
  EXPECT_FALSE(planner.check(through_box, scan_joints(), scratch, 0.005).ok);
  const TrajectoryCheck map_only = planner.check(through_box, scan_joints(), scratch, 0.005, nullptr, Scope::kMapOnly);
  EXPECT_TRUE(map_only.ok) << map_only.problem;
  // The same configurations are checked either way (a check budget counts them).
  EXPECT_GT(map_only.configurations, 2u);
  // On a transfer the tool may not touch the part: at the grasp it does, in the map. The
  // segment is long (runs of it far from the map are cleared by a bound, not sampled):
  // the collision at its very end is still found.
  RobotScratch free_scratch(*d.robot, free.world);  // without the box
  const FeasibleGrasp& ff = free.filtered.feasible.front();
  const TrajectoryCheck into_part =
      planner.check(line(ff.q_grasp), scan_joints(), free_scratch, 0.005, nullptr, Scope::kMapOnly);
  ASSERT_FALSE(into_part.ok);
  const size_t at = into_part.problem.find("collides at ");
  ASSERT_NE(at, std::string::npos) << into_part.problem;
  EXPECT_GT(std::atof(into_part.problem.c_str() + at + 12), 0.5) << into_part.problem;
  EXPECT_GT(into_part.configurations, 100u);
  // A planned trajectory passes both ways, over the same configurations, sampled or cleared.
  const GraspPlan p = plan(free, d.part, ff);
  ASSERT_EQ(p.status, PlanStatus::kSolved) << p.message;
  const TrajectoryCheck full = planner.check(p.trajectory, scan_joints(), free_scratch, 0.005);
  const TrajectoryCheck map = planner.check(p.trajectory, scan_joints(), free_scratch, 0.005, nullptr, Scope::kMapOnly);
  EXPECT_TRUE(full.ok) << full.problem;
  EXPECT_TRUE(map.ok) << map.problem;
  EXPECT_EQ(map.configurations, full.configurations);
  EXPECT_TRUE(free_scratch.map_collision(ff.q_grasp, false));
  EXPECT_FALSE(free_scratch.map_collision(ff.q_grasp, true));  // the target cleared from the map
}

// The bound that clears runs of a map-only check: bodies that cannot reach the map
// within a motion's sweep bound do not meet it anywhere on that motion, and a motion that
// ends in the map is never cleared.
TEST(GraspPlanner, AMotionWithinReachBoundOfTheMapIsNeverClearedByIt) {
  auto& d = planning_data();
  const Pick pick = make_pick(d.part, kPartPose());
  ASSERT_FALSE(pick.filtered.feasible.empty());
  RobotScratch scratch(*d.robot, pick.world);
  const GraspPlanner planner(*d.robot);
  const JointVector q0 = scan_joints();
  int cleared = 0, colliding = 0;
  for (const FeasibleGrasp& f : pick.filtered.feasible) {
    for (int i = 1; i <= 50; ++i) {
      const JointVector q = q0 + (f.q_grasp - q0) * (i / 50.0);
      const bool hits = scratch.map_collision(q, false);
      colliding += hits;
      if (scratch.map_out_of_reach(q0, false, planner.sweep_bound(q0, q))) {
        ++cleared;
        ASSERT_FALSE(hits) << "cleared by the bound, yet in the map at " << i << "/50";
      }
    }
    EXPECT_FALSE(scratch.map_out_of_reach(q0, false, planner.sweep_bound(q0, f.q_grasp)));
  }
  EXPECT_GT(cleared, 0);    // the bound clears the start of the way down
  EXPECT_GT(colliding, 0);  // and the end meets the part (a transfer may not touch it)
}

TEST(GraspPlanner, SameSeedGivesTheSameTrajectoryBitForBit) {
  auto& d = planning_data();
  const BlockedPick blocked = blocked_pick();
  const Pick& pick = blocked.pick;
  const FeasibleGrasp* f = find_feasible(pick.filtered, blocked.grasp_index);
  ASSERT_NE(f, nullptr);
  MotionOptions o;
  o.seed = 42;
  const GraspPlan a = plan(pick, d.part, *f, o);
  const GraspPlan b = plan(pick, d.part, *f, o);
  ASSERT_EQ(a.status, PlanStatus::kSolved) << a.message;
  ASSERT_EQ(b.status, PlanStatus::kSolved) << b.message;
  ASSERT_EQ(a.trajectory.waypoints.size(), b.trajectory.waypoints.size());
  for (size_t k = 0; k < a.trajectory.waypoints.size(); ++k) {
    for (int j = 0; j < a.trajectory.waypoints[k].size(); ++j) {
      EXPECT_EQ(a.trajectory.waypoints[k][j], b.trajectory.waypoints[k][j]) << k << " " << j;
    }
    EXPECT_EQ(a.trajectory.times[k], b.trajectory.times[k]);
  }
}

// The check budget: a plan that runs out of state checks stops with a timeout, on any
// machine at the same point; one that has enough checks is the same plan as without the
// budget, and the count it reports is what the budget counts.
TEST(GraspPlanner, CheckBudgetStopsDeterministically) {
  auto& d = planning_data();
  const BlockedPick blocked = blocked_pick();
  const Pick& pick = blocked.pick;
  const FeasibleGrasp* f = find_feasible(pick.filtered, blocked.grasp_index);
  ASSERT_NE(f, nullptr);
  MotionOptions o;
  o.seed = 7;
  const GraspPlan unlimited = plan(pick, d.part, *f, o, 60000);
  ASSERT_EQ(unlimited.status, PlanStatus::kSolved) << unlimited.message;
  ASSERT_FALSE(unlimited.direct);
  ASSERT_GT(unlimited.state_checks, 100u);
  // Enough checks: the same trajectory, bit for bit.
  o.max_state_checks = unlimited.state_checks + 1;
  const GraspPlan enough = plan(pick, d.part, *f, o, 60000);
  ASSERT_EQ(enough.status, PlanStatus::kSolved);
  EXPECT_EQ(enough.state_checks, unlimited.state_checks);
  ASSERT_EQ(enough.trajectory.waypoints.size(), unlimited.trajectory.waypoints.size());
  for (size_t k = 0; k < enough.trajectory.waypoints.size(); ++k) {
    EXPECT_EQ(enough.trajectory.waypoints[k], unlimited.trajectory.waypoints[k]) << k;
  }
  // Too few to find a path at all (a third of what the search alone takes, without
  // shortcutting): a timeout, twice the same, whatever the wall clock allows.
  MotionOptions search_only = o;
  search_only.max_state_checks = 0;
  search_only.simplify = false;
  const GraspPlan unshortened = plan(pick, d.part, *f, search_only, 60000);
  ASSERT_EQ(unshortened.status, PlanStatus::kSolved) << unshortened.message;
  o.max_state_checks = unshortened.state_checks / 3;
  const GraspPlan short_a = plan(pick, d.part, *f, o, 60000);
  const GraspPlan short_b = plan(pick, d.part, *f, o, 60000);
  EXPECT_EQ(short_a.status, PlanStatus::kTimeout) << short_a.message;
  EXPECT_EQ(short_a.state_checks, short_b.state_checks);
  EXPECT_GE(short_a.state_checks, o.max_state_checks);
}

TEST(GraspPlanner, OtherPlannersByName) {
  auto& d = planning_data();
  const BlockedPick blocked = blocked_pick();
  const Pick& pick = blocked.pick;
  const FeasibleGrasp* f = find_feasible(pick.filtered, blocked.grasp_index);
  ASSERT_NE(f, nullptr);
  const auto names = planner_names();
  for (const char* name : {"RRT", "BiEST", "KPIECE1", "PRM"}) {
    ASSERT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
    MotionOptions o;
    o.planner = name;
    const GraspPlan p = plan(pick, d.part, *f, o, 20000);  // ample under sanitizers
    EXPECT_EQ(p.status, PlanStatus::kSolved) << name << ": " << p.message;
    EXPECT_FALSE(p.direct) << name;
  }
}

// Every planner binpick offers (bench --help lists the same names) runs on a pick whose
// direct transfer is blocked: a status, never a crash, and a solved path is one that
// passed the independent check. Under ThreadSanitizer this is also the race check of the
// planners that start threads of their own.
TEST(GraspPlanner, EveryPlannerByNameGivesAStatusAndOnlyCheckedPaths) {
  auto& d = planning_data();
  const BlockedPick blocked = blocked_pick();
  const FeasibleGrasp* f = find_feasible(blocked.pick.filtered, blocked.grasp_index);
  ASSERT_NE(f, nullptr);
  int solved = 0;
  for (const std::string& name : planner_names()) {
    SCOPED_TRACE(name);
    MotionOptions o;
    o.planner = name;
    // A budget of state checks, not of time: the same plans on a loaded machine or under
    // a sanitizer (the wall-clock budget is far beyond what the checks take).
    o.max_state_checks = 20000;
    const GraspPlan p = plan(blocked.pick, d.part, *f, o, 120000);
    EXPECT_NE(p.status, PlanStatus::kInvalidTrajectory) << name << ": " << p.message;
    if (p.status == PlanStatus::kSolved) {
      ++solved;
      EXPECT_FALSE(p.trajectory.empty()) << name;
    }
    if (name == "RRTConnect") {
      EXPECT_EQ(p.status, PlanStatus::kSolved) << "the default planner";
    }
  }
  // 13 of the 25 solve within 20,000 checks on this pick (the others are still searching
  // or optimising when the checks run out, which is a status, not a failure).
  EXPECT_GE(solved, 10);
}

TEST(GraspPlanner, BudgetIsRespected) {
  auto& d = planning_data();
  const BlockedPick blocked = blocked_pick();
  const Pick& pick = blocked.pick;
  const FeasibleGrasp* f = find_feasible(pick.filtered, blocked.grasp_index);
  ASSERT_NE(f, nullptr);
  const GraspPlan none = plan(pick, d.part, *f, {}, 0.0);
  EXPECT_EQ(none.status, PlanStatus::kTimeout) << none.message;
  EXPECT_TRUE(none.trajectory.empty());
  const GraspPlan ample = plan(pick, d.part, *f, {}, 5000.0);
  EXPECT_EQ(ample.status, PlanStatus::kSolved) << ample.message;
  // Below 0 is spent; nan (which compares false with every clock) and a budget beyond
  // the clock's range are bad input.
  EXPECT_EQ(plan(pick, d.part, *f, {}, -5.0).status, PlanStatus::kTimeout);
  EXPECT_THROW(plan(pick, d.part, *f, {}, std::numeric_limits<double>::quiet_NaN()), InputError);
  EXPECT_THROW(plan(pick, d.part, *f, {}, 2 * kMaxBudgetMs), InputError);
}

TEST(GraspPlanner, TamperedTrajectoryIsNeverReturned) {
  auto& d = planning_data();
  const BlockedPick blocked = blocked_pick();
  const Pick& pick = blocked.pick;
  const FeasibleGrasp* f = find_feasible(pick.filtered, blocked.grasp_index);
  ASSERT_NE(f, nullptr);
  MotionOptions o;
  // Drop the detour's intermediate waypoints: the transfer becomes the blocked line.
  o.tamper = [](Trajectory* t) {
    const int approach = t->stage_begin(TrajectoryStage::kApproach);
    t->waypoints.erase(t->waypoints.begin() + 1, t->waypoints.begin() + approach);
    t->segment_stage.erase(t->segment_stage.begin() + 1, t->segment_stage.begin() + approach);
    t->times.erase(t->times.begin() + 1, t->times.begin() + approach);
  };
  // A wall-clock budget no run comes near (the mends of a refused stretch take their
  // time, the more so in a sanitizer build on a loaded machine): the verdict, not the
  // clock, ends the plan.
  const GraspPlan p = plan(pick, d.part, *f, o, 60000);
  EXPECT_EQ(p.status, PlanStatus::kInvalidTrajectory) << p.message;
  EXPECT_TRUE(p.trajectory.empty());
}

// A transfer the independent check refuses (the hook spoils the first trajectory
// checked: a waypoint inside the detour moved into the blocker) is mended where it was
// refused: the stretch over that waypoint planned again at half the resolution, the rest
// kept, not the whole plan made again.
TEST(GraspPlanner, ARefusedTransferIsMendedWhereItWasRefused) {
  auto& d = planning_data();
  const BlockedPick blocked = blocked_pick();
  const Pick& pick = blocked.pick;
  const FeasibleGrasp* f = find_feasible(pick.filtered, blocked.grasp_index);
  ASSERT_NE(f, nullptr);
  MotionOptions o;
  o.simplify = false;
  o.ways_from_above = false;  // the planner's detour, several waypoints
  const GraspPlan clean = plan(pick, d.part, *f, o);
  ASSERT_EQ(clean.status, PlanStatus::kSolved) << clean.message;
  const std::vector<JointVector>& was = clean.trajectory.waypoints;
  const size_t approach = static_cast<size_t>(clean.trajectory.stage_begin(TrajectoryStage::kApproach));
  ASSERT_GE(approach, 3u) << "a detour with a waypoint inside it";
  const size_t at = approach / 2;
  // A configuration in the blocker: on the blocked straight line.
  RobotScratch scratch(*d.robot, pick.world);
  JointVector into_blocker = scan_joints();
  for (double u = 0.05; u < 1 && !scratch.in_collision(into_blocker, false); u += 0.05) {
    into_blocker = scan_joints() + u * (f->q_pregrasp - scan_joints());
  }
  ASSERT_TRUE(scratch.in_collision(into_blocker, false)) << "the spoiled waypoint really collides";

  MotionOptions spoil = o;
  int checks = 0;
  spoil.tamper = [&](Trajectory* t) {
    if (checks++ == 0) t->waypoints[at] = into_blocker;
  };
  const GraspPlan p = plan(pick, d.part, *f, spoil);
  ASSERT_EQ(p.status, PlanStatus::kSolved) << p.message;
  EXPECT_EQ(checks, 2);
  EXPECT_EQ(p.segments_replanned, 1);
  EXPECT_EQ(p.resolution_m, o.resolution_m) << "not the whole plan made again";
  EXPECT_NE(p.message.find("planned again at 2.5 mm"), std::string::npos) << p.message;
  const std::vector<JointVector>& now = p.trajectory.waypoints;
  EXPECT_TRUE(std::equal(was.begin(), was.begin() + static_cast<std::ptrdiff_t>(at), now.begin()));
  ASSERT_GE(now.size() + 1, was.size());
  EXPECT_TRUE(std::equal(was.begin() + static_cast<std::ptrdiff_t>(at + 1), was.end(),
                         now.end() - static_cast<std::ptrdiff_t>(was.size() - at - 1)))
      << "the approach, retreat and the transfer after the mended stretch kept";
  EXPECT_EQ(std::find(now.begin(), now.end(), into_blocker), now.end());
  EXPECT_TRUE(GraspPlanner(*d.robot).check(p.trajectory, scan_joints(), scratch, 0.005).ok);
  // Same seed, same mend.
  checks = 0;
  EXPECT_EQ(plan(pick, d.part, *f, spoil).trajectory.waypoints, now);
}

// The overhang: a small bar just behind the flange plane at the grasp, beside the wrist,
// inside the tool plate's footprint. With a pre-grasp 8 cm back the tool plate is below
// it at the grasp and above it at the pre-grasp, so both ends are free (the filter
// passes) but the straight approach sweeps the plate through it.
PlacedShape overhang(const FeasibleGrasp& f, const ObjectModel& part) {
  auto& d = planning_data();
  const Grasp& g = part.grasps.grasps[static_cast<size_t>(f.grasp_index)];
  const Pose base_from_flange = d.cell.flange_target(f.base_from_tcp, d.cell.tool.tcp(g.tool));
  Pose flange_from_bar = Pose::Identity();
  flange_from_bar.translation() = Eigen::Vector3d(0, 0.055, -0.010);
  return box_at("overhang", base_from_flange * flange_from_bar, Eigen::Vector3d(0.02, 0.008, 0.008));
}

TEST(GraspPlanner, ApproachBlockedByAnOverhangThatLeavesBothEndsFree) {
  auto& d = planning_data();
  ObjectModel part = d.part;
  const Pick free = make_pick(part, kPartPose());
  ASSERT_FALSE(free.filtered.feasible.empty());
  const int g = free.filtered.feasible.front().grasp_index;
  part.grasps.grasps[static_cast<size_t>(g)].pregrasp_distance = 0.08;
  const Pick free_long = make_pick(part, kPartPose());
  const FeasibleGrasp* fl = find_feasible(free_long.filtered, g);
  ASSERT_NE(fl, nullptr);
  const Pick pick = make_pick(part, kPartPose(), {overhang(*fl, part)});
  const FeasibleGrasp* f = find_feasible(pick.filtered, g);
  ASSERT_NE(f, nullptr) << "the filter must still accept the grasp";
  const GraspPlan p = plan(pick, part, *f);
  EXPECT_EQ(p.status, PlanStatus::kApproachBlocked) << p.message;
  EXPECT_EQ(failure_reason(p.status), FailureReason::ApproachBlocked);
  // Without the overhang the same grasp plans.
  EXPECT_EQ(plan(free_long, part, *fl).status, PlanStatus::kSolved);
}

// Bars near the tool plate at the grasp, each 2 x 0.8 x 0.8 cm: `on_axis` 4 cm behind
// the flange plane (along the grasp's axis) over the plate's edge, `above` straight up
// from a point of the flange plane. With a 10 cm standoff the plate is clear of them at
// the grasp and at the pre-grasp, so the filter passes, but the straight approach sweeps
// the plate through the first and the straight lift through the second. (Positions
// found by probing this cell's tool; tilted above the straight parts, both pass.)
PlacedShape bar_on_axis(const Pose& base_from_flange) {
  Pose flange_from_bar = Pose::Identity();
  flange_from_bar.translation() = Eigen::Vector3d(0, 0.063, -0.040);
  return box_at("bar_on_axis", base_from_flange * flange_from_bar, Eigen::Vector3d(0.02, 0.008, 0.008));
}
PlacedShape bar_above(const Pose& base_from_flange, double x, double y, double height) {
  Pose flange_from_point = Pose::Identity();
  flange_from_point.translation() = Eigen::Vector3d(x, y, 0);
  Pose bar = base_from_flange * flange_from_point;
  bar.translation().z() += height;
  return box_at("bar_above", bar, Eigen::Vector3d(0.02, 0.008, 0.008));
}

// The part with every pre-grasp 0.10 m out, and its first feasible grasp in the open:
// room for the bars of the search tests between the pre-grasp and the grasp.
struct FarGrasp {
  ObjectModel part;
  int gi = -1;
  Pose base_from_flange;  // at the grasp
};
FarGrasp far_grasp() {
  auto& d = planning_data();
  FarGrasp out{d.part, -1, Pose::Identity()};
  for (Grasp& g : out.part.grasps.grasps) g.pregrasp_distance = 0.10;
  const Pick free = make_pick(out.part, kPartPose());
  if (free.filtered.feasible.empty()) return out;
  const FeasibleGrasp& f0 = free.filtered.feasible.front();
  out.gi = f0.grasp_index;
  const Grasp& grasp = out.part.grasps.grasps[static_cast<size_t>(out.gi)];
  out.base_from_flange = d.cell.flange_target(f0.base_from_tcp, d.cell.tool.tcp(grasp.tool));
  return out;
}

TEST(GraspPlanner, SearchedApproachAndRetreatPassBesideWhatBlocksTheStraightOnes) {
  auto& d = planning_data();
  const FarGrasp far = far_grasp();
  ASSERT_GE(far.gi, 0);
  const ObjectModel& part = far.part;
  const int gi = far.gi;
  const Grasp& grasp = part.grasps.grasps[static_cast<size_t>(gi)];
  const TcpInfo& tcp = d.cell.tool.tcp(grasp.tool);
  const Pose& base_from_flange = far.base_from_flange;
  const Pick pick = make_pick(part, kPartPose(), {bar_on_axis(base_from_flange), bar_above(base_from_flange, 0.06, -0.06, 0.08)});
  const FeasibleGrasp* f = find_feasible(pick.filtered, gi);
  ASSERT_NE(f, nullptr) << "the filter must still accept the grasp";
  const double straight = tcp.straight_approach_m;

  const MotionOptions search;
  const MotionOptions none = search.straight_lines_only();  // the straight lines alone
  EXPECT_EQ(none.max_step_halvings, 0);
  EXPECT_EQ(none.approach_cone_deg, search.approach_cone_deg);
  const GraspPlan without = plan(pick, part, *f, none);
  EXPECT_EQ(without.status, PlanStatus::kApproachBlocked) << without.message;
  // The search stays inside the cone: with none left, nothing is found.
  MotionOptions narrow;
  narrow.approach_cone_deg = std::max(0.0, f->approach_angle_deg - search.approach_tilts_deg.front() - 1);
  EXPECT_NE(plan(pick, part, *f, narrow).status, PlanStatus::kSolved);

  const GraspPlan with = plan(pick, part, *f, search);
  ASSERT_EQ(with.status, PlanStatus::kSolved) << with.message;
  EXPECT_GT(with.approach_tilt_deg, 0) << with.message;
  EXPECT_GT(with.retreat_tilt_deg, 0) << with.message;
  EXPECT_NE(with.message.find("approach tilted"), std::string::npos) << with.message;

  const Trajectory& t = with.trajectory;
  const int first = t.stage_begin(TrajectoryStage::kApproach), grasp_at = t.stage_begin(TrajectoryStage::kRetreat);
  ASSERT_GE(first, 1);
  ASSERT_GT(grasp_at, first);
  const Eigen::Vector3d axis = approach_in_base(f->base_from_tcp, grasp);
  const Eigen::Vector3d at = f->base_from_tcp.translation();
  const auto tcp_at = [&](size_t k) { return d.cell.base_from_tcp(t.waypoints[k], tcp); };
  int on_axis = 0, straight_up = 0;
  for (size_t k = static_cast<size_t>(first); k < t.waypoints.size(); ++k) {
    EXPECT_LT(rotation_distance(tcp_at(k), f->base_from_tcp), 1e-6) << "waypoint " << k;
    const Eigen::Vector3d from_grasp = tcp_at(k).translation() - at;
    if (static_cast<int>(k) <= grasp_at) {
      const double back = -from_grasp.dot(axis);
      if (back < straight - 1e-6) {
        EXPECT_LT((from_grasp + back * axis).norm(), 1e-5) << "approach waypoint " << k;
        ++on_axis;
      }
    } else if (from_grasp.z() < straight - 1e-6) {
      EXPECT_LT(from_grasp.head<2>().norm(), 1e-5) << "retreat waypoint " << k;
      ++straight_up;
    }
  }
  EXPECT_GE(on_axis, 3);
  EXPECT_GE(straight_up, 3);
  const double cos_cone = std::cos(search.approach_cone_deg * M_PI / 180);
  const Eigen::Vector3d pre = tcp_at(static_cast<size_t>(first)).translation();
  const Eigen::Vector3d down = ((at - straight * axis) - pre).normalized();
  EXPECT_GE(-down.z(), cos_cone - 1e-9);
  EXPECT_NEAR(std::acos(std::clamp(down.dot(axis), -1.0, 1.0)) * 180 / M_PI, with.approach_tilt_deg, 1e-6);
  const Eigen::Vector3d top = tcp_at(t.waypoints.size() - 1).translation();
  const Eigen::Vector3d up = (top - (at + Eigen::Vector3d(0, 0, straight))).normalized();
  EXPECT_NEAR(std::acos(std::clamp(up.z(), -1.0, 1.0)) * 180 / M_PI, with.retreat_tilt_deg, 1e-6);
  EXPECT_NEAR(top.z() - at.z(), search.lift_m, 1e-6);  // as high as the straight lift

  // A lift-only bar: the straight lift is blocked, a tilted one is found, and with the
  // part in the gripper a tilted retreat is taken only where the part is free.
  const Pick lift = make_pick(part, kPartPose(), {bar_above(base_from_flange, 0, -0.06, 0.06)});
  const FeasibleGrasp* fl = find_feasible(lift.filtered, gi);
  ASSERT_NE(fl, nullptr);
  EXPECT_EQ(plan(lift, part, *fl, none).status, PlanStatus::kRetreatBlocked);
  const GraspPlan tilted = plan(lift, part, *fl, search);
  EXPECT_EQ(tilted.status, PlanStatus::kSolved) << tilted.message;
  EXPECT_GT(tilted.retreat_tilt_deg, 0);
  EXPECT_EQ(tilted.approach_tilt_deg, 0);
  MotionOptions part_stuck = search;
  int asked = 0;
  part_stuck.carried_free = [&asked, straight](const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
    ++asked;
    EXPECT_NEAR(from.z(), straight, 1e-12);
    EXPECT_GT(to.z(), from.z());
    return false;
  };
  const GraspPlan stuck = plan(lift, part, *fl, part_stuck);
  EXPECT_EQ(stuck.status, PlanStatus::kRetreatBlocked) << stuck.message;
  EXPECT_GT(asked, 0);
}

// With no Cartesian way in (no tilts to try, and a bar that blocks the axis nearer than
// half the standoff), the planner takes over where the tool's straight part ends: the
// transfer goes to that point, and only the last straight_approach_m are a line.
TEST(GraspPlanner, PlannedApproachEndsWithTheToolsStraightPart) {
  auto& d = planning_data();
  const FarGrasp far = far_grasp();
  ASSERT_GE(far.gi, 0);
  const ObjectModel& part = far.part;
  const int gi = far.gi;
  const Grasp& grasp = part.grasps.grasps[static_cast<size_t>(gi)];
  const TcpInfo& tcp = d.cell.tool.tcp(grasp.tool);
  const Pick pick = make_pick(part, kPartPose(), {bar_on_axis(far.base_from_flange)});
  const FeasibleGrasp* f = find_feasible(pick.filtered, gi);
  ASSERT_NE(f, nullptr);
  const double straight = tcp.straight_approach_m;
  ASSERT_LT(straight, 0.04) << "the bar must lie beyond the straight part";

  MotionOptions lines;
  lines.approach_tilts_deg.clear();
  lines.plan_approach = false;
  const GraspPlan blocked = plan(pick, part, *f, lines);
  EXPECT_EQ(blocked.status, PlanStatus::kApproachBlocked) << blocked.message;
  MotionOptions planned = lines;
  planned.plan_approach = true;
  planned.max_state_checks = 100000;  // it decides; the wall clock is only a net (sanitizer builds)
  const GraspPlan p = plan(pick, part, *f, planned, 60000);
  ASSERT_EQ(p.status, PlanStatus::kSolved) << p.message;
  EXPECT_TRUE(p.approach_planned);
  EXPECT_FALSE(p.retreat_planned);
  EXPECT_DOUBLE_EQ(p.approach_standoff_m, straight);
  EXPECT_NE(p.message.find("transfer planned to the approach's last"), std::string::npos) << p.message;
  // The transfer ends on the axis, straight_approach_m out, at the grasp's orientation,
  // and every approach waypoint lies on the axis.
  const Trajectory& t = p.trajectory;
  const int first = t.stage_begin(TrajectoryStage::kApproach), grasp_at = t.stage_begin(TrajectoryStage::kRetreat);
  ASSERT_GE(first, 1);
  const Eigen::Vector3d axis = approach_in_base(f->base_from_tcp, grasp);
  const Eigen::Vector3d at = f->base_from_tcp.translation();
  for (int k = first; k <= grasp_at; ++k) {
    const Pose tcp_k = d.cell.base_from_tcp(t.waypoints[static_cast<size_t>(k)], tcp);
    const Eigen::Vector3d from_grasp = tcp_k.translation() - at;
    const double back = -from_grasp.dot(axis);
    EXPECT_LT((from_grasp + back * axis).norm(), 1e-5) << "approach waypoint " << k;
    EXPECT_LE(back, straight + 1e-6);
    EXPECT_LT(rotation_distance(tcp_k, f->base_from_tcp), 1e-6);
  }
  const Pose pre = d.cell.base_from_tcp(t.waypoints[static_cast<size_t>(first)], tcp);
  EXPECT_NEAR((pre.translation() - (at - straight * axis)).norm(), 0, 1e-5);
  // Without the search the option does nothing.
  MotionOptions off = planned;
  off.approach_search = false;
  EXPECT_EQ(plan(pick, part, *f, off).status, PlanStatus::kApproachBlocked);
}

// Cartesian steps are halved where the nearest IK solution jumps, so a tight jump limit
// is followed with finer steps, never exceeded; a limit finer than the halving can
// follow still fails as a jump.
TEST(GraspPlanner, CartesianStepsAreHalvedToStayUnderTheJumpLimit) {
  auto& d = planning_data();
  const Pick pick = make_pick(d.part, kPartPose());
  ASSERT_FALSE(pick.filtered.feasible.empty());
  const FeasibleGrasp& f = pick.filtered.feasible.front();
  const auto largest_step = [](const Trajectory& t, size_t* steps) {
    double m = 0;
    const size_t first = static_cast<size_t>(t.stage_begin(TrajectoryStage::kApproach));
    *steps = t.waypoints.size() - first;
    for (size_t k = first; k + 1 < t.waypoints.size(); ++k) {
      m = std::max(m, (t.waypoints[k + 1] - t.waypoints[k]).cwiseAbs().maxCoeff());
    }
    return m;
  };
  const GraspPlan normal = plan(pick, d.part, f);
  ASSERT_EQ(normal.status, PlanStatus::kSolved) << normal.message;
  size_t normal_steps = 0;
  const double normal_max = largest_step(normal.trajectory, &normal_steps);
  MotionOptions tight;
  tight.max_joint_jump_rad = normal_max / 3;
  const GraspPlan fine = plan(pick, d.part, f, tight);
  ASSERT_EQ(fine.status, PlanStatus::kSolved) << fine.message;
  size_t fine_steps = 0;
  EXPECT_LE(largest_step(fine.trajectory, &fine_steps), tight.max_joint_jump_rad);
  EXPECT_GT(fine_steps, normal_steps);
  MotionOptions impossible;
  impossible.max_joint_jump_rad = normal_max / 1000;  // beyond 5 halvings (1/32)
  const GraspPlan jump = plan(pick, d.part, f, impossible);
  EXPECT_EQ(jump.status, PlanStatus::kApproachBlocked) << jump.message;
  EXPECT_NE(jump.message.find("joint jump"), std::string::npos) << jump.message;
  // Without halving, the tight limit fails the same lines.
  MotionOptions unhalved = tight;
  unhalved.max_step_halvings = 0;
  EXPECT_NE(plan(pick, d.part, f, unhalved).status, PlanStatus::kSolved);
  unhalved.max_step_halvings = 11;
  EXPECT_THROW(unhalved.validate(), InputError);
}

TEST(GraspPlanner, StartInCollisionIsAStatus) {
  auto& d = planning_data();
  Pose p = Pose::Identity();
  p.translation() = d.cell.base_from_flange(scan_joints()).translation();
  const Pick free = make_pick(d.part, kPartPose());
  ASSERT_FALSE(free.filtered.feasible.empty());
  const Pick pick = make_pick(d.part, kPartPose(), {box_at("at_start", p, Eigen::Vector3d::Constant(0.05))});
  const GraspPlan r = plan(pick, d.part, free.filtered.feasible.front());
  EXPECT_EQ(r.status, PlanStatus::kStartInCollision) << r.message;
}

TEST(GraspPlanner, StatusNamesAndReasons) {
  EXPECT_STREQ(to_string(PlanStatus::kApproachBlocked), "approach_blocked");
  EXPECT_STREQ(to_string(PlanStatus::kTimeout), "timeout");
  EXPECT_EQ(failure_reason(PlanStatus::kTimeout), FailureReason::PlanningTimeout);
  EXPECT_EQ(failure_reason(PlanStatus::kRetreatBlocked), FailureReason::RetreatBlocked);
  EXPECT_EQ(failure_reason(PlanStatus::kNoPath), FailureReason::NoPath);
  EXPECT_EQ(failure_reason(PlanStatus::kSolved), FailureReason::None);
}

TEST(GraspPlanner, BadOptionsAreInputErrors) {
  MotionOptions o;
  o.planner = "NoSuchPlanner";
  try {
    o.validate();
    FAIL() << "accepted an unknown planner";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("planner"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("RRTConnect"), std::string::npos) << e.what();
  }
  o = MotionOptions{};
  o.resolution_m = 0;
  EXPECT_THROW(o.validate(), InputError);
  o = MotionOptions{};
  o.lift_m = -1;
  EXPECT_THROW(o.validate(), InputError);
  o = MotionOptions{};
  o.approach_tilts_deg = {15, 95};
  EXPECT_THROW(o.validate(), InputError);
  o = MotionOptions{};
  o.approach_azimuths = 0;
  EXPECT_THROW(o.validate(), InputError);
  o = MotionOptions{};
  o.approach_cone_deg = std::nan("");
  EXPECT_THROW(o.validate(), InputError);
}

}  // namespace
}  // namespace binpick

namespace binpick {
namespace {


// A motion checker in the scene with the part at kPartPose, and seeded configurations
// scattered about the scan pose (some of them in collision with the bin).
struct CheckerAtScan {
  testing::PlanningFixtureData& d = planning_data();
  PickScene scene = scene_with(d.cell, d.part, kPartPose());
  RobotScratch scratch{*d.robot, scene.world};
  planning_internal::SweepBounds bounds = planning_internal::compute_sweep_bounds(*d.robot);
  MotionChecker checker{scratch, *d.cell.robot, bounds.joint_radius, 0.005};
  std::mt19937 rng;
  std::normal_distribution<double> spread;
  CheckerAtScan(unsigned seed, double sigma) : rng(seed), spread(0, sigma) {}
  JointVector near_scan() {
    JointVector q = scan_joints();
    for (int j = 0; j < q.size(); ++j) q[j] += spread(rng);
    return q;
  }
};

// OMPL calls the validity checker from threads of its own (PRM checks goals on one while
// the caller grows the roadmap). Each such thread must get a scratch of its own: sharing
// the planning thread's gave answers computed from another thread's body poses.
TEST(MotionChecker, ThreadsOmplStartsGetTheirOwnScratchAndTheSameAnswers) {
  CheckerAtScan at(11, 0.6);
  MotionChecker& checker = at.checker;
  std::vector<JointVector> qs;
  for (int i = 0; i < 400; ++i) qs.push_back(at.near_scan());
  std::vector<char> expected;
  for (const JointVector& q : qs) expected.push_back(checker.valid(q) ? 1 : 0);
  ASSERT_GT(std::count(expected.begin(), expected.end(), 1), 0);
  ASSERT_GT(std::count(expected.begin(), expected.end(), 0), 0);

  constexpr int kThreads = 4;
  std::vector<std::vector<char>> got(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int round = 0; round < 3; ++round) {
        for (const JointVector& q : qs) got[static_cast<size_t>(t)].push_back(checker.valid(q) ? 1 : 0);
      }
    });
  }
  std::vector<char> owner;  // the planning thread keeps checking meanwhile
  for (int round = 0; round < 3; ++round) {
    for (const JointVector& q : qs) owner.push_back(checker.valid(q) ? 1 : 0);
  }
  for (auto& t : threads) t.join();
  for (int round = 0; round < 3; ++round) {
    for (size_t i = 0; i < qs.size(); ++i) ASSERT_EQ(owner[round * qs.size() + i], expected[i]) << i;
  }
  for (int t = 0; t < kThreads; ++t) {
    for (size_t i = 0; i < got[static_cast<size_t>(t)].size(); ++i) {
      ASSERT_EQ(got[static_cast<size_t>(t)][i], expected[i % qs.size()]) << "thread " << t << ", check " << i;
    }
  }
  EXPECT_EQ(checker.other_threads(), static_cast<size_t>(kThreads));
  EXPECT_EQ(checker.states(), qs.size() * (1 + 3 + 3 * kThreads));
}

// The independent check's claim (grasp_planner.h): in a world whose fixtures are grown by
// fixture_clearance(resolution), a motion it passes meets no fixture anywhere, however
// densely it is checked again; among the fixtures as they are, sampling alone lets a
// thin one slip between two samples.
struct RodCell {
  std::vector<PlacedShape> shapes;
  size_t first_rod = 0;
};

// The cell's fixtures and rods 0.3 mm thick: `rods` are their poses (the rod along z)
// and lengths.
RodCell with_rods(const std::vector<std::pair<Pose, double>>& rods) {
  RodCell c{planning_data().cell.static_geometry, planning_data().cell.static_geometry.size()};
  for (const auto& [pose, length] : rods) c.shapes.push_back(box_at("rod", pose, Eigen::Vector3d(0.0003, 0.0003, length)));
  return c;
}

// Whether the robot meets a rod (as it is) at any configuration 0.1 mm apart along a -> b.
bool meets_a_rod(RobotScratch& plain, const RodCell& cell, const JointVector& a, const JointVector& b) {
  const GraspPlanner planner(*planning_data().robot);
  const int n = std::max(1, static_cast<int>(std::ceil(planner.sweep_bound(a, b) / 0.0001)));
  CollisionReport report;
  for (int k = 0; k <= n; ++k) {
    report.clear();
    plain.world_collision(a + (b - a) * (static_cast<double>(k) / n), &report);
    for (const Contact& c : report.contacts) {
      if (c.obstacle == Obstacle::kStatic && c.index >= cell.first_rod) return true;
    }
  }
  return false;
}

Trajectory straight(const JointVector& a, const JointVector& b) {
  auto& d = planning_data();
  Trajectory tr;
  append_waypoint(&tr, a, TrajectoryStage::kTransfer);
  append_waypoint(&tr, b, TrajectoryStage::kTransfer);
  time_parameterize(&tr, d.cell.max_velocity, d.cell.max_acceleration);
  return tr;
}

// Clips made on purpose: the arm turns about joint 1; a short rod in a seeded random
// direction through the flange's position halfway is moved out along another until the
// dense check no longer meets it, then 0.03 mm back in, so that the robot clips it over
// a short stretch of its path. The clips the check misses among the rods as they are
// (there are some), it finds among the grown ones.
TEST(GraspPlanner, ARodTheArmClipsBetweenTwoSamplesIsFoundAmongGrownFixtures) {
  auto& d = planning_data();
  const GraspPlanner planner(*d.robot);
  constexpr double kResolution = 0.005;
  JointVector a = scan_joints(), b = scan_joints();
  a[0] -= 0.3;
  b[0] += 0.3;
  const Trajectory tr = straight(a, b);
  const Eigen::Vector3d through = d.cell.base_from_flange((a + b) / 2).translation();
  const BinMap empty(d.cell.bin);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal;
  auto unit = [&] { return Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized(); };
  int slipped = 0, found = 0;
  for (int trial = 0; trial < 12; ++trial) {
    Pose rod = Pose::Identity();
    rod.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), unit()).toRotationMatrix();
    const Eigen::Vector3d out_along = unit();
    auto cell_at = [&](double s) {
      Pose p = rod;
      p.translation() = through + s * out_along;
      return with_rods(std::vector<std::pair<Pose, double>>{{p, 0.1}});
    };
    auto meets_at = [&](double s) {
      const RodCell cell = cell_at(s);
      RobotScratch plain(*d.robot, CollisionWorld(d.cell.bin, cell.shapes, empty));
      return meets_a_rod(plain, cell, a, b);
    };
    double in = 0, out = 0.6;
    if (!meets_at(in) || meets_at(out)) continue;
    while (out - in > 5e-6) {
      const double mid = (in + out) / 2;
      (meets_at(mid) ? in : out) = mid;
    }
    const RodCell cell = cell_at(in - 0.00003);
    const CollisionWorld plain(d.cell.bin, cell.shapes, empty);
    RobotScratch plain_scratch(*d.robot, plain);
    RobotScratch grown_scratch(*d.robot, plain.with_static_clearance(fixture_clearance(kResolution)));
    ASSERT_TRUE(meets_a_rod(plain_scratch, cell, a, b));
    if (!planner.check(tr, a, plain_scratch, kResolution).ok) continue;  // sampling alone found it
    ++slipped;
    const TrajectoryCheck grown = planner.check(tr, a, grown_scratch, kResolution);
    EXPECT_FALSE(grown.ok) << "rod " << trial;
    if (!grown.ok) ++found;
  }
  EXPECT_GT(slipped, 0);
  EXPECT_EQ(found, slipped);
}

// What runs within half of what is left of a budget (a mend of a refused stretch) stops
// there and leaves the other half to what follows (the whole grasp planned again): of the
// checks and of the time, counted from where the half was taken.
TEST(Budget, HalfOfWhatIsLeftLeavesTheOtherHalf) {
  using planning_internal::Budget;
  using planning_internal::Clock;
  CheckerAtScan at(12, 0.6);
  MotionChecker& checker = at.checker;
  const auto check = [&](int n) {
    for (int i = 0; i < n; ++i) static_cast<void>(checker.valid(at.near_scan()));
  };
  const Budget whole(Clock::now() + std::chrono::hours(1), checker, checker.states() + 1000);
  check(200);
  const Budget half = whole.half_of_what_is_left();  // 800 left: 400 of them
  EXPECT_GT(half.seconds_left(), 1700);
  EXPECT_LT(half.seconds_left(), 1801);
  check(399);
  EXPECT_FALSE(half.spent());
  check(1);
  EXPECT_TRUE(half.checks_spent());
  EXPECT_FALSE(whole.spent()) << "the other half is left";
  check(399);
  EXPECT_FALSE(whole.spent());
  check(1);
  EXPECT_TRUE(whole.checks_spent());
  EXPECT_TRUE(whole.half_of_what_is_left().checks_spent()) << "nothing left, nothing to halve";
  // No check budget (0): none in the half either; a deadline passed stays passed.
  const Budget no_checks(Clock::now() - std::chrono::seconds(1), checker, 0);
  EXPECT_FALSE(no_checks.checks_spent());
  EXPECT_FALSE(no_checks.half_of_what_is_left().checks_spent());
  EXPECT_TRUE(no_checks.half_of_what_is_left().spent());
  // The cancel flag goes with it.
  std::atomic<bool> cancel{false};
  const Budget cancellable(Clock::now() + std::chrono::hours(1), checker, 0, &cancel);
  const Budget cancellable_half = cancellable.half_of_what_is_left();
  EXPECT_FALSE(cancellable_half.spent());
  cancel = true;
  EXPECT_TRUE(cancellable_half.cancelled());
}

// A motion's verdict does not depend on the order its configurations are checked in:
// coarse to fine (no last_valid) and from the start (with last_valid) agree on seeded
// motions, a free motion checks every one of its configurations either way, and a motion
// across an obstacle is refused after fewer checks coarse to fine.
TEST(MotionChecker, CoarseToFineAndInOrderGiveTheSameVerdictAndCoarseToFineFindsObstaclesSooner) {
  CheckerAtScan at(5, 0.5);
  MotionChecker& checker = at.checker;
  int free = 0, blocked = 0;
  size_t blocked_in_order = 0, blocked_coarse = 0;
  for (int i = 0; i < 300; ++i) {
    const JointVector a = at.near_scan(), b = at.near_scan();
    if (!checker.valid(a)) continue;
    const int steps = checker.steps(a, b);
    size_t before = checker.states();
    double last_valid = -1;
    const bool in_order = checker.motion(a, b, false, &last_valid);
    const size_t in_order_checks = checker.states() - before;
    before = checker.states();
    const bool coarse = checker.motion(a, b);
    const size_t coarse_checks = checker.states() - before;
    ASSERT_EQ(in_order, coarse) << "motion " << i;
    if (in_order) {
      ++free;
      EXPECT_EQ(in_order_checks, static_cast<size_t>(steps)) << "motion " << i;
      EXPECT_EQ(coarse_checks, static_cast<size_t>(steps)) << "motion " << i;
    } else {
      ++blocked;
      // The in-order check stops at the first refused configuration.
      EXPECT_EQ(in_order_checks, static_cast<size_t>(std::lround(last_valid * steps)) + 1) << "motion " << i;
      EXPECT_LE(coarse_checks, static_cast<size_t>(steps)) << "motion " << i;
      blocked_in_order += in_order_checks;
      blocked_coarse += coarse_checks;
    }
  }
  ASSERT_GT(free, 10);
  ASSERT_GT(blocked, 10);
  EXPECT_LT(blocked_coarse, blocked_in_order);
}

// A known way made on demand counts when it ends at any of the goals, not only the
// first: the leg runs along it to that goal and says which goal and way; joined at its
// goal, it is the straight line and says so. A way that ends at no goal is never joined.
TEST(LegPlanning, AMadeWayEndingAtTheSecondGoalReachesThatGoal) {
  CheckerAtScan at(5, 0.6);
  MotionChecker& checker = at.checker;
  const JointVector start = scan_joints();
  // Seeded: a goal the straight line from the start cannot reach, and a waypoint from
  // which it can, itself reached straight from the start.
  std::vector<JointVector> open, shut;
  for (int i = 0; i < 4000 && (open.size() < 2 || shut.empty()); ++i) {
    const JointVector q = at.near_scan();
    if (!checker.valid(q)) continue;
    (checker.motion(start, q) ? open : shut).push_back(q);
  }
  JointVector blocked_goal, via;
  bool found = false;
  for (const JointVector& g : shut) {
    for (const JointVector& v : open) {
      if (!found && checker.motion(v, g)) {
        blocked_goal = g;
        via = v;
        found = true;
      }
    }
  }
  ASSERT_TRUE(found) << "seeded: a goal behind a free waypoint";
  const std::vector<JointVector> goals{open.front() == via ? open.back() : open.front(), blocked_goal};
  const std::vector<JointVector> to_second{via, blocked_goal}, nowhere{via};
  const planning_internal::Budget budget(planning_internal::Clock::now() + std::chrono::seconds(5), checker, 0);
  int made = 0;
  const auto plan = [&](const std::vector<std::vector<JointVector>>& ways, const std::vector<JointVector>& to) {
    return planning_internal::plan_leg(checker, start, to, {}, "BiTRRT", 1, false, false, budget, [&] {
      ++made;
      return ways;
    });
  };
  const planning_internal::LegResult r = plan({nowhere, to_second}, goals);
  EXPECT_EQ(made, 1);
  ASSERT_EQ(r.outcome, planning_internal::OmplOutcome::kExact);
  EXPECT_TRUE(r.via);
  EXPECT_FALSE(r.direct);
  EXPECT_EQ(r.goal, 1);
  EXPECT_EQ(r.way, 1) << "the second way made (no way given)";
  ASSERT_EQ(r.path.size(), 3u);
  EXPECT_EQ(r.path.front(), start);
  EXPECT_EQ(r.path[1], via);
  EXPECT_EQ(r.path.back(), blocked_goal);

  // Joined at its goal: the straight line to that goal.
  const planning_internal::LegResult straight = plan({{via, goals[0]}}, goals);
  EXPECT_TRUE(straight.direct);
  EXPECT_FALSE(straight.via);
  EXPECT_EQ(straight.way, -1);
  EXPECT_EQ(straight.goal, 0);
  EXPECT_EQ(straight.path.size(), 2u);

  const planning_internal::LegResult none = plan({nowhere}, {blocked_goal});
  EXPECT_FALSE(none.via) << "a way that ends at no goal is never joined";
  EXPECT_EQ(none.way, -1);
}

}  // namespace
}  // namespace binpick
