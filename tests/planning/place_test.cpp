// The place stage: the part carried from the lift to the cell's place position, the
// way back to the start, and the cluttered cells that make these motions non-trivial.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "binpick/core/error.h"
#include "binpick/planning/grasp_planner.h"
#include "binpick/planning/pick_planner.h"
#include "binpick/scene/scan.h"
#include "planning/planning_scenes.h"
#include "planning/sweep_bounds.h"
#include "support/scratch.h"

namespace binpick {
namespace {

using testing::box_at;
using testing::flat_in_bin;
using testing::planning_data;
using testing::scan_joints;
using testing::scene_with;
using testing::source;

// A 5 cm cube as the carried part, `below` metres along the flange's z (down).
CarriedPart cube_below_flange(double below) {
  Body b{"cube", {PlacedShape{"cube", Box{Eigen::Vector3d::Constant(0.05)}, Pose::Identity()}}};
  CarriedPart part{std::make_shared<const BodySet>(std::vector<Body>{b}), Pose::Identity()};
  part.flange_from_part.translation() = Eigen::Vector3d(0, 0, below);
  return part;
}

TEST(CarriedPart, MeetsTheWorldWithTheRobotUntilPutDown) {
  auto& d = planning_data();
  const JointVector q = scan_joints();
  const CarriedPart part = cube_below_flange(0.30);
  const Pose at = d.cell.base_from_flange(q) * part.flange_from_part;
  const PickScene scene = scene_with(d.cell, d.part, flat_in_bin(d.cell, d.part, 0, 0, 0),
                                     {box_at("obstacle", at, Eigen::Vector3d::Constant(0.04))});
  RobotScratch scratch(*d.robot, scene.world);
  ASSERT_FALSE(scratch.in_collision(q)) << "the robot alone is clear of a box 0.30 m below its flange";
  scratch.carry(&part);
  ASSERT_NE(scratch.carried(), nullptr);
  CollisionReport report;
  EXPECT_TRUE(scratch.in_collision(q, false, &report));
  ASSERT_FALSE(report.contacts.empty());
  EXPECT_EQ(report.contacts.back().body, d.robot->bodies().size()) << "the part's contact has the index past the robot's";
  EXPECT_EQ(report.contacts.back().obstacle_name, "obstacle");
  RobotScratch other = scratch.fresh();
  EXPECT_TRUE(other.in_collision(q)) << "a fresh scratch carries the same part";
  scratch.carry(nullptr);
  EXPECT_FALSE(scratch.in_collision(q));
  EXPECT_TRUE(other.in_collision(q));
}

TEST(CarriedPart, ItsSweepBoundCoversItsFarthestPoint) {
  auto& d = planning_data();
  const auto bounds = planning_internal::compute_sweep_bounds(*d.robot);
  const std::vector<double> near = planning_internal::carried_radius(bounds, cube_below_flange(0.0));
  const std::vector<double> far = planning_internal::carried_radius(bounds, cube_below_flange(0.5));
  ASSERT_EQ(far.size(), bounds.joint_radius.size());
  // Turning joint 6 about a point 0.5 m below the flange moves the cube's corners about
  // as far from the axis as they lie; every joint's bound must grow by about 0.5 m.
  for (size_t i = 0; i < far.size(); ++i) {
    EXPECT_GT(far[i], near[i] + 0.45) << "joint " << i + 1;
    EXPECT_GT(far[i], bounds.joint_radius[i]) << "joint " << i + 1 << ": the part reaches beyond the tool";
  }
  // Sampled: no point of the part moves further than sum_i r_i |dq_i| between two
  // configurations.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  const CarriedPart part = cube_below_flange(0.5);
  for (int n = 0; n < 50; ++n) {
    JointVector a = scan_joints(), b = a;
    for (int i = 0; i < a.size(); ++i) b[i] += u(rng);
    double bound = 0;
    for (int i = 0; i < a.size(); ++i) bound += far[static_cast<size_t>(i)] * std::abs(b[i] - a[i]);
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d corner((k & 1) ? 0.025 : -0.025, (k & 2) ? 0.025 : -0.025, (k & 4) ? 0.025 : -0.025);
      const Eigen::Vector3d pa = d.cell.base_from_flange(a) * part.flange_from_part * corner;
      const Eigen::Vector3d pb = d.cell.base_from_flange(b) * part.flange_from_part * corner;
      EXPECT_LE((pb - pa).norm(), bound + 1e-12);
    }
  }
}

// The platform 1 cell with a place position: the scan pose turned by 1.2 rad about
// joint 1, lower.
JointVector place_joints() {
  JointVector q = scan_joints();
  q[0] += 1.2;
  q[1] += 0.3;
  return q;
}

struct PlacePick {
  PickScene scene;
  CollisionWorld world;
  GraspFilterResult filtered;
  Pose part_pose;
};

PlacePick place_pick(const std::vector<PlacedShape>& obstacles) {
  auto& d = planning_data();
  const Pose pose = flat_in_bin(d.cell, d.part, 0.03, -0.02, 0.4);
  PickScene scene = scene_with(d.cell, d.part, pose, obstacles);
  CollisionWorld world = make_pick_world(scene.world, d.part, pose, 0.003);
  RobotScratch scratch(*d.robot, world);
  GraspFilterOptions fo;
  fo.reference = scan_joints();
  GraspFilterResult r = GraspFilter(*d.robot, fo).filter(d.part, pose, scratch);
  return PlacePick{std::move(scene), std::move(world), std::move(r), pose};
}

// The callers' check budget (MotionOptions::max_state_checks) decides; the wall clock is
// a safety net that a sanitizer build on a loaded machine does not reach.
GraspPlan plan_to_place(const PlacePick& pick, MotionOptions o) {
  auto& d = planning_data();
  const FeasibleGrasp& f = pick.filtered.feasible.front();
  RobotScratch scratch(*d.robot, pick.world);
  o.place = place_joints();
  o.carried = std::make_shared<const BodySet>(std::vector<Body>{
      Body{"part", {PlacedShape{"part", Mesh{d.part.mesh}, Pose::Identity()}}}});
  o.base_from_part = pick.part_pose;
  return GraspPlanner(*d.robot).plan(d.part.grasps.grasps[static_cast<size_t>(f.grasp_index)], f, scan_joints(),
                                     scratch, o, 60000);
}

// Where the part's point farthest from the flange's axis is, halfway through the place
// stage of `p` (the tool is far from it there).
Eigen::Vector3d part_halfway(const GraspPlan& p, const Pose& part_pose) {
  auto& d = planning_data();
  const Trajectory& t = p.trajectory;
  const int grasp_at = t.stage_begin(TrajectoryStage::kRetreat);
  const double mid = 0.5 * (t.times[static_cast<size_t>(t.stage_begin(TrajectoryStage::kPlace))] + t.duration());
  const Pose flange_from_part = grasped_part(d.cell, nullptr, t.waypoints[static_cast<size_t>(grasp_at)], part_pose).flange_from_part;
  Eigen::Vector3d far = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& v : d.part.mesh->vertices) {
    const Eigen::Vector3d at_flange = flange_from_part * v;
    if (at_flange.head<2>().norm() > far.head<2>().norm()) far = at_flange;
  }
  return d.cell.base_from_flange(t.position_at(mid)) * far;
}

