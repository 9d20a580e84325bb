#include "binpick/grasping/grasp_filter.h"

#include <gtest/gtest.h>

#include <iostream>
#include <thread>

#include "binpick/core/error.h"
#include "grasping/scene_util.h"

namespace binpick {
namespace {

using testing::add_box_top;
using testing::add_surface_points;
using testing::flat_in_bin;
using testing::map_from_points;
using testing::source;

class GraspFilterTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    cell_ = new Cell(load_cell(source("robots/platform1.cell.yaml")));
    part_ = new ObjectModel(load_object_model(source("objects/t_part/object.yaml")));
    robot_ = new RobotBodies(*cell_);
  }
  static void TearDownTestSuite() {
    delete robot_;
    delete part_;
    delete cell_;
  }

  GraspFilterOptions options() const {
    GraspFilterOptions o;
    o.reference = cell_->scan_poses[0].joints;
    return o;
  }

  // Filters `part` at `pose` in a map made of the part and `extra` points.
  GraspFilterResult run(const Pose& pose, std::vector<Eigen::Vector3f> extra = {}, GraspFilterOptions o = {},
                        bool clear_target = true) const {
    if (o.reference.size() == 0) o.reference = cell_->scan_poses[0].joints;
    add_surface_points(*part_->mesh, pose, 0.003, &extra);
    const BinMap map = map_from_points(cell_->bin, extra);
    const CollisionWorld world(cell_->bin, cell_->static_geometry, map);
    const CollisionWorld pick = clear_target ? make_pick_world(world, *part_, pose, 0.003) : world;
    RobotScratch scratch(*robot_, pick);
    return GraspFilter(*robot_, o).filter(*part_, pose, scratch);
  }

  static Cell* cell_;
  static ObjectModel* part_;
  static RobotBodies* robot_;
};
Cell* GraspFilterTest::cell_ = nullptr;
ObjectModel* GraspFilterTest::part_ = nullptr;
RobotBodies* GraspFilterTest::robot_ = nullptr;

int count(const GraspFilterResult& r, GraspRejection reason) { return r.reason_counts[static_cast<size_t>(reason)]; }

TEST_F(GraspFilterTest, IsolatedFlatPartHasFeasibleGraspsFromAboveOnly) {
  const Pose pose = flat_in_bin(*cell_, *part_, 0, 0, 0.3);
  const GraspFilterResult r = run(pose);
  ASSERT_EQ(r.status, GraspFilterStatus::kOk) << r.message;
  EXPECT_FALSE(r.feasible.empty());
  EXPECT_EQ(r.feasible.size() + r.rejected.size(), part_->grasps.grasps.size());
  for (const FeasibleGrasp& f : r.feasible) {
    const Grasp& g = part_->grasps.grasps[static_cast<size_t>(f.grasp_index)];
    const Eigen::Vector3d a = approach_in_base(f.base_from_tcp, g);
    EXPECT_LE(std::acos(-a.z()) * 180 / M_PI, 45.0 + 1e-9) << g.id;
    // The chosen pair reproduces the TCP poses and stays on one branch.
    const TcpInfo& tcp = cell_->tool.tcp(g.tool);
    EXPECT_LT(translation_distance(cell_->base_from_tcp(f.q_grasp, tcp), f.base_from_tcp), 1e-6);
    EXPECT_LT(translation_distance(cell_->base_from_tcp(f.q_pregrasp, tcp), f.base_from_pregrasp_tcp), 1e-6);
    EXPECT_LE((f.q_grasp - f.q_pregrasp).cwiseAbs().maxCoeff(), 0.7);
  }
  // Lying flat, half the face grasps come from below: not from above.
  EXPECT_GT(count(r, GraspRejection::kNotFromAbove), 40);
  // Feasible grasps come out in priority order.
  for (size_t i = 1; i < r.feasible.size(); ++i) {
    EXPECT_LE(part_->grasps.grasps[static_cast<size_t>(r.feasible[i - 1].grasp_index)].priority,
              part_->grasps.grasps[static_cast<size_t>(r.feasible[i].grasp_index)].priority);
  }
}

