#include "binpick/planning/pick_planner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <atomic>
#include <chrono>
#include <thread>

#include "binpick/core/error.h"
#include "binpick/learning/experience_log.h"
#include "planning/planning_scenes.h"
#include "support/scratch.h"

namespace binpick {
namespace {

using testing::add_surface_points;
using testing::box_at;
using testing::flat_in_bin;
using testing::map_from_points;
using testing::planning_data;
using testing::scan_joints;
using testing::scene_with;

Pose part_pose() { return flat_in_bin(planning_data().cell, planning_data().part, 0.03, -0.02, 0.4); }
Pose other_pose() { return flat_in_bin(planning_data().cell, planning_data().part, -0.09, 0.06, -0.9); }

PickScene two_part_scene(const std::vector<PlacedShape>& obstacles = {}, const Pose& target = part_pose()) {
  auto& d = planning_data();
  std::vector<Eigen::Vector3f> points;
  add_surface_points(*d.part.mesh, target, 0.003, &points);
  add_surface_points(*d.part.mesh, other_pose(), 0.003, &points);
  std::vector<PlacedShape> statics = d.cell.static_geometry;
  statics.insert(statics.end(), obstacles.begin(), obstacles.end());
  BinMap map = map_from_points(d.cell.bin, points);
  CollisionWorld world(d.cell.bin, statics, map);
  return PickScene{Pose::Identity(), std::move(map), std::move(world), 0.0, {}};
}

// The part stood on its narrow edge: every grasp of its large faces points sideways, so
// none is feasible from above, though the part lies in the bin.
Pose on_edge(Pose p) {
  p.linear() = p.linear() * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  p.translation().z() += 0.02;
  return p;
}

std::vector<ObjectPose> estimates(const Pose& target = part_pose()) {
  return {{"t_part", PoseFrame::kBase, other_pose(), 0.55},
          {"unknown_part", PoseFrame::kBase, target, 0.99},
          {"t_part", PoseFrame::kBase, target, 0.9}};
}

const PickPlanner& shared_planner() {
  static const PickPlanner planner(planning_data().cell, {planning_data().part});
  return planner;
}

PlanOptions options() {
  PlanOptions o;
  o.start = scan_joints();
  o.budget_ms = 5000;
  o.grasp_budget_ms = 2000;
  return o;
}

// Platform 2's suction tool carries the sensor housing off its axis (0.12 m along the
// flange's x). A plate over the housing's way down, clear of it at the pre-grasp and at
// the grasp, blocks every Cartesian approach of the cup's first turn; the pick planner
// then tries the cup's other turns about its axis (TcpInfo::variants), within the
// grasp's budget and as the same attempt, and one of them passes beside the plate.
TEST(PickPlanner, ABlockedGraspIsTriedWithTheGrippersOtherTurns) {
  const Cell cell = load_cell(testing::source("robots/platform2.cell.yaml"));
  ObjectModel part = load_object_model(testing::source("objects/bent_sheet/object.yaml"));
  for (Grasp& g : part.grasps.grasps) g.pregrasp_distance = 0.15;
  const Pose pose = flat_in_bin(cell, part, 0.0, 0.0, 0.0);
  const std::vector<ObjectPose> est{{part.name, PoseFrame::kBase, pose, 0.9}};
  PlanOptions po;
  po.start = cell.scan_poses.front().joints;
  po.budget_ms = 20000;
  po.grasp_budget_ms = 20000;
  po.check_budget = 400000;
  po.motion.plan_approach = false;  // the transfer to the straight part could go round the plate too
  const PickPlanner planner(cell, {part});
  const PickPlan free = planner.plan(scene_with(cell, part, pose), est, po);
  ASSERT_EQ(free.status, PlanStatus::kSolved) << free.message;
  ASSERT_EQ(free.variant, 0);
  ASSERT_EQ(free.attempts.size(), 1u);
  const Trajectory& t = free.trajectory;
  const Pose flange = cell.base_from_flange(t.waypoints[static_cast<size_t>(t.stage_begin(TrajectoryStage::kRetreat))]);
  // In the flange frame at the grasp the housing spans z 0.02..0.08 (0.17 m higher at
  // the pre-grasp, 0.02 m at the approach's straight part); the plate at z -0.035.
  Pose plate = flange;
  plate.translation() = flange * Eigen::Vector3d(0.20, 0.0, -0.035);
  const PickScene blocked = scene_with(cell, part, pose, {box_at("plate", plate, Eigen::Vector3d(0.20, 0.30, 0.01))});

  const PickPlan turned = planner.plan(blocked, est, po);
  ASSERT_EQ(turned.status, PlanStatus::kSolved) << turned.message;
  EXPECT_EQ(turned.grasp_id, free.grasp_id);
  EXPECT_NE(turned.variant, 0);
  EXPECT_EQ(turned.attempts.size(), 1u) << "the turns are one attempt of one grasp";
  EXPECT_NE(turned.message.find("gripper turned"), std::string::npos) << turned.message;
  EXPECT_EQ(turned.attempts.back().notes.find("gripper turned"), 0u) << turned.attempts.back().notes;

  // The filter alone (no turns) leaves the grasp blocked.
  PickPlannerOptions one_turn;
  one_turn.filter.try_variants = false;
  const PickPlanner single(cell, {part}, one_turn);
  const PickPlan stuck = single.plan(blocked, est, po);
  ASSERT_FALSE(stuck.tried.empty());
  EXPECT_EQ(stuck.tried.front().grasp_id, free.grasp_id);
  EXPECT_EQ(stuck.tried.front().status, PlanStatus::kApproachBlocked) << stuck.tried.front().message;
}

TEST(PickPlanner, PicksTheBestScoredKnownObjectAndRecordsTheAttempt) {
  const PickPlan p = shared_planner().plan(two_part_scene(), estimates(), options());
  ASSERT_EQ(p.status, PlanStatus::kSolved) << p.message;
  EXPECT_EQ(p.estimate_index, 2);  // 0.99 is of an unknown object
  EXPECT_EQ(p.object, "t_part");
  EXPECT_GT(p.feasible_grasps, 0);
  ASSERT_EQ(p.attempts.size(), p.tried.size());
  ASSERT_EQ(p.executed_attempt, static_cast<int>(p.attempts.size()) - 1);
  const AttemptRecord& a = p.attempts.back();
  EXPECT_EQ(a.grasp_id, p.grasp_id);
  EXPECT_EQ(a.cell, "platform1");
  EXPECT_EQ(a.policy, "highest_priority");
  EXPECT_EQ(a.planning_status, "solved");
  EXPECT_EQ(a.candidates.size(), static_cast<size_t>(p.feasible_grasps));
  EXPECT_DOUBLE_EQ(a.pose_score, 0.9);
  EXPECT_GT(p.motion_time_s, 0);
  EXPECT_NEAR(p.motion_time_s, p.trajectory.duration(), 0);
  EXPECT_GT(p.path_length_rad, 0);
  EXPECT_GT(p.timings.filter_ms, 0);
  EXPECT_GE(p.timings.total_ms, p.timings.filter_ms);
  // Highest priority first: the grasp planned has the best priority of Omega(p).
  int best = 1000;
  for (const CandidateGrasp& c : a.candidates) best = std::min(best, c.priority);
  EXPECT_EQ(p.tried.front().priority, best);
}

// The pick planner plans among fixtures grown by fixture_clearance (grasp_planner.h): a
// box half that clearance off the robot at the start is in the way of every motion from
// it, and one twice that clearance off is not; a motion into it is refused by name.
TEST(PickPlanner, FixturesAreKeptAtTheirClearance) {
  const Cell& cell = planning_data().cell;
  const Eigen::Vector3d flange = cell.base_from_flange(scan_joints()).translation();
  // A 4 cm box beside the flange, moved in along -y until the robot at the start meets it.
  auto box_off = [&](double y) {
    Pose p = Pose::Identity();
    p.translation() = flange + Eigen::Vector3d(0, y, 0);
    return box_at("cart", p, Eigen::Vector3d::Constant(0.04));
  };
  auto scene_at = [&](double y) { return scene_with(cell, planning_data().part, part_pose(), {box_off(y)}); };
  auto touches = [&](double y) {
    const PickScene s = scene_at(y);
    return RobotScratch(shared_planner().robot(), s.world).in_collision(scan_joints());
  };
  double in = 0, out = 0.5;
  ASSERT_TRUE(touches(in));
  ASSERT_FALSE(touches(out));
  while (out - in > 1e-6) {
    const double mid = (in + out) / 2;
    (touches(mid) ? in : out) = mid;
  }
  const double clearance = fixture_clearance(options().motion.resolution_m);
  const std::vector<ObjectPose> part{{"t_part", PoseFrame::kBase, part_pose(), 0.9}};
  const PickPlan near = shared_planner().plan(scene_at(out + clearance / 2), part, options());
  EXPECT_EQ(near.status, PlanStatus::kStartInCollision) << near.message;
  // The independent check names what a refused motion meets.
  const PickScene s = scene_at(out - 0.001);
  RobotScratch scratch(shared_planner().robot(), s.world);
  Trajectory line;
  JointVector away = scan_joints();
  away[0] += 0.3;
  append_waypoint(&line, away, TrajectoryStage::kTransfer);
  append_waypoint(&line, scan_joints(), TrajectoryStage::kTransfer);
  time_parameterize(&line, cell.max_velocity, cell.max_acceleration);
  const TrajectoryCheck into = shared_planner().grasp_planner().check(line, away, scratch, 0.005);
  ASSERT_FALSE(into.ok);
  EXPECT_NE(into.problem.find("touches cart)"), std::string::npos) << into.problem;
  const PickPlan clear = shared_planner().plan(scene_at(out + 2 * clearance), part, options());
  EXPECT_EQ(clear.status, PlanStatus::kSolved) << clear.message;
}

// A newly published priority set goes in force at the next plan, whole: the plan made
// before keeps the set it started with, and what is planned after follows the new one.
TEST(PickPlanner, ANewGraspDatabaseIsInForceFromTheNextPlan) {
  PickPlannerOptions po;
  std::vector<PickRecord> picks;
  po.pick_recorder = [&](const PickRecord& r, const std::vector<AttemptRecord>&) { picks.push_back(r); };
  PickPlanner planner(planning_data().cell, {planning_data().part}, po);
  const PickPlan before = planner.plan(two_part_scene(), estimates(), options());
  ASSERT_EQ(before.status, PlanStatus::kSolved) << before.message;
  EXPECT_EQ(before.priority_set, planning_data().part.grasps.priority_set);
  // The new set ranks the grasp tried first last and names itself.
  GraspDatabase next = planning_data().part.grasps;
  next.priority_set = "updated-7";
  next.priority_levels = static_cast<int>(next.grasps.size());
  const std::string first = before.tried.front().grasp_id;
  int rank = 1;
  for (Grasp& g : next.grasps) g.priority = g.id == first ? static_cast<int>(next.grasps.size()) : rank++;
  planner.set_grasp_database(next);
  EXPECT_EQ(planner.find_object("t_part")->grasps.priority_set, "updated-7");
  const PickPlan after = planner.plan(two_part_scene(), estimates(), options());
  ASSERT_EQ(after.status, PlanStatus::kSolved) << after.message;
  EXPECT_EQ(after.priority_set, "updated-7");
  EXPECT_NE(after.tried.front().grasp_id, first);
  for (const AttemptRecord& a : after.attempts) EXPECT_EQ(a.priority_set, "updated-7");
  // The earlier plan is reported with the set it was made with.
  planner.report(before, PickOutcome{true, FailureReason::None, ""});
  planner.report(after, PickOutcome{true, FailureReason::None, ""});
  ASSERT_EQ(picks.size(), 2u);
  EXPECT_EQ(picks[0].priority_set, planning_data().part.grasps.priority_set);
  EXPECT_EQ(picks[1].priority_set, "updated-7");
  // Refused whole: an object the planner does not have, a tool the cell does not have.
  GraspDatabase other = next;
  other.object = "no_such_part";
  EXPECT_THROW(planner.set_grasp_database(other), InputError);
  GraspDatabase bad_tool = next;
  bad_tool.priority_set = "updated-8";
  bad_tool.grasps.front().tool = "no_such_tool";
  EXPECT_THROW(planner.set_grasp_database(bad_tool), InputError);
  EXPECT_EQ(planner.find_object("t_part")->grasps.priority_set, "updated-7");
}

TEST(PickPlanner, ChooserHookSeesEveryCandidateFilteredAndOrdersThem) {
  auto& d = planning_data();
  PickPlannerOptions po;
  std::vector<PickCandidate> seen;
  po.choose_object = [&seen](const std::vector<PickCandidate>& c) {
    seen = c;
    return std::vector<int>{1, 0};
  };
  const PickPlanner planner(d.cell, {d.part}, po);
  const PickPlan p = planner.plan(two_part_scene(), estimates(), options());
  ASSERT_EQ(p.status, PlanStatus::kSolved) << p.message;
  EXPECT_EQ(p.estimate_index, 2);
  // The chooser saw both known estimates filtered, with their feasible grasps.
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0].estimate_index, 0);
  EXPECT_EQ(seen[1].estimate_index, 2);
  EXPECT_TRUE(seen[0].filtered && seen[1].filtered);
  EXPECT_GT(seen[1].feasible_grasps, 0);
  EXPECT_GT(seen[1].best_success, 0);
  EXPECT_EQ(p.candidates[1].rank, 0);
  // A chooser that leaves out every pickable candidate gets no pick.
  po.choose_object = [](const std::vector<PickCandidate>&) { return std::vector<int>{0}; };
  const PickPlanner only_first(d.cell, {d.part}, po);
  const PickPlan none = only_first.plan(two_part_scene(), estimates(), options());
  EXPECT_NE(none.status, PlanStatus::kSolved);
  EXPECT_TRUE(none.attempts.empty());
  // A chooser's index out of range is an error, not a crash.
  po.choose_object = [](const std::vector<PickCandidate>&) { return std::vector<int>{5}; };
  const PickPlanner bad(d.cell, {d.part}, po);
  EXPECT_THROW(bad.plan(two_part_scene(), estimates(), options()), InputError);
}

