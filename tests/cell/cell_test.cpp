#include "binpick/cell/cell.h"

#include <gtest/gtest.h>

#include "binpick/core/error.h"
#include "cell/cell_test_util.h"

namespace binpick {
namespace {

using testing::cell_variant;
using testing::robots_dir;

TEST(Cell, Platform1LoadsWithTwoParallelTcps) {
  const Cell cell = load_cell(robots_dir() + "/platform1.cell.yaml");
  EXPECT_EQ(cell.name, "platform1");
  EXPECT_EQ(cell.robot->dof(), 6);
  ASSERT_EQ(cell.tool.tcps.size(), 2u);
  const TcpInfo& narrow = cell.tool.tcp("narrow");
  EXPECT_EQ(narrow.type, GripperType::Parallel);
  EXPECT_DOUBLE_EQ(narrow.stroke, 0.0104);  // Gimatic GS-20 class
  EXPECT_EQ(narrow.variants, 2);
  EXPECT_LT(cell.tool.tcp("narrow").max_opening, cell.tool.tcp("wide").max_opening);
  EXPECT_EQ(cell.sensor.calibration.mount, SensorMount::Hand);
  EXPECT_EQ(cell.max_acceleration.size(), 6u);
  EXPECT_THROW(cell.tool.tcp("nonexistent"), InputError);
}

TEST(Cell, StraightApproachIsReadPerTcpWithADefault) {
  EXPECT_DOUBLE_EQ(load_cell(robots_dir() + "/platform1.cell.yaml").tool.tcp("narrow").straight_approach_m, 0.02);
  const std::string path = cell_variant("platform1.cell.yaml", "grip_force: 60",
                                        "grip_force: 60\n      straight_approach: 0.035", "straight_approach");
  const Cell cell = load_cell(path);
  EXPECT_DOUBLE_EQ(cell.tool.tcp("narrow").straight_approach_m, 0.035);
}

TEST(Cell, Platform2LoadsWithSuctionCup) {
  const Cell cell = load_cell(robots_dir() + "/platform2.cell.yaml");
  const TcpInfo& cup = cell.tool.tcp("suction");
  EXPECT_EQ(cup.type, GripperType::Suction);
  EXPECT_DOUBLE_EQ(cup.cup_diameter, 0.032);
  EXPECT_GT(cup.variants, 2);
}

// Jaws at full opening lie on either side of the TCP, clear of the closing region.
TEST(Cell, JawShapesFlankTheClosingRegion) {
  const Cell cell = load_cell(robots_dir() + "/platform1.cell.yaml");
  const TcpInfo& t = cell.tool.tcp("wide");
  int jaws = 0;
  for (const auto& s : t.collision) {
    if (s.name.find("_jaw_") == std::string::npos) continue;
    ++jaws;
    const double x = s.parent_from_shape.translation().x();
    EXPECT_NEAR(std::abs(x) - t.jaw_thickness / 2, t.max_opening / 2, 1e-12) << s.name;
    EXPECT_NEAR(s.parent_from_shape.translation().z() + t.jaw_length / 2, t.jaw_tip_depth, 1e-12);
  }
  EXPECT_EQ(jaws, 2);
}

TEST(Cell, SensorFrameFollowsTheFlange) {
  const Cell cell = load_cell(robots_dir() + "/platform1.cell.yaml");
  const JointVector& q = cell.home;
  const Pose expect = cell.robot->fk(q) * cell.sensor.calibration.sensor_pose;
  EXPECT_LT(translation_distance(cell.base_from_sensor(q), expect), 1e-15);
}

struct BadCell {
  const char* tag;
  const char* from;
  const char* to;
  const char* expect;  // in the message
};

class CellBadInput : public ::testing::TestWithParam<BadCell> {};

TEST_P(CellBadInput, ErrorNamesFileKeyAndProblem) {
  const BadCell& b = GetParam();
  const std::string path = cell_variant("platform1.cell.yaml", b.from, b.to, b.tag);
  try {
    load_cell(path);
    FAIL() << "expected an InputError for " << b.tag;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("platform1.cell.yaml"), std::string::npos) << msg;
    EXPECT_NE(msg.find(b.expect), std::string::npos) << msg;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, CellBadInput,
    ::testing::Values(
        BadCell{"mm_bin", "inner_size: [0.35, 0.26, 0.13]", "inner_size: [350, 260, 130]",
                "bin.inner_size[0] (line"},
        BadCell{"missing_urdf", "urdf: kr5_sixx_r650.urdf", "urdf: no_such_robot.urdf", "robot.urdf"},
        BadCell{"unknown_tip", "tip_link: flange", "tip_link: no_such_link", "no_such_link"},
        BadCell{"degrees_home", "home: [0, -1.5708, 1.5708, 0, 1.5708, 0]", "home: [0, -90, 90, 0, 90, 0]",
                "outside its limits"},
        BadCell{"short_home", "home: [0, -1.5708, 1.5708, 0, 1.5708, 0]", "home: [0, -1.5708]", "expected 6 numbers"},
        BadCell{"nan_pose", "base_from_bin: {xyz: [0.42, 0, 0.0]", "base_from_bin: {xyz: [.nan, 0, 0.0]",
                "not a finite number"},
        BadCell{"bad_quat", "base_from_bin: {xyz: [0.42, 0, 0.0], quat_wxyz: [1, 0, 0, 0]}",
                "base_from_bin: {xyz: [0.42, 0, 0.0], quat_wxyz: [2, 0, 0, 0]}", "unit norm"},
        BadCell{"gripper_type", "type: parallel", "type: magnetic", "gripper type must be"},
        BadCell{"stroke", "stroke: 0.0104", "stroke: 0.5", "stroke must not exceed max_opening"},
        BadCell{"grip_force", "grip_force: 60", "grip_force: -60", "grip_force (line"},
        BadCell{"straight_approach_mm", "grip_force: 60", "grip_force: 60\n      straight_approach: 20",
                "straight_approach (line"},
        BadCell{"dup_tcp", "name: wide", "name: narrow", "duplicate TCP name"},
        BadCell{"missing_calib", "calibration: platform1.calib.yaml", "calibration: gone.calib.yaml",
                "sensor.calibration"},
        BadCell{"range", "range: [0.25, 0.90]", "range: [0.90, 0.25]", "near < far"},
        BadCell{"no_accel", "max_acceleration:", "max_acceleration_typo:", "missing key 'max_acceleration'"},
        BadCell{"shape_kind", "box: [0.10, 0.13, 0.05]", "cone: [0.10, 0.13, 0.05]", "exactly one of box"},
        BadCell{"yaml_syntax", "name: platform1", "name: [platform1", "YAML syntax error"},
        // A misspelt optional section is refused, not silently dropped (the table would
        // vanish from the collision world), with the nearest known key.
        BadCell{"unknown_key", "static_geometry:", "static_geometri:",
                "unknown key 'static_geometri'; did you mean 'static_geometry'?"},
        BadCell{"unknown_nested_key", "grip_force: 60", "grip_forse: 60", "did you mean 'grip_force'?"},
        // A key given twice is refused (YAML readers would keep one silently).
        BadCell{"duplicate_key", "  tip_link: flange", "  tip_link: flange\n  tip_link: link_6",
                "key 'tip_link' given twice"}),
    [](const ::testing::TestParamInfo<BadCell>& info) { return std::string(info.param.tag); });

}  // namespace
}  // namespace binpick
