#include "binpick/scene/scan.h"

#include <gtest/gtest.h>

#include <fstream>

#include <cmath>

#include "binpick/core/error.h"
#include "scene/scene_test_util.h"

namespace binpick {
namespace {

using binpick::testing::scratch_dir;
using binpick::testing::write_text;

const char* kGoodYaml =
    "cloud: cloud.pcd\n"
    "base_from_flange: {xyz: [0.5, 0.1, 0.9], quat_wxyz: [0, 1, 0, 0]}\n"
    "estimates:\n"
    "  - object: t_part\n"
    "    base_from_object: {xyz: [0.7, -0.2, 0.3], quat_wxyz: [1, 0, 0, 0]}\n"
    "    score: 0.93\n"
    "  - object: t_part\n"
    "    sensor_from_object: {xyz: [0.01, 0.02, 0.6], quat_wxyz: [0.7071067811865476, 0, 0, 0.7071067811865476]}\n"
    "    score: 0.5\n"
    "ground_truth:\n"
    "  - object: t_part\n"
    "    base_from_object: {xyz: [0.7, -0.2, 0.3], quat_wxyz: [1, 0, 0, 0]}\n";

PointCloud small_cloud() {
  PointCloud c;
  c.width = 2;
  c.height = 2;
  c.points = {{0, 0, 1}, {0.1f, 0, 1}, Eigen::Vector3f::Constant(std::nanf("")), {0.1f, 0.1f, 1.1f}};
  return c;
}

void write_scan_dir(const std::filesystem::path& dir, const std::string& yaml, const PointCloud& cloud) {
  write_text(dir / "scan.yaml", yaml);
  write_point_cloud((dir / "cloud.pcd").string(), cloud);
}

// Expects load_scan(dir) to throw an InputError naming scan.yaml whose message contains
// every one of `parts`.
void expect_scan_error(const std::filesystem::path& dir, const std::vector<std::string>& parts) {
  try {
    load_scan(dir.string());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), (dir / "scan.yaml").string());
    for (const auto& p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
}

TEST(Scan, LoadsPosesEstimatesAndCloud) {
  const auto dir = scratch_dir();
  write_scan_dir(dir, kGoodYaml, small_cloud());
  const Scan scan = load_scan(dir.string());
  EXPECT_EQ(scan.cloud_file, "cloud.pcd");
  EXPECT_EQ(scan.cloud.points.size(), 4u);
  EXPECT_EQ(scan.cloud.height, 2);
  EXPECT_TRUE(scan.base_from_flange.translation().isApprox(Eigen::Vector3d(0.5, 0.1, 0.9)));
  ASSERT_EQ(scan.estimates.size(), 2u);
  EXPECT_EQ(scan.estimates[0].frame, PoseFrame::kBase);
  EXPECT_DOUBLE_EQ(scan.estimates[0].score, 0.93);
  EXPECT_EQ(scan.estimates[1].frame, PoseFrame::kSensor);
  ASSERT_EQ(scan.ground_truth.size(), 1u);

  // base_from_sensor = base_from_flange * flange_from_sensor, and a sensor-frame estimate
  // maps through it.
  Pose flange_from_sensor = Pose::Identity();
  flange_from_sensor.translation() = Eigen::Vector3d(0, 0.05, 0.1);
  const Pose base_from_sensor = scan.base_from_sensor(flange_from_sensor);
  EXPECT_TRUE(base_from_sensor.isApprox(scan.base_from_flange * flange_from_sensor));
  const Pose base_from_object = scan.estimates[1].base_from_object(base_from_sensor);
  EXPECT_TRUE(base_from_object.isApprox(base_from_sensor * scan.estimates[1].pose));
  EXPECT_TRUE(scan.estimates[0].base_from_object(base_from_sensor).isApprox(scan.estimates[0].pose));
}

TEST(Scan, FromLooseFilesReadsTheCloudTheFlangeAndTheEstimates) {
  const auto dir = scratch_dir();
  write_point_cloud((dir / "lone.pcd").string(), small_cloud());
  std::ofstream(dir / "est.yaml") << "estimates:\n  - object: t_part\n    base_from_object: {xyz: [0.4, 0, 0.05], "
                                     "quat_wxyz: [1, 0, 0, 0]}\n    score: 0.7\n";
  Pose flange = Pose::Identity();
  flange.translation() = Eigen::Vector3d(0.5, 0, 0.6);
  const Scan scan = scan_from_files((dir / "lone.pcd").string(), flange, (dir / "est.yaml").string());
  EXPECT_EQ(scan.cloud.points.size(), 4u);
  EXPECT_TRUE(scan.base_from_flange.isApprox(flange));
  ASSERT_EQ(scan.estimates.size(), 1u);
  EXPECT_DOUBLE_EQ(scan.estimates[0].score, 0.7);
  // No cloud (a scene from a map file) and no estimates are allowed.
  EXPECT_TRUE(scan_from_files("", flange).cloud.points.empty());
  // The estimates file is read as strictly as scan.yaml: an unknown key is refused.
  std::ofstream(dir / "bad.yaml") << "estimates: []\ncloud: lone.pcd\n";
  try {
    scan_from_files("", flange, (dir / "bad.yaml").string());
    ADD_FAILURE() << "unknown key accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), (dir / "bad.yaml").string());
    EXPECT_NE(std::string(e.what()).find("cloud"), std::string::npos) << e.what();
  }
  // A scan directory given as a file says what was expected.
  try {
    load_scan((dir / "lone.pcd").string());
    ADD_FAILURE() << "a file taken for a scan directory";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is a file, expected a scan directory"), std::string::npos) << e.what();
  }
}

TEST(Scan, SaveLoadRoundTrip) {
  const auto dir = scratch_dir();
  write_scan_dir(dir, kGoodYaml, small_cloud());
  const Scan scan = load_scan(dir.string());
  const auto copy = dir / "copy";
  save_scan(copy.string(), scan, CloudEncoding::kBinaryCompressed);
  const Scan back = load_scan(copy.string());
  EXPECT_TRUE(back.base_from_flange.isApprox(scan.base_from_flange, 1e-12));
  ASSERT_EQ(back.estimates.size(), scan.estimates.size());
  for (size_t i = 0; i < scan.estimates.size(); ++i) {
    EXPECT_EQ(back.estimates[i].object, scan.estimates[i].object);
    EXPECT_EQ(back.estimates[i].frame, scan.estimates[i].frame);
    EXPECT_TRUE(back.estimates[i].pose.isApprox(scan.estimates[i].pose, 1e-12));
    EXPECT_DOUBLE_EQ(back.estimates[i].score, scan.estimates[i].score);
  }
  EXPECT_EQ(back.ground_truth.size(), 1u);
  EXPECT_EQ(back.cloud.width, 2);
  EXPECT_EQ(back.cloud.height, 2);
  EXPECT_EQ(back.cloud.finite_count(), 3u);
}

TEST(Scan, EmptyEstimatesAreAllowed) {
  const auto dir = scratch_dir();
  write_scan_dir(dir, "cloud: cloud.pcd\nbase_from_flange: {xyz: [0, 0, 1], quat_wxyz: [1, 0, 0, 0]}\nestimates: []\n",
                 small_cloud());
  EXPECT_TRUE(load_scan(dir.string()).estimates.empty());
}

TEST(ScanBadInput, MissingScanYaml) {
  const auto dir = scratch_dir();
  EXPECT_THROW(load_scan(dir.string()), InputError);
}

TEST(ScanBadInput, MissingCloudKey) {
  const auto dir = scratch_dir();
  write_scan_dir(dir, "base_from_flange: {xyz: [0, 0, 1], quat_wxyz: [1, 0, 0, 0]}\nestimates: []\n", small_cloud());
  expect_scan_error(dir, {"missing key 'cloud'"});
}

TEST(ScanBadInput, MissingFlangePose) {
  const auto dir = scratch_dir();
  write_scan_dir(dir, "cloud: cloud.pcd\nestimates: []\n", small_cloud());
  expect_scan_error(dir, {"base_from_flange"});
}

TEST(ScanBadInput, MissingEstimates) {
  const auto dir = scratch_dir();
  write_scan_dir(dir, "cloud: cloud.pcd\nbase_from_flange: {xyz: [0, 0, 1], quat_wxyz: [1, 0, 0, 0]}\n", small_cloud());
  expect_scan_error(dir, {"estimates"});
}

TEST(ScanBadInput, NanFlangePose) {
  const auto dir = scratch_dir();
  write_scan_dir(dir, "cloud: cloud.pcd\nbase_from_flange: {xyz: [0, .nan, 1], quat_wxyz: [1, 0, 0, 0]}\nestimates: []\n",
                 small_cloud());
  expect_scan_error(dir, {"base_from_flange.xyz[1]", "not a finite number"});
}

TEST(ScanBadInput, NanEstimateQuaternion) {
  const auto dir = scratch_dir();
  write_scan_dir(dir,
                 "cloud: cloud.pcd\nbase_from_flange: {xyz: [0, 0, 1], quat_wxyz: [1, 0, 0, 0]}\n"
                 "estimates:\n  - object: t_part\n    base_from_object: {xyz: [0, 0, 0], quat_wxyz: [nan, 0, 0, 0]}\n"
                 "    score: 1\n",
                 small_cloud());
  expect_scan_error(dir, {"estimates[0].base_from_object.quat_wxyz"});
}

TEST(ScanBadInput, EstimateWithBothFrames) {
  const auto dir = scratch_dir();
  write_scan_dir(dir,
                 "cloud: cloud.pcd\nbase_from_flange: {xyz: [0, 0, 1], quat_wxyz: [1, 0, 0, 0]}\n"
                 "estimates:\n  - object: t_part\n    base_from_object: {xyz: [0, 0, 0], quat_wxyz: [1, 0, 0, 0]}\n"
                 "    sensor_from_object: {xyz: [0, 0, 0], quat_wxyz: [1, 0, 0, 0]}\n    score: 1\n",
                 small_cloud());
  expect_scan_error(dir, {"estimates[0]", "not both"});
}

TEST(ScanBadInput, EstimateWithoutPoseOrScore) {
  const auto dir = scratch_dir();
  write_scan_dir(dir,
                 "cloud: cloud.pcd\nbase_from_flange: {xyz: [0, 0, 1], quat_wxyz: [1, 0, 0, 0]}\n"
                 "estimates:\n  - object: t_part\n    score: 1\n",
                 small_cloud());
  expect_scan_error(dir, {"estimates[0]", "base_from_object"});
  write_scan_dir(dir,
                 "cloud: cloud.pcd\nbase_from_flange: {xyz: [0, 0, 1], quat_wxyz: [1, 0, 0, 0]}\n"
                 "estimates:\n  - object: t_part\n    base_from_object: {xyz: [0, 0, 0], quat_wxyz: [1, 0, 0, 0]}\n",
                 small_cloud());
  expect_scan_error(dir, {"estimates[0]", "missing key 'score'"});
}

TEST(ScanBadInput, MissingCloudFile) {
  const auto dir = scratch_dir();
  write_text(dir / "scan.yaml", "cloud: nothere.pcd\nbase_from_flange: {xyz: [0, 0, 1], quat_wxyz: [1, 0, 0, 0]}\nestimates: []\n");
  expect_scan_error(dir, {"cloud", "nothere.pcd", "no such file"});
}

TEST(ScanBadInput, CloudWithOnlyNanPoints) {
  const auto dir = scratch_dir();
  PointCloud c;
  c.width = 2;
  c.height = 2;
  c.points.assign(4, Eigen::Vector3f::Constant(std::nanf("")));
  write_scan_dir(dir, kGoodYaml, c);
  expect_scan_error(dir, {"cloud", "no finite points"});
}

TEST(ScanBadInput, CloudWithNoPoints) {
  const auto dir = scratch_dir();
  write_text(dir / "scan.yaml", kGoodYaml);
  write_text(dir / "cloud.pcd",
             "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 0\nHEIGHT 1\n"
             "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 0\nDATA ascii\n");
  expect_scan_error(dir, {"cloud"});
}

}  // namespace
}  // namespace binpick