// The object order ranks by what the policy in force has learned where it has learned
// something (relearn after its first update), as it ranks an updated database by its
// estimates; a policy without estimates of its own leaves the database's.
TEST(PickPlanner, ObjectOrderRanksByWhatThePolicyLearned) {
  auto& d = planning_data();
  for (const char* policy : {"relearn", "highest_priority"}) {
    PickPlannerOptions po;
    po.policy = policy;
    po.policy_options.relearn_every = 1;
    std::vector<PickCandidate> seen;
    po.choose_object = [&seen](const std::vector<PickCandidate>& c) {
      seen = c;
      std::vector<int> order(c.size());
      for (size_t i = 0; i < c.size(); ++i) order[i] = static_cast<int>(i);
      return order;
    };
    PickPlanner planner(d.cell, {d.part}, po);
    const PickPlan first = planner.plan(two_part_scene(), estimates(), options());
    ASSERT_EQ(first.status, PlanStatus::kSolved) << first.message;
    ASSERT_EQ(seen.size(), 2u);
    const double untried = std::max(seen[0].best_success, seen[1].best_success);
    EXPECT_GT(untried, 0.3);  // the priority mapping of the best feasible grasp
    // One failed attempt: relearn's Eq. (3) now gives every grasp 0 (the failed one's
    // level succeeded 0 of 1, the untried levels fall back to the pooled 0).
    planner.report(first, PickOutcome{false, FailureReason::ObjectSlipped, ""});
    (void)planner.plan(two_part_scene(), estimates(), options());
    ASSERT_EQ(seen.size(), 2u);
    const double after = std::max(seen[0].best_success, seen[1].best_success);
    if (std::string(policy) == "relearn") {
      EXPECT_EQ(after, 0.0);
    } else {
      EXPECT_EQ(after, untried);
    }
  }
}