CarriedPart held_part(const Trajectory& t, const Pose& part_pose) {
  auto& d = planning_data();
  const int grasp_at = t.stage_begin(TrajectoryStage::kRetreat);
  return grasped_part(d.cell,
                      std::make_shared<const BodySet>(std::vector<Body>{
                          Body{"part", {PlacedShape{"part", Mesh{d.part.mesh}, Pose::Identity()}}}}),
                      t.waypoints[static_cast<size_t>(grasp_at)], part_pose);
}

// A lift blocked above the tool's straight part, with no tilt to try: without a place
// position the retreat is blocked; with one, the retreat ends at the straight part's top
// and the place leg, planned with the part, starts there, and passes the dense check
// with the part in the gripper.
TEST(PlaceStage, ABlockedLiftIsPlannedFromTheTopOfItsStraightPart) {
  auto& d = planning_data();
  const PlacePick free = place_pick({});
  ASSERT_FALSE(free.filtered.feasible.empty());
  const FeasibleGrasp& f0 = free.filtered.feasible.front();
  const Grasp& grasp = d.part.grasps.grasps[static_cast<size_t>(f0.grasp_index)];
  const TcpInfo& tcp = d.cell.tool.tcp(grasp.tool);
  // A bar 6 cm above the flange at the grasp, over the tool plate's edge.
  Pose bar = d.cell.flange_target(f0.base_from_tcp, tcp);
  bar.translation() = bar * Eigen::Vector3d(0, -0.06, 0);
  bar.translation().z() += 0.06;
  const PlacePick blocked = place_pick({box_at("bar_above", bar, Eigen::Vector3d(0.02, 0.008, 0.008))});
  ASSERT_FALSE(blocked.filtered.feasible.empty());
  ASSERT_EQ(blocked.filtered.feasible.front().grasp_index, f0.grasp_index);
  const FeasibleGrasp& f = blocked.filtered.feasible.front();
  MotionOptions o;
  o.max_state_checks = 100000;
  o.approach_tilts_deg.clear();
  // No place: nothing to plan the way up with.
  RobotScratch scratch(*d.robot, blocked.world);
  const GraspPlanner planner(*d.robot);
  const GraspPlan lift_only = planner.plan(grasp, f, scan_joints(), scratch, o, 5000);
  EXPECT_EQ(lift_only.status, PlanStatus::kRetreatBlocked) << lift_only.message;
  MotionOptions lines = o;
  lines.plan_approach = false;
  EXPECT_EQ(plan_to_place(blocked, lines).status, PlanStatus::kRetreatBlocked);

  const GraspPlan p = plan_to_place(blocked, o);
  ASSERT_EQ(p.status, PlanStatus::kSolved) << p.message;
  EXPECT_TRUE(p.retreat_planned);
  EXPECT_NE(p.message.find("the place leg planned from the lift's first"), std::string::npos) << p.message;
  const Trajectory& t = p.trajectory;
  const int grasp_at = t.stage_begin(TrajectoryStage::kRetreat), place_at = t.stage_begin(TrajectoryStage::kPlace);
  ASSERT_GT(place_at, grasp_at);
  const Eigen::Vector3d at = f.base_from_tcp.translation();
  const Eigen::Vector3d top = d.cell.base_from_tcp(t.waypoints[static_cast<size_t>(place_at)], tcp).translation();
  EXPECT_NEAR(top.z() - at.z(), std::min(tcp.straight_approach_m, o.lift_m), 1e-6);
  EXPECT_LT((top - at).head<2>().norm(), 1e-5);
  EXPECT_EQ(t.waypoints.back(), place_joints());
  const CarriedPart part = held_part(t, blocked.part_pose);
  EXPECT_TRUE(planner.check(t, scan_joints(), scratch, 0.005, &part).ok);
}