// Turning the part over swaps which face grasps are from above.
TEST_F(GraspFilterTest, UpsideDownPartUsesTheOtherFace) {
  const GraspFilterResult up = run(flat_in_bin(*cell_, *part_, 0, 0, 0.3));
  const GraspFilterResult down = run(flat_in_bin(*cell_, *part_, 0, 0, 0.3, true));
  ASSERT_FALSE(up.feasible.empty());
  ASSERT_FALSE(down.feasible.empty());
  std::set<int> a, b;
  for (const auto& f : up.feasible) a.insert(f.grasp_index);
  for (const auto& f : down.feasible) b.insert(f.grasp_index);
  for (int i : a) EXPECT_EQ(b.count(i), 0u) << part_->grasps.grasps[static_cast<size_t>(i)].id;
}

TEST_F(GraspFilterTest, ConeEdge) {
  // Tilt the part about the bin's x axis: the untilted face grasps' approach tilts by the
  // same angle, just inside or just outside the 45 degree cone.
  for (const double tilt_deg : {44.0, 46.0}) {
    Pose pose = flat_in_bin(*cell_, *part_, 0, 0, 0);
    pose.linear() = Eigen::AngleAxisd(tilt_deg * M_PI / 180, Eigen::Vector3d::UnitX()).toRotationMatrix() * pose.linear();
    pose.translation().z() += 0.04;
    GraspFilterOptions o;
    o.cone_deg = 45;
    const GraspFilterResult r = run(pose, {}, o);
    int at_tilt = 0, at_tilt_not_from_above = 0;
    for (const auto& rej : r.rejected) {
      const Grasp& g = part_->grasps.grasps[static_cast<size_t>(rej.grasp_index)];
      const double angle = std::acos(-approach_in_base(pose * g.object_from_tcp, g).z()) * 180 / M_PI;
      if (std::abs(angle - tilt_deg) > 1e-6) continue;
      ++at_tilt;
      at_tilt_not_from_above += rej.reason == GraspRejection::kNotFromAbove ? 1 : 0;
    }
    for (const auto& f : r.feasible) {
      EXPECT_LE(f.approach_angle_deg, 45.0 + 1e-9);
      at_tilt += std::abs(f.approach_angle_deg - tilt_deg) < 1e-6 ? 1 : 0;
    }
    EXPECT_GT(at_tilt, 10);
    EXPECT_EQ(at_tilt_not_from_above, tilt_deg < 45 ? 0 : at_tilt) << tilt_deg;
  }
}

// Without target clearing, the gripper would have to enter its own part's voxels.
TEST_F(GraspFilterTest, TargetClearingLetsTheGripperTouchItsPart) {
  const Pose pose = flat_in_bin(*cell_, *part_, 0, 0, 0.3);
  const GraspFilterResult cleared = run(pose);
  const GraspFilterResult not_cleared = run(pose, {}, {}, false);
  EXPECT_FALSE(cleared.feasible.empty());
  EXPECT_LT(not_cleared.feasible.size(), cleared.feasible.size());
}

// A neighbour standing next to the part still blocks the grasps whose jaws would enter it.
TEST_F(GraspFilterTest, NeighbourStillBlocks) {
  const Pose pose = flat_in_bin(*cell_, *part_, 0, 0, 0);
  const GraspFilterResult alone = run(pose);
  std::vector<Eigen::Vector3f> neighbour;
  // A 50 mm tall block covering the bar's far side (object +y beyond the bar).
  const Eigen::Vector3d centre = cell_->bin.base_from_bin * Eigen::Vector3d(0, 0.055, 0.025);
  add_box_top(centre, {0.12, 0.05, 0.05}, 0.003, &neighbour);
  const GraspFilterResult crowded = run(pose, neighbour);
  EXPECT_LT(crowded.feasible.size(), alone.feasible.size());
  EXPECT_GT(count(crowded, GraspRejection::kToolCollision) + count(crowded, GraspRejection::kPregraspToolCollision) +
                count(crowded, GraspRejection::kArmCollision),
            count(alone, GraspRejection::kToolCollision) + count(alone, GraspRejection::kPregraspToolCollision) +
                count(alone, GraspRejection::kArmCollision));
}