// The sensor trusts an unpickable part most: the cell picks another instead of stopping.
TEST(PickPlanner, TopScoredPartUnpickableFallsBackToAnotherPart) {
  std::vector<ObjectPose> e = estimates();
  e.push_back({"t_part", PoseFrame::kBase, on_edge(part_pose()), 0.98});
  for (ObjectOrder order : {ObjectOrder::kExpectedSuccess, ObjectOrder::kScore}) {
    PickPlannerOptions po;
    po.object_order = order;
    const PickPlanner planner(planning_data().cell, {planning_data().part}, po);
    const PickPlan p = planner.plan(two_part_scene(), e, options());
    ASSERT_EQ(p.status, PlanStatus::kSolved) << to_string(order) << ": " << p.message;
    EXPECT_EQ(p.estimate_index, 2) << to_string(order);
    ASSERT_EQ(p.candidates.size(), 3u);
    EXPECT_EQ(p.candidates[2].estimate_index, 3);
    EXPECT_TRUE(p.candidates[2].filtered);
    // No grasp from above, or (it overlaps the flat part's map) no way out: unpickable.
    EXPECT_TRUE(p.candidates[2].status == PlanStatus::kNoFeasibleGrasp ||
                p.candidates[2].status == PlanStatus::kRetreatBlockedByPart)
        << to_string(p.candidates[2].status);
    EXPECT_EQ(p.candidates[2].grasps_tried, 0);
    EXPECT_EQ(p.candidates[2].rank, -1);  // never tried: nothing feasible
    EXPECT_EQ(p.candidates[1].rank, 0);
    for (const AttemptRecord& a : p.attempts) EXPECT_DOUBLE_EQ(a.pose_score, 0.9);
  }
}