// The free pick's plan to the place, and the same pick with a small box where the part's
// tip passes halfway on that plan's way.
struct FencedPlace {
  PlacePick free;
  GraspPlan first;
  PlacePick blocked;
};
FencedPlace fenced_place(const MotionOptions& o) {
  PlacePick free = place_pick({});
  EXPECT_FALSE(free.filtered.feasible.empty());
  GraspPlan first = plan_to_place(free, o);
  EXPECT_EQ(first.status, PlanStatus::kSolved) << first.message;
  Pose box = Pose::Identity();
  box.translation() = part_halfway(first, free.part_pose);
  PlacePick blocked = place_pick({box_at("fence", box, Eigen::Vector3d(0.012, 0.012, 0.012))});
  EXPECT_FALSE(blocked.filtered.feasible.empty());
  return FencedPlace{std::move(free), std::move(first), std::move(blocked)};
}

// The lift's straight line to the place is blocked in the free pick (the arm or the part
// meets the bin on the way): before the planner, the part rises straight up out of the
// bin to the start's height, then goes to the place; joined where its motions are free,
// shortcut, and passing the dense check with the part in the gripper.
TEST(PlaceStage, ThePartRisesStraightOutOfTheBinBeforeThePlannerIsAsked) {
  auto& d = planning_data();
  const PlacePick free = place_pick({});
  ASSERT_FALSE(free.filtered.feasible.empty());
  MotionOptions o;
  o.max_state_checks = 100000;
  o.simplify = false;  // the waypoints stay the way's own
  const GraspPlan p = plan_to_place(free, o);
  ASSERT_EQ(p.status, PlanStatus::kSolved) << p.message;
  ASSERT_FALSE(p.place_direct) << "the straight line to the place must be blocked";
  EXPECT_FALSE(p.place_via) << "no kept way given";
  EXPECT_TRUE(p.place_up) << p.message;
  EXPECT_NE(p.message.find("straight up out of the bin"), std::string::npos) << p.message;
  const Trajectory& t = p.trajectory;
  const size_t place_at = static_cast<size_t>(t.stage_begin(TrajectoryStage::kPlace));
  ASSERT_GE(t.waypoints.size(), place_at + 3) << "the lift, a point above it, the place";
  const Grasp& grasp = d.part.grasps.grasps[static_cast<size_t>(free.filtered.feasible.front().grasp_index)];
  const TcpInfo& tcp = d.cell.tool.tcp(grasp.tool);
  const Pose lift = d.cell.base_from_tcp(t.waypoints[place_at], tcp);
  const double top_z = d.cell.base_from_tcp(scan_joints(), tcp).translation().z();
  for (size_t k = place_at + 1; k + 1 < t.waypoints.size(); ++k) {
    const Pose at = d.cell.base_from_tcp(t.waypoints[k], tcp);
    EXPECT_LT((at.translation() - lift.translation()).head<2>().norm(), 1e-6) << "waypoint " << k << " is above the lift";
    EXPECT_GT(at.translation().z(), lift.translation().z()) << "waypoint " << k;
    EXPECT_LT(at.translation().z(), top_z + 1e-6) << "waypoint " << k;
    EXPECT_LT(rotation_distance(at, lift), 1e-6) << "waypoint " << k;
  }
  EXPECT_EQ(t.waypoints.back(), place_joints());
  RobotScratch scratch(*d.robot, free.world);
  const CarriedPart part = held_part(t, free.part_pose);
  EXPECT_TRUE(GraspPlanner(*d.robot).check(t, scan_joints(), scratch, 0.0025, &part).ok) << "densely, with the part";

  // Without it the planner plans the leg, at more checks.
  MotionOptions planned_options = o;
  planned_options.ways_from_above = false;
  const GraspPlan planned = plan_to_place(free, planned_options);
  ASSERT_EQ(planned.status, PlanStatus::kSolved) << planned.message;
  EXPECT_FALSE(planned.place_up);
  EXPECT_FALSE(planned.transfer_from_above);
  EXPECT_LT(p.state_checks, planned.state_checks);
}

// The planner's own way round (the ways from above, which would go over the box, off).
TEST(PlaceStage, ThePartIsCarriedRoundWhatBlocksItsWay) {
  MotionOptions o;
  o.max_state_checks = 100000;
  o.ways_from_above = false;
  const FencedPlace fp = fenced_place(o);
  ASSERT_FALSE(HasFailure());
  const GraspPlan& first = fp.first;
  const PlacePick& blocked = fp.blocked;
  const Trajectory& t = first.trajectory;
  ASSERT_GT(t.stage_begin(TrajectoryStage::kPlace), t.stage_begin(TrajectoryStage::kRetreat));
  EXPECT_EQ(t.segment_stage.back(), TrajectoryStage::kPlace);
  EXPECT_EQ(t.waypoints.back(), place_joints());

  auto& d = planning_data();
  RobotScratch scratch(*d.robot, blocked.world);
  const GraspPlanner planner(*d.robot);
  const CarriedPart part = held_part(t, blocked.part_pose);
  EXPECT_TRUE(planner.check(t, scan_joints(), scratch, 0.005).ok) << "the robot alone passes the box";
  const TrajectoryCheck v = planner.check(t, scan_joints(), scratch, 0.005, &part);
  EXPECT_FALSE(v.ok) << "the part it carries does not";
  EXPECT_NE(v.problem.find("place segment"), std::string::npos) << v.problem;
  EXPECT_EQ(scratch.carried(), nullptr) << "the check puts the scratch back as it was";

  const GraspPlan round = plan_to_place(blocked, o);
  ASSERT_EQ(round.status, PlanStatus::kSolved) << round.message;
  EXPECT_NE(round.message.find("to the place"), std::string::npos) << round.message;
  EXPECT_EQ(round.trajectory.waypoints.back(), place_joints());
  EXPECT_TRUE(planner.check(round.trajectory, scan_joints(), scratch, 0.005, &part).ok);
  // Same seed, same motion.
  const GraspPlan again = plan_to_place(blocked, o);
  ASSERT_EQ(again.status, PlanStatus::kSolved);
  EXPECT_EQ(again.trajectory.waypoints, round.trajectory.waypoints);
}