// Occluded space counts as occupied: a block seen only by its top surface fills down to
// the floor, so a tool pushed below that surface collides although no point is there.
TEST_F(GraspFilterTest, ToolPushedIntoOccludedSpaceCollides) {
  std::vector<Eigen::Vector3f> top;
  add_box_top(cell_->bin.base_from_bin * Eigen::Vector3d(0, 0, 0.04), {0.2, 0.16, 0.08}, 0.003, &top);
  const BinMap map = map_from_points(cell_->bin, top);
  const CollisionWorld world(cell_->bin, cell_->static_geometry, map);
  RobotScratch scratch(*robot_, world);
  const TcpInfo& tcp = cell_->tool.tcp("narrow");
  Pose base_from_tcp = Pose::Identity();
  base_from_tcp.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  for (const double z : {0.10, 0.06}) {  // jaw tips 2 cm above / 2 cm below the seen top at 8 cm
    base_from_tcp.translation() = cell_->bin.base_from_bin * Eigen::Vector3d(0, 0, z + tcp.jaw_tip_depth);
    EXPECT_EQ(scratch.tool_in_collision(cell_->flange_target(base_from_tcp, tcp), false), z < 0.08) << z;
  }
}

TEST_F(GraspFilterTest, InvalidPoses) {
  Pose below = flat_in_bin(*cell_, *part_, 0, 0, 0);
  below.translation().z() -= 0.1;
  EXPECT_EQ(run(below).status, GraspFilterStatus::kInvalidPose);
  Pose outside = flat_in_bin(*cell_, *part_, 0.6, 0, 0);
  EXPECT_EQ(run(outside).status, GraspFilterStatus::kInvalidPose);
  Pose nan = flat_in_bin(*cell_, *part_, 0, 0, 0);
  nan.translation().x() = std::numeric_limits<double>::quiet_NaN();
  const BinMap map(cell_->bin);
  const CollisionWorld world(cell_->bin, {}, map);
  RobotScratch scratch(*robot_, world);
  const GraspFilterResult r = GraspFilter(*robot_, options()).filter(*part_, nan, scratch);
  EXPECT_EQ(r.status, GraspFilterStatus::kInvalidPose);
  EXPECT_NE(r.message.find("not finite"), std::string::npos);
}

TEST_F(GraspFilterTest, VariantsFindMoreGraspsNearTheWall) {
  // Near a wall the asymmetric tool (sensor on one side) fits one way round only.
  const Pose pose = flat_in_bin(*cell_, *part_, 0.11, 0.0, M_PI / 2);
  GraspFilterOptions without;
  without.try_variants = false;
  const GraspFilterResult r1 = run(pose, {}, without);
  const GraspFilterResult r2 = run(pose);
  EXPECT_GE(r2.feasible.size(), r1.feasible.size());
  int flipped = 0;
  for (const auto& f : r2.feasible) flipped += f.variant != 0 ? 1 : 0;
  EXPECT_EQ(r2.feasible.size() - r1.feasible.size(), static_cast<size_t>(flipped));
}