// The lazy ranking gives the order that filtering every candidate first gives, also
// for a policy whose learned estimates rank the parts (guarded relearn: a part's
// success is that of the grasp the guard lets it try, the bound the best estimate).
TEST(PickPlanner, LazyRankingEqualsFilteringEveryCandidate) {
  std::vector<ObjectPose> e = estimates();
  e[0].score = 0.95;  // the unpickable part first by score
  for (const char* policy : {"highest_priority", "relearn"}) {
    PickPlannerOptions lazy_options;
    lazy_options.policy = policy;
    lazy_options.policy_options.relearn_every = 1;
    lazy_options.policy_options.guard_confidence = std::string(policy) == "relearn" ? 0.7 : 0.0;
    PickPlannerOptions eager = lazy_options;
    eager.choose_object = [](const std::vector<PickCandidate>& c) {
      std::vector<int> order(c.size());
      for (size_t i = 0; i < c.size(); ++i) order[i] = static_cast<int>(i);
      std::stable_sort(order.begin(), order.end(), [&c](int a, int b) {
        const PickCandidate& x = c[static_cast<size_t>(a)];
        const PickCandidate& y = c[static_cast<size_t>(b)];
        if (x.value != y.value) return x.value > y.value;
        return x.score > y.score;
      });
      return order;
    };
    PickPlanner lazy_planner(planning_data().cell, {planning_data().part}, lazy_options);
    PickPlanner eager_planner(planning_data().cell, {planning_data().part}, eager);
    // Rounds 1 and 2 plan after a success, then a success and a failure, were learned.
    for (int round = 0; round < 3; ++round) {
      const PickPlan lazy = lazy_planner.plan(two_part_scene(), e, options());
      const PickPlan all = eager_planner.plan(two_part_scene(), e, options());
      ASSERT_EQ(lazy.status, PlanStatus::kSolved) << policy << ": " << lazy.message;
      EXPECT_EQ(lazy.estimate_index, all.estimate_index) << policy;
      EXPECT_EQ(lazy.grasp_id, all.grasp_id) << policy;
      ASSERT_EQ(lazy.trajectory.waypoints.size(), all.trajectory.waypoints.size()) << policy;
      for (size_t k = 0; k < lazy.trajectory.waypoints.size(); ++k) {
        EXPECT_TRUE(lazy.trajectory.waypoints[k].isApprox(all.trajectory.waypoints[k])) << policy;
      }
      for (size_t k = 0; k < lazy.candidates.size(); ++k) {
        EXPECT_EQ(lazy.candidates[k].rank, all.candidates[k].rank) << policy << " round " << round;
      }
      const PickOutcome outcome = round == 0 ? PickOutcome{true, FailureReason::None, ""}
                                             : PickOutcome{false, FailureReason::ObjectSlipped, ""};
      lazy_planner.report(lazy, outcome);
      eager_planner.report(all, outcome);
    }
  }
}

// The lazy order's bound of a candidate counts only its grasps from above (the filter's
// first step): a part lying upside down, scored above the pickable one, has none (its
// grasps from below are left out here), so it ranks last without a filter, and the plan
// is the one filtering it would give.
TEST(PickPlanner, APartWithNoGraspFromAboveRanksLastWithoutAFilter) {
  ObjectModel part = planning_data().part;
  auto& grasps = part.grasps.grasps;
  grasps.erase(std::remove_if(grasps.begin(), grasps.end(),
                              [](const Grasp& g) { return (g.object_from_tcp.linear() * g.approach_in_tcp).z() > 0; }),
               grasps.end());
  ASSERT_FALSE(grasps.empty());
  Pose flipped = part_pose();
  flipped.linear() = flipped.linear() * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  flipped.translation() = other_pose().translation() + Eigen::Vector3d(0, 0, 0.02);
  const double cone = PickPlannerOptions{}.filter.cone_deg;
  for (const Grasp& g : part.grasps.grasps) {
    ASSERT_FALSE(from_above(flipped * g.object_from_tcp, g, cone)) << g.id << " reaches the flipped part from above";
  }
  const std::vector<ObjectPose> e{{"t_part", PoseFrame::kBase, flipped, 0.99},
                                  {"t_part", PoseFrame::kBase, part_pose(), 0.9}};
  const PickPlanner lazy_planner(planning_data().cell, {part});
  const PickPlan lazy = lazy_planner.plan(two_part_scene(), e, options());
  ASSERT_EQ(lazy.status, PlanStatus::kSolved) << lazy.message;
  EXPECT_EQ(lazy.estimate_index, 1);
  ASSERT_EQ(lazy.candidates.size(), 2u);
  EXPECT_FALSE(lazy.candidates[0].filtered);
  EXPECT_EQ(lazy.candidates[0].rank, -1);
  // Filtering both (a chooser sees every candidate filtered) gives the same plan.
  PickPlannerOptions eager;
  eager.choose_object = [](const std::vector<PickCandidate>& c) {
    EXPECT_EQ(c[0].feasible_grasps, 0);
    return std::vector<int>{1, 0};
  };
  const PickPlanner eager_planner(planning_data().cell, {part}, eager);
  const PickPlan all = eager_planner.plan(two_part_scene(), e, options());
  EXPECT_TRUE(all.candidates[0].filtered);
  EXPECT_EQ(all.grasp_id, lazy.grasp_id);
  EXPECT_EQ(all.trajectory.waypoints.size(), lazy.trajectory.waypoints.size());
}