// A known way to the place (MotionOptions::place_via) is joined before the planner is
// asked, checked with the part; one that this pick's world blocks is left for the
// planner.
TEST(PlaceStage, TheLiftJoinsAKnownWayToThePlaceWhenItIsFree) {
  MotionOptions o;
  o.max_state_checks = 100000;
  o.ways_from_above = false;  // the known way or the planner
  const FencedPlace fp = fenced_place(o);
  ASSERT_FALSE(HasFailure());
  const PlacePick& blocked = fp.blocked;
  const GraspPlan planned = plan_to_place(blocked, o);
  ASSERT_EQ(planned.status, PlanStatus::kSolved) << planned.message;
  ASSERT_FALSE(planned.place_direct);
  EXPECT_FALSE(planned.place_via) << "no known way given";
  // The planner's own way round, from its second waypoint on, is a known way there.
  const Trajectory& t = planned.trajectory;
  const size_t place_at = static_cast<size_t>(t.stage_begin(TrajectoryStage::kPlace));
  ASSERT_GE(t.waypoints.size(), place_at + 3) << "a way round has a waypoint between lift and place";
  auto way = std::make_shared<std::vector<JointVector>>(t.waypoints.begin() + static_cast<std::ptrdiff_t>(place_at) + 1,
                                                        t.waypoints.end());
  MotionOptions with_way = o;
  with_way.place_via = {way};
  const GraspPlan joined = plan_to_place(blocked, with_way);
  ASSERT_EQ(joined.status, PlanStatus::kSolved) << joined.message;
  EXPECT_TRUE(joined.place_via);
  EXPECT_NE(joined.message.find("to the place along the kept way"), std::string::npos) << joined.message;
  const Trajectory& j = joined.trajectory;
  EXPECT_EQ(j.waypoints.back(), place_joints());
  auto& d = planning_data();
  RobotScratch scratch(*d.robot, blocked.world);
  const GraspPlanner planner(*d.robot);
  const CarriedPart part = held_part(j, blocked.part_pose);
  EXPECT_TRUE(planner.check(j, scan_joints(), scratch, 0.005, &part).ok);
  // Unsimplified, the joined leg is the lift and the way's own waypoints (greedily
  // shortcut), and it costs fewer checks than planning (unsimplified too); simplified,
  // it is no slower.
  MotionOptions raw = with_way;
  raw.simplify = false;
  const GraspPlan joined_raw = plan_to_place(blocked, raw);
  ASSERT_EQ(joined_raw.status, PlanStatus::kSolved) << joined_raw.message;
  ASSERT_TRUE(joined_raw.place_via);
  const Trajectory& jr = joined_raw.trajectory;
  const size_t joined_at = static_cast<size_t>(jr.stage_begin(TrajectoryStage::kPlace));
  EXPECT_LE(jr.waypoints.size() - joined_at, way->size() + 1) << "the lift, then the way (shortcut)";
  for (size_t k = joined_at + 1; k < jr.waypoints.size(); ++k) {
    EXPECT_NE(std::find(way->begin(), way->end(), jr.waypoints[k]), way->end()) << "waypoint " << k << " is the way's";
  }
  MotionOptions planned_raw = o;
  planned_raw.simplify = false;
  EXPECT_LT(joined_raw.state_checks, plan_to_place(blocked, planned_raw).state_checks)
      << "joining a known way costs fewer checks than planning";
  EXPECT_LE(j.duration(), jr.duration() + 1e-9);

  // A way through the bin floor: the planner plans round as without it.
  JointVector into_floor = place_joints();
  into_floor[1] += 1.2;
  into_floor[2] -= 0.3;
  ASSERT_TRUE(scratch.in_collision(into_floor, false)) << "the detour really collides";
  MotionOptions bad_way = o;
  bad_way.place_via = {std::make_shared<std::vector<JointVector>>(std::vector<JointVector>{into_floor, place_joints()})};
  const GraspPlan round = plan_to_place(blocked, bad_way);
  ASSERT_EQ(round.status, PlanStatus::kSolved) << round.message;
  EXPECT_FALSE(round.place_via);
  EXPECT_EQ(round.trajectory.waypoints, planned.trajectory.waypoints) << "the same plan as with no way given";

  // A joined way that the independent check refuses on its place stage is mended where
  // it was refused: the stretch over the bad waypoint planned again at half the
  // resolution, the rest of the way kept. A refusal the mend cannot take (the
  // approach's first waypoint) makes the whole plan again at half the resolution
  // (GraspPlanner::plan), and refused every time it fails. The test hook spoils the
  // first trajectory checked: a place waypoint (or the first waypoint after the start,
  // the pre-grasp of this direct transfer) moved into the floor.
  for (const TrajectoryStage spoiled : {TrajectoryStage::kPlace, TrajectoryStage::kTransfer}) {
    MotionOptions spoil = with_way;
    int checks = 0;
    spoil.tamper = [&](Trajectory* tr) {
      if (checks++ > 0) return;
      const int at = spoiled == TrajectoryStage::kPlace ? tr->stage_begin(TrajectoryStage::kPlace) + 1 : 1;
      ASSERT_LT(at + 1, static_cast<int>(tr->waypoints.size()));
      tr->waypoints[static_cast<size_t>(at)] = into_floor;
    };
    const GraspPlan p = plan_to_place(blocked, spoil);
    if (spoiled == TrajectoryStage::kPlace) {
      ASSERT_EQ(p.status, PlanStatus::kSolved) << p.message;
      EXPECT_EQ(checks, 2) << "checked again after the mend";
      EXPECT_EQ(p.segments_replanned, 1);
      EXPECT_TRUE(p.place_via) << "the rest of the way kept";
      EXPECT_NE(p.message.find("planned again at 2.5 mm"), std::string::npos) << p.message;
      EXPECT_EQ(p.resolution_m, with_way.resolution_m) << "not the whole plan made again";
      const std::vector<JointVector>& was = joined.trajectory.waypoints;
      const std::vector<JointVector>& now = p.trajectory.waypoints;
      const size_t at = static_cast<size_t>(joined.trajectory.stage_begin(TrajectoryStage::kPlace)) + 1;
      ASSERT_GE(now.size(), was.size() - 1);
      EXPECT_TRUE(std::equal(was.begin(), was.begin() + static_cast<std::ptrdiff_t>(at), now.begin()))
          << "the same up to the refused stretch";
      EXPECT_TRUE(std::equal(was.begin() + static_cast<std::ptrdiff_t>(at + 1), was.end(),
                             now.end() - static_cast<std::ptrdiff_t>(was.size() - at - 1)))
          << "and the same after it";
      EXPECT_EQ(std::find(now.begin(), now.end(), into_floor), now.end());
      const CarriedPart held = held_part(p.trajectory, blocked.part_pose);
      EXPECT_TRUE(planner.check(p.trajectory, scan_joints(), scratch, 0.005, &held).ok);
    } else {
      ASSERT_EQ(p.status, PlanStatus::kSolved) << p.message;
      EXPECT_EQ(checks, 2) << "a refused approach is not mended: the plan is made again";
      EXPECT_EQ(p.segments_replanned, 0);
      EXPECT_EQ(p.resolution_m, with_way.resolution_m / 2);
      EXPECT_NE(p.message.find("planned again at 2.5 mm"), std::string::npos) << p.message;
      EXPECT_NE(p.message.find("independent check"), std::string::npos) << "the refusal is named: " << p.message;
    }
  }
  // Refused every time: the plan fails, after one second pass.
  {
    MotionOptions spoil = with_way;
    int checks = 0;
    spoil.tamper = [&](Trajectory* tr) {
      ++checks;
      tr->waypoints[1] = into_floor;
    };
    const GraspPlan p = plan_to_place(blocked, spoil);
    EXPECT_EQ(p.status, PlanStatus::kInvalidTrajectory) << p.message;
    EXPECT_EQ(checks, 2);
    EXPECT_TRUE(p.trajectory.waypoints.empty());
  }

  // A way that does not end at the place is refused.
  MotionOptions wrong = o;
  wrong.place_via = {std::make_shared<std::vector<JointVector>>(std::vector<JointVector>{scan_joints()})};
  EXPECT_THROW(plan_to_place(blocked, wrong), InputError);
}