// The other turns of a feasible grasp: each passes steps 2-4 at its own turn, in turn
// order after the found one, never the found one; none with one turn allowed.
TEST(GraspFilter, OtherVariantsOfAFeasibleGraspPassAtTheirOwnTurn) {
  // Platform 2's cup, turned in 60 degree steps.
  const Cell cell = load_cell(source("robots/platform2.cell.yaml"));
  const ObjectModel part = load_object_model(source("objects/bent_sheet/object.yaml"));
  const RobotBodies robot(cell);
  const Pose pose = flat_in_bin(cell, part, 0.02, -0.01, 0.3);
  std::vector<Eigen::Vector3f> points;
  add_surface_points(*part.mesh, pose, 0.003, &points);
  const BinMap map = map_from_points(cell.bin, points);
  const CollisionWorld world(cell.bin, cell.static_geometry, map);
  const CollisionWorld pick = make_pick_world(world, part, pose, 0.003);
  RobotScratch scratch(robot, pick);
  GraspFilterOptions options;
  options.reference = cell.scan_poses[0].joints;
  const GraspFilter filter(robot, options);
  const GraspFilterResult r = filter.filter(part, pose, scratch);
  ASSERT_FALSE(r.feasible.empty());
  int with_other = 0;
  for (const FeasibleGrasp& f : r.feasible) {
    const Grasp& g = part.grasps.grasps[static_cast<size_t>(f.grasp_index)];
    const int n = cell.tool.tcp(g.tool).variants;
    const std::vector<FeasibleGrasp> others = filter.other_variants(part, pose, f, scratch);
    EXPECT_LT(others.size(), static_cast<size_t>(n));
    int last = 0;
    for (const FeasibleGrasp& o : others) {
      EXPECT_EQ(o.grasp_index, f.grasp_index);
      EXPECT_NE(o.variant, f.variant);
      EXPECT_GT(o.variant, std::max(last, f.variant)) << "in turn order after the found one";
      EXPECT_LT(o.variant, n);
      last = o.variant;
      EXPECT_NEAR(o.variant_angle_rad, 2 * M_PI * o.variant / n, 1e-12);
      const Pose expected = variant_pose(pose * g.object_from_tcp, g, o.variant_angle_rad);
      EXPECT_LT((o.base_from_tcp.matrix() - expected.matrix()).norm(), 1e-9);
      ASSERT_FALSE(o.pairs.empty());
      EXPECT_FALSE(scratch.in_collision(o.q_pregrasp, false));
      EXPECT_FALSE(scratch.in_collision(o.q_grasp, true));
    }
    with_other += others.empty() ? 0 : 1;
  }
  EXPECT_GT(with_other, 0) << "a part in the open has grasps that fit at several turns";
  GraspFilterOptions one = options;
  one.try_variants = false;
  EXPECT_TRUE(GraspFilter(robot, one).other_variants(part, pose, r.feasible.front(), scratch).empty());
  FeasibleGrasp bad = r.feasible.front();
  bad.grasp_index = 10000;
  EXPECT_THROW(filter.other_variants(part, pose, bad, scratch), InputError);
}

TEST_F(GraspFilterTest, ConcurrentFiltersAgree) {
  const Pose pose = flat_in_bin(*cell_, *part_, 0.02, -0.01, 0.3);
  std::vector<Eigen::Vector3f> pts;
  add_surface_points(*part_->mesh, pose, 0.003, &pts);
  const BinMap map = map_from_points(cell_->bin, pts);
  const CollisionWorld world = make_pick_world(CollisionWorld(cell_->bin, cell_->static_geometry, map), *part_, pose, 0.003);
  const GraspFilter filter(*robot_, options());
  std::vector<std::vector<int>> results(4);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      RobotScratch scratch(*robot_, world);
      for (int k = 0; k < 5; ++k) {
        const GraspFilterResult r = filter.filter(*part_, pose, scratch);
        std::vector<int> ids;
        for (const auto& f : r.feasible) ids.push_back(f.grasp_index * 100 + f.variant);
        if (k == 0) results[static_cast<size_t>(t)] = ids;
        else EXPECT_EQ(ids, results[static_cast<size_t>(t)]);
      }
    });
  }
  for (auto& th : threads) th.join();
  for (int t = 1; t < 4; ++t) EXPECT_EQ(results[static_cast<size_t>(t)], results[0]);
  EXPECT_FALSE(results[0].empty());
}

}  // namespace
}  // namespace binpick