// A lip over one end of the part (the bin's rim, a fixture): the tool's way up is free,
// but the part in the gripper would hit it. The pick must not be planned on it, and no
// grasp takes the blame.
TEST(PickPlanner, CarriedPartThatWouldHitALipIsNotPickedAndNoGraspIsBlamed) {
  const ObjectModel& part = planning_data().part;
  const Eigen::Vector3d lo = part.mesh_min(), hi = part.mesh_max();
  // Across the end of the part's longest horizontal axis, 3 cm above its top.
  const Eigen::Vector3d extent = hi - lo;
  const int axis = extent.x() >= extent.y() ? 0 : 1;
  Eigen::Vector3d tip = (lo + hi) / 2, size = extent + Eigen::Vector3d::Constant(0.01);
  tip[axis] = hi[axis] - 0.004;
  tip.z() = hi.z() + 0.03;
  size[axis] = 0.008;
  size.z() = 0.004;
  Pose at = part_pose();
  at.translation() = part_pose() * tip;
  const PlacedShape lip = box_at("lip", at, size);
  const std::vector<ObjectPose> only_target{{"t_part", PoseFrame::kBase, part_pose(), 0.9}};
  std::vector<AttemptRecord> recorded;
  PickPlannerOptions po;
  po.recorder = [&recorded](const AttemptRecord& a) { recorded.push_back(a); };
  PickPlanner planner(planning_data().cell, {part}, po);
  // Without the lip the part is picked; with it, it is unpickable by the part's way out.
  const PickPlan free_way = planner.plan(two_part_scene(), only_target, options());
  ASSERT_EQ(free_way.status, PlanStatus::kSolved) << free_way.message;
  const PickPlan blocked = planner.plan(two_part_scene({lip}), only_target, options());
  ASSERT_EQ(blocked.candidates.size(), 1u);
  EXPECT_EQ(blocked.candidates[0].status, PlanStatus::kRetreatBlockedByPart) << blocked.candidates[0].filter_message;
  EXPECT_NE(blocked.candidates[0].filter_message.find("lip"), std::string::npos) << blocked.candidates[0].filter_message;
  EXPECT_NE(blocked.status, PlanStatus::kSolved);
  EXPECT_TRUE(blocked.attempts.empty());
  planner.report(blocked, PickOutcome{});
  EXPECT_TRUE(recorded.empty());
  // Not modelling the part (a negative margin) plans the pick the lip would spoil.
  po.carried_part_margin_m = -1;
  const PickPlanner unaware(planning_data().cell, {part}, po);
  EXPECT_EQ(unaware.plan(two_part_scene({lip}), only_target, options()).status, PlanStatus::kSolved);
}

// The same with a neighbour in the map (its voxels alone, nothing filled under them):
// the part's way out is checked all the way up, and only where the part goes.
TEST(PickPlanner, APartIsNotLiftedIntoMappedVoxelsAnywhereOnItsWayUp) {
  const Cell& cell = planning_data().cell;
  const ObjectModel& part = planning_data().part;
  const Eigen::Vector3d lo = part.mesh_min(), hi = part.mesh_max();
  const int axis = hi.x() - lo.x() >= hi.y() - lo.y() ? 0 : 1;
  const double lift = MotionOptions{}.lift_m;
  // A 2 cm wide sheet of points across the part's long axis, `above` its top; `out`
  // moves it that far beyond the part's end.
  auto scene = [&](double above, double out) {
    std::vector<Eigen::Vector3f> points;
    add_surface_points(*part.mesh, part_pose(), 0.003, &points);
    const double end = hi[axis] + out;
    for (double a = end - 0.02; a <= end; a += 0.002)
      for (double b = -0.04; b <= 0.04; b += 0.002) {
        Eigen::Vector3d p((lo + hi) / 2);
        p[axis] = a;
        p[1 - axis] += b;
        p.z() = hi.z() + above;
        points.push_back((part_pose() * p).cast<float>());
      }
    for (double x = -cell.bin.inner_size.x() / 2 + 0.002; x < cell.bin.inner_size.x() / 2; x += 0.003)
      for (double y = -cell.bin.inner_size.y() / 2 + 0.002; y < cell.bin.inner_size.y() / 2; y += 0.003)
        points.push_back((cell.bin.base_from_bin * Eigen::Vector3d(x, y, 0)).cast<float>());
    BinMapOptions mo;
    mo.fill_occluded = false;
    mo.resolution = 0.002;  // blocks of 6.4 cm: a copy around the lift keeps little more than the lift
    BinMap map = BinMap::build(PointCloud::unorganised(std::move(points)), Pose::Identity(), cell.bin, mo);
    CollisionWorld world(cell.bin, cell.static_geometry, map);
    return PickScene{Pose::Identity(), std::move(map), std::move(world), 0.0, {}};
  };
  const std::vector<ObjectPose> only_target{{"t_part", PoseFrame::kBase, part_pose(), 0.9}};
  const PickPlanner& planner = shared_planner();
  for (const double above : {0.03, lift - 0.015}) {
    const PickPlan p = planner.plan(scene(above, -0.005), only_target, options());
    ASSERT_EQ(p.candidates.size(), 1u);
    EXPECT_EQ(p.candidates[0].status, PlanStatus::kRetreatBlockedByPart) << "above " << above << ": " << p.candidates[0].filter_message;
    const std::string& m = p.candidates[0].filter_message;
    EXPECT_NE(m.find("bin_map_without_target after"), std::string::npos) << m;
    // Hit where the sheet is, not sooner (the part's top meets it after `above`).
    const double mm = std::atof(m.substr(m.find(" after ") + 7).c_str());
    EXPECT_GE(mm, 1000 * above - 10) << m;
    EXPECT_LE(mm, 1000 * above + 10) << m;
  }
  // Above the lift, or beside the part: its way out is free (the tool may still meet the
  // sheet, which is the grasp filter's to say).
  for (const auto& [above, out] : {std::pair{lift + 0.03, -0.005}, std::pair{0.05, 0.035}}) {
    const PickPlan p = planner.plan(scene(above, out), only_target, options());
    ASSERT_EQ(p.candidates.size(), 1u);
    EXPECT_NE(p.candidates[0].status, PlanStatus::kRetreatBlockedByPart)
        << "above " << above << ", out " << out << ": " << p.candidates[0].filter_message;
  }
}