// PRM checks goal states on a thread of its own while the calling thread grows the
// roadmap: that thread's scratch must carry the part too (in the ThreadSanitizer build
// this is the race check of the carried leg).
TEST(PlaceStage, PlannersWithThreadsOfTheirOwnCarryThePartThere) {
  const PlacePick free = place_pick({});
  ASSERT_FALSE(free.filtered.feasible.empty());
  MotionOptions o;
  o.planner = "PRM";
  o.direct_first = false;
  const GraspPlan p = plan_to_place(free, o);
  ASSERT_NE(p.status, PlanStatus::kInvalidTrajectory) << p.message;
  if (p.status != PlanStatus::kSolved) GTEST_SKIP() << "PRM found no path in the budget: " << p.message;
  auto& d = planning_data();
  RobotScratch scratch(*d.robot, free.world);
  const CarriedPart part = held_part(p.trajectory, free.part_pose);
  EXPECT_TRUE(GraspPlanner(*d.robot).check(p.trajectory, scan_joints(), scratch, 0.005, &part).ok);
}

TEST(PlaceStage, APlacePositionTheHeldPartCannotReachIsAGraspFailure) {
  const PlacePick free = place_pick({});
  ASSERT_FALSE(free.filtered.feasible.empty());
  MotionOptions o;
  o.max_state_checks = 100000;
  const GraspPlan direct = plan_to_place(free, o);
  ASSERT_EQ(direct.status, PlanStatus::kSolved) << direct.message;
  // A box where the part hangs at the place position.
  auto& d = planning_data();
  const CarriedPart held = held_part(direct.trajectory, free.part_pose);
  Pose box = Pose::Identity();
  box.translation() = (d.cell.base_from_flange(place_joints()) * held.flange_from_part).translation();
  const PlacePick blocked = place_pick({box_at("conveyor_guard", box, Eigen::Vector3d(0.04, 0.04, 0.04))});
  const GraspPlan p = plan_to_place(blocked, o);
  EXPECT_EQ(p.status, PlanStatus::kPlaceBlocked) << p.message;
  EXPECT_TRUE(p.trajectory.empty());
  EXPECT_EQ(failure_reason(p.status), FailureReason::PlaceBlocked);
  EXPECT_STREQ(to_string(FailureReason::PlaceBlocked), "place_blocked");
}

