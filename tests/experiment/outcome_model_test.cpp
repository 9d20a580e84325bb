// The outcome model o(g, x) on hand-built true scenes.
#include "binpick/experiment/outcome_model.h"

#include <gtest/gtest.h>

#include "grasping/scene_util.h"

namespace binpick {
namespace {

using testing::flat_in_bin;
using testing::source;

class OutcomeModelTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    cell1_ = new Cell(load_cell(source("robots/platform1.cell.yaml")));
    cell2_ = new Cell(load_cell(source("robots/platform2.cell.yaml")));
    tpart_ = new ObjectModel(load_object_model(source("objects/t_part/object.yaml")));
    sheet_ = new ObjectModel(load_object_model(source("objects/bent_sheet/object.yaml")));
    robot1_ = new RobotBodies(*cell1_, {200, 1});
  }
  static void TearDownTestSuite() {
    delete robot1_;
    delete sheet_;
    delete tpart_;
    delete cell2_;
    delete cell1_;
  }
  static const Grasp& grasp(const ObjectModel& m, const std::string& id) {
    const Grasp* g = m.grasps.find(id);
    EXPECT_NE(g, nullptr) << id;
    return *g;
  }
  // The first grasp of `m` that approaches straight down at `pose` with `tool`.
  static const Grasp& straight_down(const ObjectModel& m, const Pose& pose, const std::string& tool) {
    for (const Grasp& g : m.grasps.grasps) {
      const Eigen::Vector3d a = (pose * g.object_from_tcp).linear() * g.approach_in_tcp;
      if (g.tool == tool && a.z() < -0.9999 && g.priority == 1) return g;
    }
    ADD_FAILURE() << "no straight-down grasp";
    return m.grasps.grasps[0];
  }

  // scan pose -> pre-grasp -> grasp -> pre-grasp for `g` at `base_from_object` on platform 1.
  static Trajectory pick_trajectory(const Grasp& g, const Pose& base_from_object) {
    const TcpInfo& tcp = cell1_->tool.tcp(g.tool);
    const Pose at = base_from_object * g.object_from_tcp;
    Pose pre = at;
    pre.translation().z() += g.pregrasp_distance;
    std::vector<JointVector> qs_grasp, qs_pre;
    cell1_->ik->solve(cell1_->flange_target(at, tcp), &qs_grasp);
    cell1_->ik->solve(cell1_->flange_target(pre, tcp), &qs_pre);
    Trajectory t;
    if (qs_grasp.empty() || qs_pre.empty()) return t;
    const JointVector& ref = cell1_->scan_poses[0].joints;
    JointVector q_pre = qs_pre[0];
    for (const auto& q : qs_pre) {
      if ((q - ref).norm() < (q_pre - ref).norm()) q_pre = q;
    }
    JointVector q_grasp = qs_grasp[0];
    for (const auto& q : qs_grasp) {
      if ((q - q_pre).norm() < (q_grasp - q_pre).norm()) q_grasp = q;
    }
    append_waypoint(&t, ref, TrajectoryStage::kTransfer);
    append_waypoint(&t, q_pre, TrajectoryStage::kTransfer);
    append_waypoint(&t, q_grasp, TrajectoryStage::kApproach);
    append_waypoint(&t, q_pre, TrajectoryStage::kRetreat);
    return t;
  }

  static Cell* cell1_;
  static Cell* cell2_;
  static ObjectModel* tpart_;
  static ObjectModel* sheet_;
  static RobotBodies* robot1_;
};
Cell* OutcomeModelTest::cell1_ = nullptr;
Cell* OutcomeModelTest::cell2_ = nullptr;
ObjectModel* OutcomeModelTest::tpart_ = nullptr;
ObjectModel* OutcomeModelTest::sheet_ = nullptr;
RobotBodies* OutcomeModelTest::robot1_ = nullptr;

TEST_F(OutcomeModelTest, CleanParallelGraspHoldsAndShiftedJawsFail) {
  const OutcomeModel model(*cell1_, *robot1_, *tpart_);
  const SimPart part{0, tpart_, flat_in_bin(*cell1_, *tpart_, 0, 0, 0.3)};
  const Grasp& g = straight_down(*tpart_, part.base_from_object, "wide");
  const TcpInfo& tcp = cell1_->tool.tcp("wide");
  const Pose at = part.base_from_object * g.object_from_tcp;
  EXPECT_TRUE(model.check_grasp_geometry(at, tcp, part).success) << g.id;
  // 6 mm along the closing axis: a jaw comes down on the part.
  Pose shifted = at;
  shifted.translation() += at.linear().col(0) * 0.006;
  EXPECT_EQ(model.check_grasp_geometry(shifted, tcp, part).reason, FailureReason::JawOnPart);
  // 10 cm away: nothing between the jaws.
  Pose away = at;
  away.translation() += Eigen::Vector3d(0.1, 0.1, 0);
  EXPECT_EQ(model.check_grasp_geometry(away, tcp, part).reason, FailureReason::ObjectMissed);
}

