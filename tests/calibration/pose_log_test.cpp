#include "binpick/calibration/pose_log.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "binpick/calibration/synthetic_log.h"
#include "binpick/core/error.h"

namespace binpick {
namespace {

const char* kHeader =
    "id,base_flange_x,base_flange_y,base_flange_z,base_flange_qw,base_flange_qx,base_flange_qy,base_flange_qz,"
    "sensor_target_x,sensor_target_y,sensor_target_z,sensor_target_qw,sensor_target_qx,sensor_target_qy,"
    "sensor_target_qz\n";

std::string row(const std::string& id, const std::string& flange_qw = "1", const std::string& y = "0.2") {
  return id + ",0.1," + y + ",0.3," + flange_qw + ",0,0,0,0.01,0.02,0.4,0,1,0,0\n";
}

// Expects an InputError whose message contains every fragment.
void expect_error(const std::string& text, const std::vector<std::string>& fragments) {
  try {
    parse_pose_log(text, "poses.csv");
    FAIL() << "expected InputError for:\n" << text;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(e.source(), "poses.csv");
    for (const std::string& f : fragments) EXPECT_NE(msg.find(f), std::string::npos) << "'" << f << "' not in: " << msg;
  }
}

TEST(PoseLog, ParsesRowsWithCommentsAndBlankLines) {
  const PoseLog log = parse_pose_log(std::string("# a comment\n\n") + kHeader + row("a") + "\n" + row("b", "1", "-0.5"),
                                     "poses.csv");
  ASSERT_EQ(log.samples.size(), 2u);
  EXPECT_EQ(log.samples[0].id, "a");
  EXPECT_EQ(log.samples[0].line, 4);
  EXPECT_EQ(log.samples[1].line, 6);
  EXPECT_DOUBLE_EQ(log.samples[1].base_from_flange.translation().y(), -0.5);
  EXPECT_DOUBLE_EQ(log.samples[0].sensor_from_target.translation().z(), 0.4);
  // Quaternion (0,1,0,0): half a turn about x.
  EXPECT_NEAR(log.samples[0].sensor_from_target.rotation()(1, 1), -1.0, 1e-15);
  EXPECT_TRUE(log.warnings.empty());
}

TEST(PoseLog, ColumnsInAnyOrderAndUnknownColumnWarns) {
  const std::string text =
      "sensor_target_x,sensor_target_y,sensor_target_z,sensor_target_qw,sensor_target_qx,sensor_target_qy,"
      "sensor_target_qz,note,id,base_flange_x,base_flange_y,base_flange_z,base_flange_qw,base_flange_qx,base_flange_qy,"
      "base_flange_qz\n"
      "0.5,0,0.4,1,0,0,0,hello,p1,0.1,0.2,0.3,1,0,0,0\n";
  const PoseLog log = parse_pose_log(text, "poses.csv");
  ASSERT_EQ(log.samples.size(), 1u);
  EXPECT_EQ(log.samples[0].id, "p1");
  EXPECT_DOUBLE_EQ(log.samples[0].sensor_from_target.translation().x(), 0.5);
  EXPECT_DOUBLE_EQ(log.samples[0].base_from_flange.translation().x(), 0.1);
  ASSERT_EQ(log.warnings.size(), 1u);
  EXPECT_NE(log.warnings[0].find("unknown column 'note'"), std::string::npos);
}

TEST(PoseLog, BadNumberNamesLineAndColumn) {
  expect_error(std::string(kHeader) + row("a") + "b,0.1,abc,0.3,1,0,0,0,0.01,0.02,0.4,0,1,0,0\n",
               {"poses.csv", "line 3", "column 3", "base_flange_y", "'abc' is not a number"});
}

TEST(PoseLog, EmptyFieldSaysToFillItIn) {
  expect_error(std::string(kHeader) + "a,0.1,,0.3,1,0,0,0,0.01,0.02,0.4,0,1,0,0\n", {"line 2", "column 3", "empty: fill in"});
}

TEST(PoseLog, JointColumnsOfAStationTemplateAreKeptQuiet) {
  std::string header = kHeader;
  header.insert(header.find('\n'), ",joint_1,joint_2");
  const PoseLog log = parse_pose_log(header + "a,0.1,0.2,0.3,1,0,0,0,0.01,0.02,0.4,0,1,0,0,0.5,-1\n", "log.csv");
  EXPECT_TRUE(log.warnings.empty());
  ASSERT_EQ(log.samples.size(), 1u);
  // Another unknown column still warns.
  header.insert(header.find('\n'), ",joint_x");
  const PoseLog other = parse_pose_log(header + "a,0.1,0.2,0.3,1,0,0,0,0.01,0.02,0.4,0,1,0,0,0.5,-1,2\n", "log.csv");
  EXPECT_EQ(other.warnings.size(), 1u);
}

TEST(PoseLog, NonFiniteValueRejected) {
  expect_error(std::string(kHeader) + "a,0.1,nan,0.3,1,0,0,0,0.01,0.02,0.4,0,1,0,0\n", {"line 2", "not finite"});
}

TEST(PoseLog, MissingColumnNamed) {
  std::string header = kHeader;
  header.replace(header.find(",sensor_target_qz"), std::string(",sensor_target_qz").size(), "");
  expect_error(header + "a,0.1,0.2,0.3,1,0,0,0,0.01,0.02,0.4,0,1,0\n", {"line 1", "missing column 'sensor_target_qz'"});
}

TEST(PoseLog, WrongFieldCountNamesLine) {
  expect_error(std::string(kHeader) + row("a") + "b,0.1,0.2\n", {"line 3", "expected 15", "got 3"});
}

TEST(PoseLog, DuplicateIdNamesBothLines) {
  expect_error(std::string(kHeader) + row("a") + row("b") + row("a"), {"line 4", "duplicate id 'a'", "line 2"});
}

TEST(PoseLog, QuaternionFarFromUnitIsAnError) {
  expect_error(std::string(kHeader) + row("a", "1.1"), {"line 2", "base_flange_qw..base_flange_qz", "unit norm"});
}

TEST(PoseLog, QuaternionNearUnitIsNormalisedWithWarning) {
  const PoseLog log = parse_pose_log(std::string(kHeader) + row("a", "1.0004"), "poses.csv");
  ASSERT_EQ(log.warnings.size(), 1u);
  EXPECT_NE(log.warnings[0].find("line 2"), std::string::npos);
  EXPECT_NE(log.warnings[0].find("normalised"), std::string::npos);
  const Eigen::Matrix3d r = log.samples[0].base_from_flange.rotation();
  EXPECT_NEAR((r * r.transpose() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
}

TEST(PoseLog, MillimetresInsteadOfMetresRejected) {
  expect_error(std::string(kHeader) + row("a", "1", "450"), {"line 2", "base_flange_y", "metres"});
}

TEST(PoseLog, EmptyAndHeaderOnlyRejected) {
  expect_error("", {"no header"});
  expect_error(std::string("# only a comment\n") + kHeader, {"no pose rows"});
}

TEST(PoseLog, EmptyIdAndDuplicateHeaderColumnRejected) {
  expect_error(std::string(kHeader) + row(""), {"line 2", "empty id"});
  expect_error(std::string("id,") + kHeader + row("a"), {"line 1", "'id' appears twice"});
}

TEST(PoseLog, MissingFileNamed) {
  try {
    read_pose_log("/nonexistent/poses.csv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "/nonexistent/poses.csv");
  }
}

TEST(PoseLog, WriteReadRoundTripsAtFullPrecision) {
  SyntheticLogOptions o;
  o.poses = 7;
  o.seed = 3;
  o.rotation_noise_deg = 0.1;
  const SyntheticLog synth = generate_synthetic_log(o);
  const std::string path = std::string(BINPICK_BINARY_DIR) + "/pose_log_test_roundtrip.csv";
  write_pose_log(synth.samples, path);
  const PoseLog back = read_pose_log(path);
  std::remove(path.c_str());
  ASSERT_EQ(back.samples.size(), synth.samples.size());
  EXPECT_TRUE(back.warnings.empty());
  for (size_t i = 0; i < back.samples.size(); ++i) {
    EXPECT_EQ(back.samples[i].id, synth.samples[i].id);
    EXPECT_LT(translation_distance(back.samples[i].base_from_flange, synth.samples[i].base_from_flange), 1e-15);
    EXPECT_LT(rotation_distance(back.samples[i].sensor_from_target, synth.samples[i].sensor_from_target), 1e-12);
  }
}

}  // namespace
}  // namespace binpick