TEST(ClutteredCell, EveryPickIsPlannedThroughTheWholeCycleAndBackToTheStart) {
  const Cell cell = load_cell(source("robots/platform1_cluttered.cell.yaml"));
  ASSERT_TRUE(cell.place.has_value());
  auto& d = planning_data();
  const PickPlanner planner(cell, {d.part});
  const Pose pose = flat_in_bin(cell, d.part, 0.03, -0.02, 0.4);
  const PickScene scene = scene_with(cell, d.part, pose);
  PlanOptions po;
  po.check_budget = 400000;
  po.budget_ms = 20000;
  po.grasp_budget_ms = 20000;
  const PickPlan p = planner.plan(scene, {{"t_part", PoseFrame::kBase, pose, 0.9}}, po);
  ASSERT_EQ(p.status, PlanStatus::kSolved) << p.message;
  const Trajectory& t = p.trajectory;
  const JointVector start = cell.scan_poses.front().joints;
  EXPECT_EQ(t.waypoints.front(), start);
  EXPECT_EQ(t.waypoints.back(), start) << "the cycle ends where the next scan is taken";
  const int place = t.stage_begin(TrajectoryStage::kPlace), back = t.stage_begin(TrajectoryStage::kReturn);
  ASSERT_GT(place, t.stage_begin(TrajectoryStage::kRetreat));
  ASSERT_GT(back, place);
  EXPECT_EQ(t.waypoints[static_cast<size_t>(back)], cell.place->joints);
  EXPECT_FALSE(p.place_direct) << "the fence stands between the bin and the conveyor";
  EXPECT_TRUE(p.place_via || p.place_roadmap)
      << "the part is carried along the cell's kept way or through its roadmap, checked in this pick's world";
  EXPECT_TRUE(p.return_kept) << "the kept way back is free in this pick's world";
  EXPECT_DOUBLE_EQ(p.motion_time_s, t.duration());
  ASSERT_EQ(p.executed_attempt, static_cast<int>(p.attempts.size()) - 1);
  EXPECT_DOUBLE_EQ(p.attempts.back().motion_time_s, t.duration());
  // The whole cycle, part included on the place stage, passes the dense check.
  const CollisionWorld world = make_pick_world(scene.world, d.part, pose, 0.003);
  RobotScratch scratch(planner.robot(), world);
  const CarriedPart held = planner.carried_part(p);
  ASSERT_NE(held.body, nullptr);
  EXPECT_EQ(held.body->size(), carried_part_body(d.part, planner.options().carried_part_margin_m)->size());
  const JointVector& q_grasp = t.waypoints[static_cast<size_t>(t.stage_begin(TrajectoryStage::kRetreat))];
  EXPECT_LT(((cell.base_from_flange(q_grasp) * held.flange_from_part).matrix() - pose.matrix()).norm(), 1e-9)
      << "the part sits on the flange where the estimate put it at the grasp";
  EXPECT_TRUE(planner.grasp_planner().check(t, start, scratch, 0.005, &held).ok);
  PickPlan unsolved = p;
  unsolved.status = PlanStatus::kNoPath;
  EXPECT_EQ(planner.carried_part(unsolved).body, nullptr);
  // And another planner of the same cell plans the same.
  const PickPlanner twin(cell, {d.part});
  const PickPlan q = twin.plan(scene, {{"t_part", PoseFrame::kBase, pose, 0.9}}, po);
  EXPECT_EQ(q.trajectory.waypoints, t.waypoints);
  // Without the kept way the planner carries the part round on its own.
  PlanOptions own = po;
  own.place_via_kept_way = false;
  own.use_roadmap = false;
  const PickPlan r = planner.plan(scene, {{"t_part", PoseFrame::kBase, pose, 0.9}}, own);
  ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
  EXPECT_FALSE(r.place_via);
  EXPECT_NE(r.message.find(po.motion.planner + " to the place"), std::string::npos) << r.message;
}

// Platform 1's cluttered cell and its planner, the T-part flat in the bin, budgets no
// plan comes near, and the plan of that free pick.
struct ClutteredPick {
  Cell cell = load_cell(source("robots/platform1_cluttered.cell.yaml"));
  PickPlanner planner{cell, {planning_data().part}};
  Pose pose = flat_in_bin(cell, planning_data().part, 0.03, -0.02, 0.4);
  PlanOptions po = [] {
    PlanOptions o;
    o.check_budget = 400000;
    o.budget_ms = 20000;
    o.grasp_budget_ms = 20000;
    return o;
  }();
  std::vector<ObjectPose> estimates{{"t_part", PoseFrame::kBase, pose, 0.9}};
  PickPlan first = planner.plan(scene_with(cell, planning_data().part, pose), estimates, po);
};