// The narrow jaws closed on the bar's 20 mm width: wider than their opening, so a jaw
// lands on it; across the 12 mm thickness edge-on they hold.
TEST_F(OutcomeModelTest, JawsMustFitTheMaterial) {
  const OutcomeModel model(*cell1_, *robot1_, *tpart_);
  const SimPart part{0, tpart_, flat_in_bin(*cell1_, *tpart_, 0, 0, 0)};
  const TcpInfo& narrow = cell1_->tool.tcp("narrow");
  for (const Grasp& g : tpart_->grasps.grasps) {
    if (g.tool != "wide") continue;
    const Eigen::Vector3d closing = g.object_from_tcp.linear().col(0);
    if (std::abs(closing.y()) < 0.999) continue;  // across the bar's width only
    const Pose at = part.base_from_object * g.object_from_tcp;
    EXPECT_EQ(model.check_grasp_geometry(at, narrow, part).reason, FailureReason::JawOnPart) << g.id;
    return;
  }
  FAIL() << "no wide grasp across the bar";
}

TEST_F(OutcomeModelTest, SuctionSealsOnAFlatPatchOnly) {
  const RobotBodies robot2(*cell2_, {200, 1});
  const OutcomeModel model(*cell2_, robot2, *sheet_);
  const SimPart part{0, sheet_, flat_in_bin(*cell2_, *sheet_, 0, 0, 0.5)};
  const TcpInfo& cup = cell2_->tool.tcp("suction");
  int sealed = 0, unsealed = 0;
  for (const Grasp& g : sheet_->grasps.grasps) {
    const Pose at = part.base_from_object * g.object_from_tcp;
    const OutcomeDecision d = model.check_grasp_geometry(at, cup, part);
    // The grid's clearance to the nearest edge decides: the cup's 16 mm radius must fit.
    const Eigen::Vector3d p = g.object_from_tcp.translation();
    if (d.success) ++sealed;
    else ++unsealed;
    if (!d.success) {
      EXPECT_EQ(d.reason, FailureReason::NoSeal) << g.id;
    }
    if (g.priority == 3 && std::abs(p.y()) > 0.016) {
      EXPECT_FALSE(d.success) << g.id << " overhangs the side edge";
    }
  }
  EXPECT_GT(sealed, 20);
  EXPECT_GT(unsealed, 20);
}

// The hidden truth never depends on a priority set: a model built from the baseline and
// one built from any re-ranked set of the same grasps give every grasp the same hold.
// (An experiment whose updated arm was judged by a model of its own priorities would
// fail this for the grasps that changed level.)
TEST_F(OutcomeModelTest, HiddenTruthIsTheSameUnderEveryPrioritySet) {
  const OutcomeModel baseline(*cell1_, *robot1_, *tpart_, OutcomeOptions{});
  ObjectModel updated = *tpart_;
  updated.grasps.priority_set = "updated-1";
  updated.grasps.priority_levels = static_cast<int>(updated.grasps.grasps.size());
  for (size_t i = 0; i < updated.grasps.grasps.size(); ++i) {
    updated.grasps.grasps[i].priority = static_cast<int>(updated.grasps.grasps.size() - i);
  }
  ObjectModel levels = *tpart_;
  for (Grasp& g : levels.grasps.grasps) g.priority = 4 - g.priority;  // 1 <-> 3
  const OutcomeModel ranked(*cell1_, *robot1_, updated, OutcomeOptions{});
  const OutcomeModel flipped(*cell1_, *robot1_, levels, OutcomeOptions{});
  OutcomeOptions other;
  other.seed = 2;
  const OutcomeModel reseeded(*cell1_, *robot1_, *tpart_, other);
  int differs = 0;
  for (const Grasp& g : tpart_->grasps.grasps) {
    const double p = baseline.slip_probability(g);
    EXPECT_GE(p, 0);
    EXPECT_LE(p, 1);
    EXPECT_EQ(p, ranked.slip_probability(*updated.grasps.find(g.id))) << g.id;
    EXPECT_EQ(p, flipped.slip_probability(*levels.grasps.find(g.id))) << g.id;
    differs += p != reseeded.slip_probability(g) ? 1 : 0;
  }
  EXPECT_GT(differs, 100);  // the seeded factor per grasp
}

