// The cell's roadmap (src/planning/transfer_roadmap.h): built once in the static world,
// searched in each pick's world with every motion it takes checked there.
#include "planning/transfer_roadmap.h"

#include <gtest/gtest.h>

#include <chrono>
#include <memory>

#include "binpick/planning/trajectory.h"
#include "planning/leg_planning.h"
#include "planning/motion_checker.h"
#include "planning/planning_scenes.h"
#include "planning/sweep_bounds.h"

namespace binpick {
namespace {

using planning_internal::Budget;
using planning_internal::MotionChecker;
using testing::box_at;
using testing::planning_data;
using testing::scan_joints;

// A small roadmap keeps the tests fast; the shipped size is PickPlannerOptions::roadmap_nodes.
TransferRoadmapOptions small(std::uint64_t seed = 1) {
  TransferRoadmapOptions o;
  o.ik_nodes = 150;
  o.uniform_nodes = 150;
  o.seed = seed;
  return o;
}

struct World {
  BinMap map;
  CollisionWorld world;
  RobotScratch scratch;
  MotionChecker checker;
  explicit World(const std::vector<PlacedShape>& extra = {})
      : map(planning_data().cell.bin),
        world(planning_data().cell.bin, with(extra), map),
        scratch(*planning_data().robot, world),
        checker(scratch, *planning_data().cell.robot, radius(), 0.005) {}
  static std::vector<PlacedShape> with(const std::vector<PlacedShape>& extra) {
    std::vector<PlacedShape> s = planning_data().cell.static_geometry;
    s.insert(s.end(), extra.begin(), extra.end());
    return s;
  }
  static const std::vector<double>& radius() {
    static const planning_internal::SweepBounds b = planning_internal::compute_sweep_bounds(*planning_data().robot);
    return b.joint_radius;
  }
  Budget budget(double ms = 5000) const {
    return Budget(planning_internal::Clock::now() + std::chrono::milliseconds(static_cast<int>(ms)), checker, 0);
  }
  bool all_free(const std::vector<JointVector>& path) {
    if (path.empty() || !checker.valid(path.front())) return false;
    for (size_t i = 0; i + 1 < path.size(); ++i) {
      if (!checker.motion(path[i], path[i + 1])) return false;
    }
    return true;
  }
};

TransferRoadmap build(const TransferRoadmapOptions& o = small()) {
  World w;
  return TransferRoadmap(w.checker, planning_data().cell, World::radius(), {scan_joints()}, o);
}

// A goal away from the scan pose: the robot turned aside (joint 1 by 0.9 rad), free.
JointVector far_goal() {
  JointVector q = scan_joints();
  q[0] += 0.9;
  return q;
}

// A 15 cm box around the flange halfway along `q` (a configuration), and the box that
// blocks the straight turn from the scan pose to far_goal().
PlacedShape box_around(const std::string& name, const JointVector& q) {
  Pose at = Pose::Identity();
  at.translation() = planning_data().cell.base_from_flange(q).translation();
  return box_at(name, at, Eigen::Vector3d::Constant(0.15));
}
PlacedShape on_the_turn() { return box_around("on the turn", 0.5 * (scan_joints() + far_goal())); }

TEST(TransferRoadmap, TheSameCellAndSeedGiveTheSameRoadmapAndTheSameWay) {
  const TransferRoadmap a = build(), b = build(), other = build(small(2));
  EXPECT_GT(a.nodes(), 200u) << "most samples are free in the static world";
  EXPECT_GT(a.edges(), a.nodes()) << "each node joins several neighbours";
  EXPECT_EQ(a.nodes(), b.nodes());
  EXPECT_EQ(a.edges(), b.edges());
  const JointVector goal = far_goal();
  World w1({on_the_turn()}), w2({on_the_turn()}), w3({on_the_turn()});
  ASSERT_TRUE(w1.checker.valid(scan_joints()));
  ASSERT_TRUE(w1.checker.valid(goal));
  ASSERT_FALSE(w1.checker.motion(scan_joints(), goal)) << "the box must block the straight turn";
  const TransferRoadmap::Query qa = a.query(w1.checker, scan_joints(), {goal}, w1.budget());
  const TransferRoadmap::Query qb = b.query(w2.checker, scan_joints(), {goal}, w2.budget());
  ASSERT_GE(qa.path.size(), 3u);
  EXPECT_EQ(qa.path, qb.path);
  EXPECT_EQ(qa.motions_checked, qb.motions_checked);
  const TransferRoadmap::Query qo = other.query(w3.checker, scan_joints(), {goal}, w3.budget());
  EXPECT_NE(qo.path, qa.path) << "another seed, another roadmap";
}

// The roadmap was built without the boxes; a query in a world with a box on its first
// way finds one around it, every motion free in that world, never the first way.
TEST(TransferRoadmap, AWayIsCheckedInThePicksWorldNotTakenFromTheBuild) {
  const TransferRoadmap roadmap = build();
  const JointVector goal = far_goal();
  World one({on_the_turn()});
  const TransferRoadmap::Query first = roadmap.query(one.checker, scan_joints(), {goal}, one.budget());
  ASSERT_GE(first.path.size(), 3u) << "the way runs through the roadmap";
  EXPECT_EQ(first.path.front(), scan_joints());
  EXPECT_EQ(first.path.back(), goal);
  EXPECT_EQ(first.goal, 0);
  EXPECT_TRUE(one.all_free(first.path));
  for (size_t i = 0; i + 1 < first.path.size(); ++i) EXPECT_NE(first.path[i], first.path[i + 1]) << i;
  // Another box around the flange at one of the way's nodes, the one nearest its middle
  // that leaves the start and the goal free.
  std::unique_ptr<World> two;
  for (size_t k = 0; k + 2 < first.path.size() && !two; ++k) {
    const size_t mid = first.path.size() / 2, at = k % 2 == 0 ? mid + k / 2 : mid - (k + 1) / 2;
    if (at == 0 || at + 1 >= first.path.size()) continue;
    auto w = std::make_unique<World>(std::vector<PlacedShape>{on_the_turn(), box_around("cart", first.path[at])});
    if (w->checker.valid(scan_joints()) && w->checker.valid(goal)) two = std::move(w);
  }
  ASSERT_NE(two, nullptr) << "no node of the way lies clear of the start and the goal";
  ASSERT_FALSE(two->all_free(first.path)) << "the box must block the first way";
  const TransferRoadmap::Query around = roadmap.query(two->checker, scan_joints(), {goal}, two->budget());
  EXPECT_GT(around.searches, 1) << "a blocked motion makes the search go again";
  ASSERT_FALSE(around.path.empty()) << "the roadmap has other ways";
  EXPECT_NE(around.path, first.path);
  EXPECT_EQ(around.path.front(), scan_joints());
  EXPECT_EQ(around.path.back(), goal);
  EXPECT_TRUE(two->all_free(around.path));
}

TEST(TransferRoadmap, ASpentBudgetTakesNoWay) {
  const TransferRoadmap roadmap = build();
  World w;
  const TransferRoadmap::Query q = roadmap.query(w.checker, scan_joints(), {far_goal()}, w.budget(-1));
  EXPECT_TRUE(q.path.empty());
  EXPECT_EQ(q.motions_checked, 0);
  EXPECT_EQ(q.goal, -1);
}

// A goal boxed in: every motion into it is blocked. The query assumes valid goals; with
// none reachable it stops when the search has no way left, the nodes drawn about the goal
// (enhancement) blocked too. Every way the search finds ends in one of the goal's own
// motions, and those are checked first: without enhancement, what the query checks is
// the goal's motions alone, none of the roadmap's (which were free at the build).
TEST(TransferRoadmap, AGoalNoNodeReachesGivesNoneAndCostsOnlyItsOwnMotions) {
  const JointVector goal = far_goal();
  Pose at = Pose::Identity();
  at.translation() = planning_data().cell.base_from_flange(goal).translation();
  const std::vector<PlacedShape> shell{box_at("shell", at, Eigen::Vector3d::Constant(0.3))};
  for (const bool enhanced : {false, true}) {
    TransferRoadmapOptions o = small();
    if (!enhanced) o.enhance_rounds = 0;
    const TransferRoadmap roadmap = build(o);
    World boxed(shell);
    ASSERT_TRUE(boxed.checker.valid(scan_joints()));
    ASSERT_FALSE(boxed.checker.valid(goal));
    const TransferRoadmap::Query q = roadmap.query(boxed.checker, scan_joints(), {goal}, boxed.budget());
    EXPECT_TRUE(q.path.empty()) << enhanced;
    EXPECT_GE(q.searches, 1);
    if (!enhanced) {
      EXPECT_LE(q.motions_checked, o.attach) << "a roadmap motion was checked before the goal's own";
      EXPECT_GE(q.motions_checked, o.attach / 2) << "the goal's motions were not tried";
    }
  }
}

// Enhancing runs within half of what was left when the roadmap's own ways ran out: a
// goal no drawn node reaches leaves the planner after the query part of a check budget
// that enhancing alone would spend.
TEST(TransferRoadmap, EnhancingLeavesThePlannerHalfOfWhatWasLeft) {
  const JointVector goal = far_goal();
  Pose at = Pose::Identity();
  at.translation() = planning_data().cell.base_from_flange(goal).translation();
  const std::vector<PlacedShape> shell{box_at("shell", at, Eigen::Vector3d::Constant(0.3))};
  TransferRoadmapOptions o = small();
  o.enhance_nodes = 200;  // more than the budget can check
  const TransferRoadmap roadmap = build(o);
  World boxed(shell);
  const std::size_t checks = 500;  // the query would spend about 1000 (most of it enhancing)
  const Budget budget(planning_internal::Clock::now() + std::chrono::seconds(30), boxed.checker, boxed.checker.states() + checks);
  const TransferRoadmap::Query q = roadmap.query(boxed.checker, scan_joints(), {goal}, budget);
  EXPECT_TRUE(q.path.empty());
  EXPECT_FALSE(budget.spent()) << q.motions_checked << " motions checked";
  EXPECT_GT(q.motions_checked, o.attach) << "the drawn nodes were tried";
}

// An end the roadmap cannot be joined from (every motion that joins it blocked: here it
// joins one node only, and a box is on that motion) is reached through nodes drawn about
// it (Lazy PRM's node enhancement); without enhancement there is no way. Either end: the
// goal, and the start.
TEST(TransferRoadmap, AnEndCutOffFromTheRoadmapIsJoinedByNodesDrawnAboutIt) {
  for (const bool at_goal : {true, false}) {
    TransferRoadmapOptions o = small();
    o.attach = 1;
    o.ik_nodes = o.uniform_nodes = 15;  // sparse: long motions, room for a post on one
    const TransferRoadmap roadmap = build(o);
    TransferRoadmapOptions none = o;
    none.enhance_rounds = 0;
    const TransferRoadmap plain = build(none);  // the same nodes and motions
    // The end: halfway between two nodes of a way round the box on the turn (no node
    // itself), found with the same nodes joined more widely; its one join: the node next
    // to it on its way in the free world.
    TransferRoadmapOptions wide = none;
    wide.attach = small().attach;
    World turn({on_the_turn()}), free;
    const TransferRoadmap::Query round = build(wide).query(turn.checker, scan_joints(), {far_goal()}, turn.budget());
    ASSERT_GE(round.path.size(), 3u) << "the way round the box has a node besides the scan pose";
    // Of the ends halfway between two of its nodes, the one whose join moves the flange
    // furthest, and a post on that motion that leaves both ends and the node free.
    const Cell& cell = planning_data().cell;
    const auto flange = [&](const JointVector& q) -> Eigen::Vector3d { return cell.base_from_flange(q).translation(); };
    JointVector end, node, from, to;
    double moved = 0;
    for (size_t i = 0; i + 2 < round.path.size(); ++i) {
      const JointVector e = 0.5 * (round.path[i] + round.path[i + 1]);
      const JointVector f = at_goal ? scan_joints() : e, t = at_goal ? e : scan_joints();
      if (!free.checker.valid(e)) continue;
      const TransferRoadmap::Query clear = roadmap.query(free.checker, f, {t}, free.budget());
      if (clear.path.size() < 3) continue;
      const JointVector& n = at_goal ? clear.path[clear.path.size() - 2] : clear.path[1];
      if ((flange(e) - flange(n)).norm() <= moved) continue;
      moved = (flange(e) - flange(n)).norm();
      end = e;
      node = n;
      from = f;
      to = t;
    }
    ASSERT_GT(moved, 0.1) << "no end joins a node other than the scan pose by a motion of the flange";
    std::vector<PlacedShape> post;
    for (const double size : {0.2, 0.35, 0.5}) {
      Pose box = Pose::Identity();
      box.translation() = cell.base_from_flange(0.5 * (end + node)).translation();
      const std::vector<PlacedShape> p{box_at("post", box, Eigen::Vector3d::Constant(size * moved))};
      World w(p);
      if (w.checker.valid(from) && w.checker.valid(to) && w.checker.valid(node) && !w.checker.motion(end, node)) {
        post = p;
        break;
      }
    }
    ASSERT_FALSE(post.empty()) << "no box blocks the end's join and leaves both ends free";
    World w1(post), w2(post), w3(post);
    EXPECT_TRUE(plain.query(w1.checker, from, {to}, w1.budget()).path.empty())
        << (at_goal ? "goal" : "start") << ": the one join is blocked, and nothing else joins it";
    const TransferRoadmap::Query q = roadmap.query(w2.checker, from, {to}, w2.budget());
    ASSERT_FALSE(q.path.empty()) << (at_goal ? "goal" : "start");
    EXPECT_EQ(q.path.front(), from);
    EXPECT_EQ(q.path.back(), to);
    EXPECT_TRUE(w2.all_free(q.path));
    // Seeded: the same query, the same way.
    EXPECT_EQ(roadmap.query(w3.checker, from, {to}, w3.budget()).path, q.path);
  }
}

// A start that is one of the roadmap's anchors (the scan pose) joins the roadmap by the
// motions to its nearest nodes that the build kept free of the fixtures; a start a hair
// off it is no node and joins its nearest nodes unchecked. With a mast by the scan pose
// that blocks many of those motions, the anchor's query checks fewer motions, and both
// find a way free in the pick's world.
TEST(TransferRoadmap, AnAnchorJoinsTheRoadmapByTheMotionsTheBuildKept) {
  JointVector aside = scan_joints();
  aside[0] += 0.3;
  const std::vector<PlacedShape> mast{box_around("mast", aside)};
  World w(mast);
  ASSERT_TRUE(w.checker.valid(scan_joints()));
  ASSERT_TRUE(w.checker.valid(far_goal()));
  const TransferRoadmap roadmap(w.checker, planning_data().cell, World::radius(), {scan_joints()}, small());
  JointVector off = scan_joints();
  off[5] += 1e-6;
  ASSERT_TRUE(w.checker.valid(off));
  World anchored_world(mast), off_world(mast);
  const TransferRoadmap::Query anchored = roadmap.query(anchored_world.checker, scan_joints(), {far_goal()}, anchored_world.budget());
  const TransferRoadmap::Query loose = roadmap.query(off_world.checker, off, {far_goal()}, off_world.budget());
  ASSERT_FALSE(anchored.path.empty());
  ASSERT_FALSE(loose.path.empty());
  EXPECT_TRUE(w.all_free(anchored.path));
  EXPECT_TRUE(w.all_free(loose.path));
  EXPECT_LT(anchored.motions_checked, loose.motions_checked)
      << "anchored: " << anchored.searches << " searches; a hair off: " << loose.searches;
}

// A leg whose straight line is blocked and that a given (kept) way can do: with the
// motion time given, the roadmap is asked too and the faster of the two ways is taken,
// the given one on a tie; a way made for the leg is taken as it is. (The roadmap's way taken over a slower known one:
// ClutteredCell.TheWayKeptForThePartIsFreeHoweverItIsHeld.)
TEST(TransferRoadmap, ALegTakesTheFasterOfAKnownWayAndTheRoadmapsWay) {
  const TransferRoadmap roadmap = build();
  World w({on_the_turn()});
  const JointVector start = scan_joints(), goal = far_goal();
  ASSERT_FALSE(w.checker.motion(start, goal)) << "the box blocks the straight turn";
  const Cell& cell = planning_data().cell;
  const planning_internal::LegTime seconds = [&](const std::vector<JointVector>& path) {
    return timed_path(path, TrajectoryStage::kTransfer, cell.max_velocity, cell.max_acceleration).duration();
  };
  const auto leg = [&](const std::vector<JointVector>& known, const planning_internal::LegTime& time) {
    return planning_internal::plan_leg(w.checker, start, {goal}, {&known}, "BiTRRT", 1, false, true, w.budget(), nullptr,
                                       &roadmap, time);
  };
  const planning_internal::LegResult through = leg({}, seconds);
  ASSERT_TRUE(through.roadmap) << "no known way: the roadmap's";
  // A detour up over the box by the shoulder and the elbow, free and faster than the
  // roadmap's way.
  JointVector over = 0.5 * (start + goal);
  over[1] -= 0.75;
  over[2] -= 1.0;
  const std::vector<JointVector> fast{start, over, goal};
  ASSERT_TRUE(w.all_free(fast));
  ASSERT_LT(seconds(fast), seconds(through.path));
  const planning_internal::LegResult faster = leg(fast, seconds);
  EXPECT_TRUE(faster.via) << "the known way is the faster";
  EXPECT_FALSE(faster.roadmap);
  EXPECT_EQ(faster.path, fast);

  const planning_internal::LegResult tie = leg(through.path, seconds);
  EXPECT_TRUE(tie.via) << "as fast as the roadmap's: the known way";
  EXPECT_FALSE(tie.roadmap);
  EXPECT_EQ(tie.path, through.path);

  // A way made for this leg (more_ways) is taken without asking the roadmap: the same
  // motions are checked as with no roadmap at all.
  const auto made = [&](const TransferRoadmap* map) {
    const size_t before = w.checker.motions();
    const planning_internal::LegResult r = planning_internal::plan_leg(
        w.checker, start, {goal}, {}, "BiTRRT", 1, false, true, w.budget(), [&] { return std::vector<std::vector<JointVector>>{fast}; },
        map, seconds);
    EXPECT_TRUE(r.via);
    EXPECT_FALSE(r.roadmap);
    EXPECT_EQ(r.path, fast);
    return w.checker.motions() - before;
  };
  EXPECT_EQ(made(&roadmap), made(nullptr));
}

}  // namespace
}  // namespace binpick