TEST(ClutteredCell, AKeptWayBackThatThisPickBlocksIsPlannedAfresh) {
  const ClutteredPick c;
  auto& d = planning_data();
  ASSERT_EQ(c.first.status, PlanStatus::kSolved) << c.first.message;
  ASSERT_TRUE(c.first.return_kept);
  // A box on the flange's way halfway back.
  const Trajectory& t = c.first.trajectory;
  const double mid = 0.5 * (t.times[static_cast<size_t>(t.stage_begin(TrajectoryStage::kReturn))] + t.duration());
  const Pose flange = c.cell.base_from_flange(t.position_at(mid));
  const PickScene blocked = scene_with(c.cell, d.part, c.pose, {box_at("cart", flange, Eigen::Vector3d::Constant(0.03))});
  const PickPlan p = c.planner.plan(blocked, c.estimates, c.po);
  ASSERT_EQ(p.status, PlanStatus::kSolved) << p.message;
  EXPECT_FALSE(p.return_kept);
  EXPECT_EQ(p.trajectory.waypoints.back(), c.cell.scan_poses.front().joints);
  const CollisionWorld world = make_pick_world(blocked.world, d.part, c.pose, 0.003);
  RobotScratch scratch(c.planner.robot(), world);
  EXPECT_TRUE(c.planner.grasp_planner().check(p.trajectory, c.cell.scan_poses.front().joints, scratch, 0.005).ok);
  EXPECT_FALSE(c.planner.grasp_planner().check(t, c.cell.scan_poses.front().joints, scratch, 0.005).ok)
      << "the first cycle's way back runs through the box";
}

// A box on the kept way to the place: the place leg can join neither it nor (up out of
// the bin) its start, and goes through the cell's roadmap, checked with the part in
// this pick's world; the plan passes the dense check, another planner of the cell plans
// the same, and without the roadmap the planner carries the part round.
TEST(ClutteredCell, APlaceLegTheKeptWaysCannotDoGoesThroughTheCellsRoadmap) {
  const ClutteredPick c;
  auto& d = planning_data();
  ASSERT_EQ(c.first.status, PlanStatus::kSolved) << c.first.message;
  PlanOptions kept_only = c.po;
  kept_only.use_roadmap = false;
  const PickPlan along = c.planner.plan(scene_with(c.cell, d.part, c.pose), c.estimates, kept_only);
  ASSERT_TRUE(along.place_via) << "without the roadmap the free pick's part goes along a kept way: " << along.message;
  // A box around the flange halfway along each kept way (by length in joint space).
  std::vector<PlacedShape> boxes;
  for (const auto& way : c.planner.place_ways("t_part", c.cell.scan_poses.front().joints)) {
    const Trajectory t = timed_path(*way, TrajectoryStage::kPlace, c.cell.max_velocity, c.cell.max_acceleration);
    Pose at = Pose::Identity();
    at.translation() = c.cell.base_from_flange(t.position_at(0.5 * t.duration())).translation();
    boxes.push_back(box_at("cart " + std::to_string(boxes.size()), at, Eigen::Vector3d::Constant(0.15)));
  }
  ASSERT_FALSE(boxes.empty());
  const PickScene blocked = scene_with(c.cell, d.part, c.pose, boxes);
  const PickPlan p = c.planner.plan(blocked, c.estimates, c.po);
  ASSERT_EQ(p.status, PlanStatus::kSolved) << p.message;
  EXPECT_FALSE(p.place_via) << p.message;
  EXPECT_TRUE(p.transfer_roadmap || p.place_roadmap) << p.message;
  EXPECT_NE(p.message.find("through the cell's roadmap"), std::string::npos) << p.message;
  const CollisionWorld world = make_pick_world(blocked.world, d.part, c.pose, 0.003);
  RobotScratch scratch(c.planner.robot(), world);
  const CarriedPart held = c.planner.carried_part(p);
  EXPECT_TRUE(c.planner.grasp_planner().check(p.trajectory, c.cell.scan_poses.front().joints, scratch, 0.0025, &held).ok)
      << "densely, at half the resolution, with the part";
  const PickPlanner twin(c.cell, {d.part});
  EXPECT_EQ(twin.plan(blocked, c.estimates, c.po).trajectory.waypoints, p.trajectory.waypoints);
  PlanOptions own = c.po;
  own.use_roadmap = false;
  const PickPlan q = c.planner.plan(blocked, c.estimates, own);
  EXPECT_FALSE(q.transfer_roadmap || q.place_roadmap);
  if (q.status == PlanStatus::kSolved) {
    EXPECT_NE(q.message.find(c.po.motion.planner), std::string::npos) << q.message;
  }
  PickPlannerOptions bad;
  bad.roadmap_nodes = -1;
  EXPECT_THROW(PickPlanner(c.cell, {d.part}, bad), InputError);
  PickPlannerOptions none;
  none.roadmap_nodes = 0;
  const PickPlan r = PickPlanner(c.cell, {d.part}, none).plan(blocked, c.estimates, c.po);
  EXPECT_FALSE(r.transfer_roadmap || r.place_roadmap) << "no roadmap built";
}