// A whole pick on an isolated part succeeds at the rate its slip probability leaves.
TEST_F(OutcomeModelTest, IsolatedPartSucceedsButForSlip) {
  PileSimulator pile(*cell1_, {tpart_}, PileOptions{}, 1);
  const int id = pile.add_part(*tpart_, flat_in_bin(*cell1_, *tpart_, 0, 0, 0.3));
  pile.settle(1.0);
  const SimPart* part = pile.find_part(id);
  ASSERT_NE(part, nullptr);
  const Grasp& g = straight_down(*tpart_, part->base_from_object, "wide");
  const Trajectory t = pick_trajectory(g, part->base_from_object);
  ASSERT_FALSE(t.empty());
  const OutcomeModel model(*cell1_, *robot1_, *tpart_);
  std::mt19937_64 rng(5);
  int ok = 0;
  const int trials = 400;
  for (int i = 0; i < trials; ++i) {
    const OutcomeDecision d = model.decide(t, g, pile, id, rng);
    if (d.success) ++ok;
    else EXPECT_EQ(d.reason, FailureReason::ObjectSlipped) << d.detail;
  }
  const double expected = 1 - model.slip_probability(g);
  EXPECT_NEAR(ok / double(trials), expected, 4 * std::sqrt(expected * (1 - expected) / trials) + 0.01);
}

// A part whose bar lies on the target's stem end drags the target back at the model's
// drag probability; the grasp on the target's bar stays clear of it.
TEST_F(OutcomeModelTest, NeighbourOnTopInterferes) {
  PileSimulator pile(*cell1_, {tpart_}, PileOptions{}, 1);
  const int id = pile.add_part(*tpart_, flat_in_bin(*cell1_, *tpart_, 0, 0, 0));
  Pose above = flat_in_bin(*cell1_, *tpart_, 0, -0.07, 0);
  above.translation().z() += 0.0125;
  pile.add_part(*tpart_, above);
  pile.settle(1.5);
  ASSERT_FALSE(pile.parts_resting_on(id).empty());
  const SimPart* part = pile.find_part(id);
  const Grasp& g = straight_down(*tpart_, part->base_from_object, "wide");
  const Trajectory t = pick_trajectory(g, part->base_from_object);
  ASSERT_FALSE(t.empty());
  const OutcomeModel model(*cell1_, *robot1_, *tpart_);
  std::mt19937_64 rng(9);
  int interference = 0;
  const int trials = 400;
  for (int i = 0; i < trials; ++i) {
    const OutcomeDecision d = model.decide(t, g, pile, id, rng);
    if (!d.success) {
      EXPECT_TRUE(d.reason == FailureReason::Interference || d.reason == FailureReason::ObjectSlipped) << d.detail;
    }
    interference += d.reason == FailureReason::Interference ? 1 : 0;
  }
  const double p = OutcomeOptions{}.drag_probability * pile.parts_resting_on(id).size();
  EXPECT_NEAR(interference / double(trials), std::min(1.0, p), 0.08);
}

// A part hovering over one end of the target (touching nothing, so not resting on it):
// the robot's way is free, but the part in the gripper hits it on the retreat.
TEST_F(OutcomeModelTest, CarriedPartHitsAPartOverItOnTheRetreat) {
  PileSimulator pile(*cell1_, {tpart_}, PileOptions{}, 1);
  const int id = pile.add_part(*tpart_, flat_in_bin(*cell1_, *tpart_, 0, 0, 0));
  Pose over = flat_in_bin(*cell1_, *tpart_, 0, -0.075, 0);
  over.translation().z() += 0.04;
  const int hovering = pile.add_part(*tpart_, over);  // not settled: it stays where put
  ASSERT_TRUE(pile.parts_resting_on(id).empty());
  const SimPart* part = pile.find_part(id);
  const Grasp& g = straight_down(*tpart_, part->base_from_object, "wide");
  const Trajectory t = pick_trajectory(g, part->base_from_object);
  ASSERT_FALSE(t.empty());
  std::mt19937_64 rng(9);
  const OutcomeModel model(*cell1_, *robot1_, *tpart_);
  const OutcomeDecision d = model.decide(t, g, pile, id, rng);
  EXPECT_EQ(d.reason, FailureReason::CollisionDuringExecution) << d.detail;
  EXPECT_NE(d.detail.find("carried part hits part " + std::to_string(hovering)), std::string::npos) << d.detail;
  // Not modelling the carried part, the same pick is not failed by it.
  OutcomeOptions blind;
  blind.carried_part_margin_m = -1;
  const OutcomeModel unaware(*cell1_, *robot1_, *tpart_, blind);
  std::mt19937_64 rng2(9);
  EXPECT_EQ(unaware.decide(t, g, pile, id, rng2).detail.find("carried part"), std::string::npos);
}