TEST(PickPlanner, CancelledPlanHasItsOwnStatusAndNoAttempts) {
  std::atomic<bool> stop{true};
  PlanOptions o = options();
  o.cancel = &stop;
  const PickPlan p = shared_planner().plan(two_part_scene(), estimates(), o);
  EXPECT_EQ(p.status, PlanStatus::kCancelled) << p.message;
  EXPECT_TRUE(p.attempts.empty());
  // Raised while the pick is under way (here by the object chooser, after every filter):
  // no grasp is planned after it.
  std::atomic<bool> later{false};
  PickPlannerOptions po;
  po.choose_object = [&later](const std::vector<PickCandidate>& c) {
    later = true;
    return std::vector<int>{1, static_cast<int>(c.size()) - 2};
  };
  const PickPlanner planner(planning_data().cell, {planning_data().part}, po);
  o.cancel = &later;
  const PickPlan q = planner.plan(two_part_scene(), estimates(), o);
  EXPECT_EQ(q.status, PlanStatus::kCancelled) << q.message;
  EXPECT_TRUE(q.tried.empty());
  EXPECT_TRUE(q.candidates[1].filtered);
}

// A cell's log gets every pick, solved or not, with its attempts, and the cell's pick
// success rate and picks per hour follow from the log alone.
TEST(PickPlanner, PickRecorderLogsEveryPickWithItsAttempts) {
  const auto path = testing::scratch_dir() / "picks.bplog";
  std::filesystem::remove(path);
  {
    ExperienceLog log = ExperienceLog::open(path.string(), ExperienceLog::Mode::Create);
    PickPlannerOptions po;
    po.pick_recorder = [&log](const PickRecord& p, const std::vector<AttemptRecord>& a) { log.record_pick(p, a); };
    PickPlanner planner(planning_data().cell, {planning_data().part}, po);
    PlanOptions o = options();
    o.scan_id = "scan-1";
    const PickPlan solved = planner.plan(two_part_scene(), estimates(), o);
    ASSERT_EQ(solved.status, PlanStatus::kSolved) << solved.message;
    PickOutcome held;
    held.success = true;
    planner.report(solved, held);
    o.scan_id = "scan-2";
    const PickPlan empty = planner.plan(two_part_scene(), {}, o);
    planner.report(empty, PickOutcome{});
    const std::vector<PickRecord> picks = log.picks();
    ASSERT_EQ(picks.size(), 2u);
    EXPECT_EQ(picks[0].scan, "scan-1");
    EXPECT_TRUE(picks[0].success && picks[0].executed);
    EXPECT_EQ(picks[0].attempts, static_cast<int>(solved.attempts.size()));
    EXPECT_EQ(picks[0].estimates, 3);
    const Cell& cell = planner.cell();
    EXPECT_NEAR(picks[0].cycle_s, cell.cycle.scan_s + solved.timings.total_ms / 1000 + solved.motion_time_s + cell.cycle.overhead_s,
                1e-9);
    EXPECT_EQ(picks[1].status, "no_object");
    EXPECT_FALSE(picks[1].executed);
    EXPECT_EQ(log.count(), static_cast<std::int64_t>(solved.attempts.size()));
    const PickTotals t = log.pick_totals();
    EXPECT_EQ(t.with_part, 1);  // an empty bin is no pick of a part
    EXPECT_EQ(t.picked, 1);
    EXPECT_NEAR(t.picks_per_hour(), 3600.0 / (picks[0].cycle_s + picks[1].cycle_s), 1e-9);
  }
  std::filesystem::remove(path);
  std::filesystem::remove(path.string() + "-wal");
  std::filesystem::remove(path.string() + "-shm");
}

TEST(PickPlanner, ReportingSuccessForAnUnsolvedPlanIsAnError) {
  std::vector<AttemptRecord> recorded;
  PickPlannerOptions po;
  po.recorder = [&recorded](const AttemptRecord& a) { recorded.push_back(a); };
  PickPlanner planner(planning_data().cell, {planning_data().part}, po);
  const PickPlan p = planner.plan(two_part_scene(), {}, options());
  ASSERT_NE(p.status, PlanStatus::kSolved);
  PickOutcome ok;
  ok.success = true;
  EXPECT_THROW(planner.report(p, ok), InputError);
  EXPECT_TRUE(recorded.empty());
  EXPECT_NO_THROW(planner.report(p, PickOutcome{}));
}

TEST(PickPlanner, NothingToPickIsAStatus) {
  EXPECT_EQ(shared_planner().plan(two_part_scene(), {}, options()).status, PlanStatus::kNoObject);
  const PickPlan p =
      shared_planner().plan(two_part_scene(), {{"t_part", PoseFrame::kBase, on_edge(part_pose()), 1.0}}, options());
  EXPECT_EQ(p.status, PlanStatus::kNoFeasibleGrasp) << p.message;
  EXPECT_TRUE(p.attempts.empty());
}

// A pose outside the bin (a BOP pose in metres read as millimetres, a wrong frame) is
// never planned on: skipped with a warning naming it.
TEST(PickPlanner, EstimateOutsideTheBinIsSkippedWithAWarning) {
  Pose far = part_pose();
  far.translation().x() += 2.0;
  std::vector<ObjectPose> e = estimates();
  e.insert(e.begin(), {"t_part", PoseFrame::kBase, far, 1.0});
  const PickPlan p = shared_planner().plan(two_part_scene(), e, options());
  ASSERT_EQ(p.status, PlanStatus::kSolved) << p.message;
  EXPECT_NE(p.estimate_index, 0);
  for (const PickCandidate& c : p.candidates) EXPECT_NE(c.estimate_index, 0);
  ASSERT_EQ(p.warnings.size(), 1u);
  EXPECT_NE(p.warnings[0].find("estimate 0 (t_part) lies outside the bin"), std::string::npos) << p.warnings[0];
  const PickPlan alone = shared_planner().plan(two_part_scene(), {{"t_part", PoseFrame::kBase, far, 1.0}}, options());
  EXPECT_EQ(alone.status, PlanStatus::kNoObject);
  EXPECT_NE(alone.message.find("outside the bin"), std::string::npos) << alone.message;
  EXPECT_TRUE(alone.attempts.empty());
}