// The way kept for the part is free in every hold (every grasp, every turn of the cup;
// whether the robot's own way, planned without it, carries it clear depends on the
// draw), and a pick of a shipped scan joins it when the roadmap is not asked; asked, the
// roadmap's way is faster there and is taken.
TEST(ClutteredCell, TheWayKeptForThePartIsFreeHoweverItIsHeld) {
  const Cell cell = load_cell(source("robots/platform2_cluttered.cell.yaml"));
  const ObjectModel sheet = load_object_model(source("objects/bent_sheet/object.yaml"));
  const PickPlanner planner(cell, {sheet});
  const JointVector start = cell.scan_poses.front().joints;
  const auto ways = planner.place_ways(sheet.name, start);
  ASSERT_EQ(ways.size(), 2u) << "the robot's own way and the part's";
  EXPECT_TRUE(ways == planner.place_ways(sheet.name, start)) << "kept: the same ways every time";
  // The cell's static world as the planner sees it (its fixtures grown, grasp_planner.h).
  const CollisionWorld world = CollisionWorld(cell.bin, cell.static_geometry, BinMap(cell.bin))
                                   .with_static_clearance(fixture_clearance(MotionOptions{}.resolution_m));
  RobotScratch scratch(planner.robot(), world);
  const auto body = carried_part_body(sheet, planner.options().carried_part_margin_m);
  // Every hold: flange_from_part = flange_from_tcp * (object_from_tcp * turn)^-1.
  std::vector<CarriedPart> holds;
  for (const Grasp& g : sheet.grasps.grasps) {
    const TcpInfo* tcp = cell.tool.find_tcp(g.tool);
    ASSERT_NE(tcp, nullptr);
    for (int v = 0; v < tcp->variants; ++v) {
      const Pose tcp_pose = variant_pose(g.object_from_tcp, g, 2 * M_PI * v / tcp->variants);
      holds.push_back(CarriedPart{body, tcp->flange_from_tcp * tcp_pose.inverse()});
    }
  }
  const auto free_in = [&](const std::vector<JointVector>& way, const CarriedPart& held) {
    const Trajectory t = timed_path(way, TrajectoryStage::kPlace, cell.max_velocity, cell.max_acceleration);
    return planner.grasp_planner().check(t, way.front(), scratch, 0.005, &held).ok;
  };
  // A seeded sample of the holds (all of them take seconds to check).
  std::shuffle(holds.begin(), holds.end(), std::mt19937(7));
  holds.resize(std::min<size_t>(holds.size(), 150));
  int part_blocked = 0;
  for (const CarriedPart& held : holds) part_blocked += free_in(*ways[1], held) ? 0 : 1;
  EXPECT_EQ(part_blocked, 0) << "of " << holds.size() << " holds";
  // The check carries the part: held half a metre further out along the tool, it meets
  // something on the way.
  CarriedPart far = holds.front();
  far.flange_from_part.translation() += Eigen::Vector3d(0, 0, 0.5);
  EXPECT_FALSE(free_in(*ways[1], far));
  EXPECT_EQ(ways[0]->back(), cell.place->joints);
  EXPECT_EQ(ways[1]->back(), cell.place->joints);
  EXPECT_EQ(ways[1]->front(), start);

  const Scan scan = load_scan(source("benchmarks/data/platform2_cluttered/binpick/0001"));
  PlanOptions po;
  po.check_budget = 400000;
  po.budget_ms = 20000;
  po.grasp_budget_ms = 20000;
  po.use_roadmap = false;  // the kept way, not the roadmap's when that is faster
  const PickPlan p = planner.plan(scan, scan.estimates, po);
  ASSERT_EQ(p.status, PlanStatus::kSolved) << p.message;
  EXPECT_TRUE(p.place_via) << p.message;
  // With the roadmap asked too, each pick of the shipped scans carries the part along the
  // faster of the two (the grasp is chosen before the motion): never slower than along
  // the kept way, and through the roadmap where that is faster.
  PlanOptions both = po;
  both.use_roadmap = true;
  int through_faster = 0, compared = 0;
  for (const char* name : {"0001", "0002", "0003", "0004", "0005", "0006", "0007", "0008"}) {
    const Scan s = load_scan(source(std::string("benchmarks/data/platform2_cluttered/binpick/") + name));
    const PickPlan kept = planner.plan(s, s.estimates, po), best = planner.plan(s, s.estimates, both);
    if (kept.status != PlanStatus::kSolved || best.status != PlanStatus::kSolved) continue;
    ++compared;
    ASSERT_EQ(best.grasp_id, kept.grasp_id) << name;
    EXPECT_LE(best.motion_time_s, kept.motion_time_s + 1e-9) << name << ": " << best.message;
    if (best.place_roadmap && kept.place_via && best.motion_time_s < kept.motion_time_s) ++through_faster;
  }
  EXPECT_GE(compared, 2) << "of 8 scans solved both ways";
  EXPECT_GT(through_faster, 0) << "of " << compared << " scans";
  PlanOptions own = po;
  own.place_via_kept_way = false;
  own.use_roadmap = false;
  const PickPlan q = planner.plan(scan, scan.estimates, own);
  ASSERT_EQ(q.status, PlanStatus::kSolved) << q.message;
  EXPECT_FALSE(q.place_via);
  EXPECT_LT(p.state_checks, q.state_checks) << "joining the kept way costs fewer checks than planning";
}

TEST(ClutteredCell, PlaceKeyIsReadAndCheckedWithItsLine) {
  std::ifstream in(source("robots/platform1_cluttered.cell.yaml"));
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const std::string good = "joints: [-1.35, -0.75, 1.55, 0, 0.7708, 0]";
  const size_t at = s.find(good);
  ASSERT_NE(at, std::string::npos);
  s.replace(at, good.size(), "joints: [-1.35, -0.75, 1.55, 0, 0.7708]");
  const std::string dir = testing::scratch_dir().string();
  const std::string path = dir + "/bad_place.cell.yaml";
  {
    std::ofstream out(path);
    out << s;
  }
  // Relative paths in it (the URDF, the calibration) are next to the real one.
  std::string fixed = s;
  for (const char* rel : {"kr5_sixx_r650.urdf", "platform1.calib.yaml"}) {
    const size_t r = fixed.find(rel);
    ASSERT_NE(r, std::string::npos);
    fixed.replace(r, std::string(rel).size(), source(std::string("robots/") + rel));
  }
  {
    std::ofstream out(path);
    out << fixed;
  }
  try {
    load_cell(path);
    FAIL() << "five joint values were accepted for a six-joint robot";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bad_place.cell.yaml"), std::string::npos) << what;
    EXPECT_NE(what.find("joints"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace binpick