// Oracle: the coarse-to-fine motion check finds exactly what checking every sample does
// (the first colliding sample and its part), on random motions into a filled pile.
TEST_F(OutcomeModelTest, MotionCheckMatchesTheDenseCheck) {
  PileSimulator pile(*cell1_, {tpart_}, PileOptions{}, 3);
  pile.fill();
  ASSERT_FALSE(pile.parts().empty());
  const int target = pile.parts().front().id;
  const OutcomeOptions options;
  const OutcomeModel model(*cell1_, *robot1_, *tpart_, options);
  const Grasp& g = tpart_->grasps.grasps.front();
  const TcpInfo& tcp = cell1_->tool.tcp(g.tool);
  const BinGeometry& bin = cell1_->bin;
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0, 1);
  int hits = 0, clear = 0;
  std::vector<Pose> poses;
  std::vector<PlacedShape> shapes;
  for (int trial = 0; trial < 60; ++trial) {
    Pose at = bin.base_from_bin;
    at.translation() = bin.base_from_bin * Eigen::Vector3d((u(rng) - 0.5) * bin.inner_size.x(), (u(rng) - 0.5) * bin.inner_size.y(),
                                                           0.005 + 0.04 * u(rng));
    at.linear() = (Eigen::AngleAxisd(2 * M_PI * u(rng), Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX())).toRotationMatrix();
    Pose pre = at;
    pre.translation().z() += 0.12;
    std::vector<JointVector> q_at, q_pre;
    if (cell1_->ik->solve(cell1_->flange_target(at, tcp), &q_at) == 0) continue;
    if (cell1_->ik->solve(cell1_->flange_target(pre, tcp), &q_pre) == 0) continue;
    Trajectory t;
    append_waypoint(&t, cell1_->scan_poses[0].joints, TrajectoryStage::kTransfer);
    append_waypoint(&t, q_pre[0], TrajectoryStage::kTransfer);
    append_waypoint(&t, q_at[0], TrajectoryStage::kTransfer);
    // The dense reference: every sample, every part (the target included: transfer only).
    std::string expected;
    for (size_t s = 0; s < t.segments() && expected.empty(); ++s) {
      const JointVector& a = t.waypoints[s];
      const JointVector& b = t.waypoints[s + 1];
      const int steps = std::max(1, static_cast<int>(std::ceil((b - a).cwiseAbs().maxCoeff() / options.motion_step_rad)));
      for (int k = (s == 0 ? 0 : 1); k <= steps && expected.empty(); ++k) {
        robot1_->body_poses(a + (b - a) * (double(k) / steps), &poses);
        shapes.clear();
        for (size_t bi = 1; bi < poses.size(); ++bi) {
          for (const PlacedShape& sh : robot1_->bodies().body(bi).shapes) shapes.push_back({sh.name, sh.shape, poses[bi] * sh.parent_from_shape});
        }
        for (int id : pile.parts_overlapping(shapes, 0.0, kNoHit)) {
          if (id >= 0) {
            expected = "the transfer motion hits part " + std::to_string(id) + (id == target ? " (the target)" : "");
            break;
          }
        }
      }
    }
    std::mt19937_64 decide_rng(1);
    const OutcomeDecision d = model.decide(t, g, pile, target, decide_rng);
    if (expected.empty()) {
      EXPECT_NE(d.reason, FailureReason::CollisionDuringExecution) << "trial " << trial << ": " << d.detail;
      ++clear;
    } else {
      EXPECT_EQ(d.reason, FailureReason::CollisionDuringExecution) << "trial " << trial;
      EXPECT_EQ(d.detail, expected) << "trial " << trial;
      ++hits;
    }
  }
  EXPECT_GT(hits, 10);
  EXPECT_GT(clear, 5);
}

}  // namespace
}  // namespace binpick