// As in the grasp planner test: a bar beside the wrist that only the straight approach
// of the first grasp (given a long pre-grasp) runs into.
TEST(PickPlanner, ApproachBlockedGraspFallsThroughToTheNextAndIsAFailedAttempt) {
  auto& d = planning_data();
  ObjectModel part = d.part;
  // A part 2 cm nearer the bin's centre than part_pose(), where two grasps are feasible
  // (at part_pose() the tool's sensor housing keeps the second one from the wall).
  Pose target = part_pose();
  target.translation().y() += 0.02;
  const PickScene scene = two_part_scene({}, target);
  // The first grasp the loop would try.
  const PickPlan first = shared_planner().plan(scene, estimates(target), options());
  ASSERT_EQ(first.status, PlanStatus::kSolved);
  const int g = first.tried.front().grasp_index;
  part.grasps.grasps[static_cast<size_t>(g)].pregrasp_distance = 0.08;
  std::vector<AttemptRecord> recorded;
  PickPlannerOptions po;
  po.recorder = [&recorded](const AttemptRecord& a) { recorded.push_back(a); };
  PickPlanner planner(d.cell, {part}, po);
  const PickPlan unblocked = planner.plan(scene, estimates(target), options());
  ASSERT_EQ(unblocked.status, PlanStatus::kSolved);
  ASSERT_EQ(unblocked.tried.front().grasp_index, g);

  // The bar, placed from the grasp's flange pose at the grasp.
  const Grasp& grasp = part.grasps.grasps[static_cast<size_t>(g)];
  const Pose base_from_tcp = target * grasp.object_from_tcp;  // variant 0
  const JointVector& q_grasp = unblocked.trajectory.waypoints[static_cast<size_t>(
      unblocked.trajectory.stage_begin(TrajectoryStage::kRetreat))];
  const Pose base_from_flange = d.cell.base_from_flange(q_grasp);
  (void)base_from_tcp;
  Pose flange_from_bar = Pose::Identity();
  flange_from_bar.translation() = Eigen::Vector3d(0, 0.055, -0.010);
  // The planner keeps fixture_clearance from it (grasp_planner.h): it plans round a bar
  // of 20 x 8 x 8 mm.
  const double c = fixture_clearance(options().motion.resolution_m);
  const PlacedShape bar = box_at("overhang", base_from_flange * flange_from_bar,
                                 Eigen::Vector3d(0.02 - 2 * c, 0.008 - 2 * c, 0.008 - 2 * c));

  // The bar sits just above the tool plate at the grasp, so a lift would hit it from
  // every grasp nearby: this test is about the approach, so no lift.
  PlanOptions no_lift = options();
  no_lift.motion.lift_m = 0;
  const PickPlan p = planner.plan(two_part_scene({bar}, target), estimates(target), no_lift);
  ASSERT_GE(p.tried.size(), 2u) << p.message;
  EXPECT_EQ(p.tried.front().grasp_index, g);
  EXPECT_EQ(p.tried.front().status, PlanStatus::kApproachBlocked) << p.tried.front().message;
  EXPECT_EQ(p.attempts.front().failure_reason, FailureReason::ApproachBlocked);
  EXPECT_EQ(p.attempts.front().planning_status, "approach_blocked");
  EXPECT_FALSE(p.attempts.front().success);
  ASSERT_EQ(p.status, PlanStatus::kSolved) << p.message;
  EXPECT_NE(p.grasp_index, g);

  // report(): the executed attempt gets the outcome; all attempts reach the recorder.
  const auto records = planner.report(p, PickOutcome{true, FailureReason::None, "picked"});
  ASSERT_EQ(recorded.size(), p.attempts.size());
  EXPECT_TRUE(recorded.back().success);
  EXPECT_EQ(recorded.back().failure_reason, FailureReason::None);
  EXPECT_EQ(recorded.back().grasp_id, p.grasp_id);
  for (size_t i = 0; i + 1 < recorded.size(); ++i) {
    EXPECT_FALSE(recorded[i].success);
    EXPECT_NE(recorded[i].failure_reason, FailureReason::None);
  }
  recorded.clear();
  planner.report(p, PickOutcome{false, FailureReason::JawOnPart, ""});
  ASSERT_FALSE(recorded.empty());
  EXPECT_FALSE(recorded.back().success);
  EXPECT_EQ(recorded.back().failure_reason, FailureReason::JawOnPart);
}

TEST(PickPlanner, TinyBudgetTimesOut) {
  PlanOptions o = options();
  o.budget_ms = 0;
  const PickPlan p = shared_planner().plan(two_part_scene(), estimates(), o);
  EXPECT_EQ(p.status, PlanStatus::kTimeout) << p.message;
  EXPECT_TRUE(p.trajectory.empty());
}

// A budget that is nan, negative or beyond what the clock can hold (an unset or garbled
// value from a PLC or a config) is bad input, named, never a plan: nan compares false
// with everything, so it would neither time out nor bound anything.
TEST(PickPlanner, BudgetsThatAreNoNumberOfMillisecondsAreRefusedNamingTheField) {
  const auto refused = [](const PlanOptions& o, const std::string& field) {
    try {
      shared_planner().plan(two_part_scene(), estimates(), o);
      ADD_FAILURE() << field << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const double bad : {nan, -1.0, 2 * kMaxBudgetMs, std::numeric_limits<double>::infinity()}) {
    PlanOptions o = options();
    o.budget_ms = bad;
    refused(o, "budget_ms");
    o = options();
    o.grasp_budget_ms = bad;
    refused(o, "grasp_budget_ms");
  }
  PlanOptions o = options();
  o.max_grasps = -1;
  refused(o, "max_grasps");
  o = options();
  o.max_candidates = -3;
  refused(o, "max_candidates");
}

TEST(PickPlanner, TwoThreadsPlanTheSameAsOne) {
  // A blocker on the straight line, so that OMPL runs in both threads.
  auto& d = planning_data();
  const PickPlan free = shared_planner().plan(two_part_scene(), estimates(), options());
  ASSERT_EQ(free.status, PlanStatus::kSolved);
  // Above the lift (tool and wrist), on the straight line from the scan configuration.
  const Trajectory& ft = free.trajectory;
  const JointVector pre = ft.waypoints[static_cast<size_t>(ft.stage_begin(TrajectoryStage::kApproach))];
  const TcpInfo& tcp = d.cell.tool.tcp(d.part.grasps.grasps[static_cast<size_t>(free.grasp_index)].tool);
  const double lift_top = d.cell.base_from_tcp(ft.waypoints.back(), tcp).translation().z() + 0.25;
  Pose p = Pose::Identity();
  for (double u = 0.5; u > 0.05; u -= 0.05) {
    p.translation() = d.cell.base_from_tcp(scan_joints() + u * (pre - scan_joints()), tcp).translation();
    if (p.translation().z() - 0.03 > lift_top) break;
  }
  ASSERT_GT(p.translation().z() - 0.03, lift_top);
  const PickScene scene = two_part_scene({box_at("blocker", p, Eigen::Vector3d::Constant(0.06))});
  const PickPlan single = shared_planner().plan(scene, estimates(), options());
  ASSERT_EQ(single.status, PlanStatus::kSolved) << single.message;
  EXPECT_FALSE(single.direct);
  PickPlan results[2];
  std::thread a([&] { results[0] = shared_planner().plan(scene, estimates(), options()); });
  std::thread b([&] { results[1] = shared_planner().plan(scene, estimates(), options()); });
  a.join();
  b.join();
  for (const PickPlan& r : results) {
    ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
    EXPECT_EQ(r.grasp_id, single.grasp_id);
    ASSERT_EQ(r.trajectory.waypoints.size(), single.trajectory.waypoints.size());
    for (size_t k = 0; k < r.trajectory.waypoints.size(); ++k) {
      EXPECT_EQ(r.trajectory.waypoints[k], single.trajectory.waypoints[k]) << k;
    }
  }
}

TEST(PickPlanner, PlansFromARecordedScanAtTheScanPose) {
  auto& d = planning_data();
  // A scan taken at the scan pose: the part's surface and the floor in the sensor frame.
  Scan scan;
  scan.base_from_flange = d.cell.base_from_flange(scan_joints());
  const Pose base_from_sensor = d.cell.base_from_sensor(scan_joints());
  std::vector<Eigen::Vector3f> points;
  add_surface_points(*d.part.mesh, part_pose(), 0.003, &points);
  const Eigen::Vector3d half = d.cell.bin.inner_size / 2;
  for (double x = -half.x() + 0.002; x < half.x(); x += 0.003) {
    for (double y = -half.y() + 0.002; y < half.y(); y += 0.003) {
      points.push_back((d.cell.bin.base_from_bin * Eigen::Vector3d(x, y, 0)).cast<float>());
    }
  }
  for (auto& pt : points) pt = (base_from_sensor.inverse() * pt.cast<double>()).cast<float>();
  scan.cloud = PointCloud::unorganised(std::move(points));
  scan.estimates = {{"t_part", PoseFrame::kSensor, base_from_sensor.inverse() * part_pose(), 0.8}};
  PlanOptions o = options();
  o.start = JointVector();  // from the scan
  const PickPlan p = shared_planner().plan(scan, scan.estimates, o);
  ASSERT_EQ(p.status, PlanStatus::kSolved) << p.message;
  EXPECT_GT(p.timings.map_ms, 0);
  EXPECT_TRUE(p.base_from_object.isApprox(part_pose(), 1e-6));
  EXPECT_LT((p.trajectory.waypoints.front() - scan_joints()).cwiseAbs().maxCoeff(), 1e-12);
}

}  // namespace
}  // namespace binpick

namespace binpick {
namespace {

// The drift watch rides on plan(scan): the shipped scans were taken with the sensor where
// platform 1's file puts it, so a file that is off by 2 mm / 0.3 deg is flagged.
TEST(PickPlannerDriftWatch, EveryNthScanIsWatchedAndAMoveIsAWarning) {
  std::vector<Scan> scans;
  for (int k = 0; k < 4; ++k) {
    char dir[64];
    std::snprintf(dir, sizeof dir, "benchmarks/data/platform1/binpick/%04d", k);
    scans.push_back(load_scan(testing::source(dir)));
  }
  PickPlannerOptions po;
  po.drift_watch_every = 2;
  po.drift_watch.window = 2;
  PlanOptions o;
  o.max_candidates = 1;
  o.budget_ms = 2000;
  for (bool off : {false, true}) {
    SCOPED_TRACE(off);
    Cell cell = planning_data().cell;
    if (off) {
      Pose move = Pose::Identity();
      move.linear() = Eigen::AngleAxisd(0.3 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
      move.translation() = Eigen::Vector3d(0, 0.002, 0);
      cell.sensor.calibration.sensor_pose = cell.sensor.calibration.sensor_pose * move;
    }
    const PickPlanner planner(cell, {planning_data().part}, po);
    std::vector<PickPlan> plans;
    for (const Scan& s : scans) plans.push_back(planner.plan(s, s.estimates, o));
    // Scans 2 and 4 are watched; the window of two is full at the 4th.
    EXPECT_FALSE(plans[0].drift.checked);
    EXPECT_FALSE(plans[1].drift.checked);
    EXPECT_FALSE(plans[2].drift.checked);
    ASSERT_TRUE(plans[3].drift.checked);
    EXPECT_EQ(plans[3].drift.scans_seen, 2);
    EXPECT_EQ(plans[3].drift.moved, off) << plans[3].drift.sentence << " skipped " << plans[3].drift.scans_skipped;
    const bool warned = std::any_of(plans[3].warnings.begin(), plans[3].warnings.end(),
                                    [](const std::string& w) { return w.find("drift watch") != std::string::npos; });
    EXPECT_EQ(warned, off);
  }
  PickPlannerOptions bad;
  bad.drift_watch_every = -1;
  EXPECT_THROW(PickPlanner(planning_data().cell, {planning_data().part}, bad), InputError);
}

}  // namespace
}  // namespace binpick
