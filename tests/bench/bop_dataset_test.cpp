#include "binpick/bench/bop_dataset.h"

#include <gtest/gtest.h>

#include <cmath>

#include "bench/depth_png.h"
#include "bench_test_util.h"
#include "binpick/core/error.h"

namespace binpick {
namespace {

namespace fs = std::filesystem;
using bench_internal::DepthImage;
using testing::read_text;
using testing::scratch_dir;
using testing::write_text;

DepthImage ramp(int w, int h) {
  DepthImage d;
  d.width = w;
  d.height = h;
  for (int i = 0; i < w * h; ++i) d.values.push_back(static_cast<std::uint16_t>(i * 997 % 65536));
  return d;
}

// A one-image scene: camera 0.8 m above the world origin looking down, one object 1 at
// 0.7 m in front of it, a flat depth of 0.75 m.
void write_scene(const fs::path& scene, const std::string& gt_json = "") {
  write_text(scene / "scene_camera.json",
             R"({"0": {"cam_K": [100, 0, 31.5, 0, 100, 23.5, 0, 0, 1], "depth_scale": 0.1,)"
             R"( "cam_R_w2c": [1, 0, 0, 0, -1, 0, 0, 0, -1], "cam_t_w2c": [0, 0, 800]}})");
  write_text(scene / "scene_gt.json", gt_json.empty() ? R"({"0": [{"obj_id": 1, "cam_R_m2c": [1, 0, 0, 0, -1, 0, 0, 0, -1],)"
                                                        R"( "cam_t_m2c": [10, -20, 700]}]})"
                                                      : gt_json);
  DepthImage d;
  d.width = 64;
  d.height = 48;
  d.values.assign(64 * 48, 7500);
  d.values[5] = 0;
  fs::create_directories(scene / "depth");
  bench_internal::write_depth_png((scene / "depth" / "000000.png").string(), d);
}

BopMapping one_object_mapping() {
  BopMapping m;
  m.source = "test mapping";
  m.objects[1] = "t_part";
  return m;
}

TEST(DepthPng, RoundTripsSixteenBitValuesExactly) {
  const fs::path dir = scratch_dir("png");
  const DepthImage d = ramp(37, 11);
  bench_internal::write_depth_png((dir / "d.png").string(), d);
  const DepthImage back = bench_internal::read_depth_png((dir / "d.png").string());
  EXPECT_EQ(back.width, 37);
  EXPECT_EQ(back.height, 11);
  EXPECT_EQ(back.values, d.values);
  // PNG stores 16-bit samples big-endian: the first sample's bytes follow the header.
  fs::remove_all(dir);
}

TEST(DepthPng, RejectsEightBitAndNonPngFilesNamingTheFile) {
  const fs::path dir = scratch_dir("png_bad");
  write_text(dir / "text.png", "this is not a png file");
  try {
    bench_internal::read_depth_png((dir / "text.png").string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("text.png"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("not a PNG"), std::string::npos);
  }
  EXPECT_THROW(bench_internal::read_depth_png((dir / "missing.png").string()), InputError);
  // An 8-bit greyscale PNG of 1 x 1 pixel (hand-assembled bytes with valid CRCs).
  const unsigned char png8[] = {0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48,
                                0x44, 0x52, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x01, 0x08, 0x00, 0x00, 0x00,
                                0x00, 0x3a, 0x7e, 0x9b, 0x55, 0x00, 0x00, 0x00, 0x0a, 0x49, 0x44, 0x41, 0x54, 0x78,
                                0x9c, 0x63, 0x60, 0x00, 0x00, 0x00, 0x02, 0x00, 0x01, 0x48, 0xaf, 0xa4, 0x71, 0x00,
                                0x00, 0x00, 0x00, 0x49, 0x45, 0x4e, 0x44, 0xae, 0x42, 0x60, 0x82};
  std::ofstream(dir / "eight.png", std::ios::binary).write(reinterpret_cast<const char*>(png8), sizeof png8);
  try {
    bench_internal::read_depth_png((dir / "eight.png").string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("16-bit"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("8-bit greyscale"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(DepthPng, BackProjectsWithTheOpenCvPinholeModel) {
  DepthImage d;
  d.width = 3;
  d.height = 2;
  d.values = {0, 10000, 0, 0, 0, 5000};  // 1 m at (1, 0), 0.5 m at (2, 1) with 0.1 mm units
  const PointCloud c = bench_internal::cloud_from_depth(d, 200, 100, 1.0, 0.5, 0.1);
  ASSERT_EQ(c.points.size(), 6u);
  EXPECT_EQ(c.width, 3);
  EXPECT_EQ(c.height, 2);
  EXPECT_TRUE(std::isnan(c.points[0].x()));
  EXPECT_NEAR(c.points[1].x(), 0.0, 1e-7);
  EXPECT_NEAR(c.points[1].y(), -0.5 / 100, 1e-7);
  EXPECT_NEAR(c.points[1].z(), 1.0, 1e-7);
  EXPECT_NEAR(c.points[5].x(), 1.0 * 0.5 / 200, 1e-7);
  EXPECT_NEAR(c.points[5].y(), 0.5 * 0.5 / 100, 1e-7);
  EXPECT_NEAR(c.points[5].z(), 0.5, 1e-7);
}

TEST(BopScene, ReadsCameraPosesAndGroundTruthInMetres) {
  const fs::path dir = scratch_dir("scene");
  write_scene(dir / "000001");
  const BopScene s = load_bop_scene((dir / "000001").string());
  ASSERT_EQ(s.image_ids, std::vector<int>{0});
  EXPECT_TRUE(s.skipped.empty());
  const BopImage& im = s.images.at(0);
  EXPECT_DOUBLE_EQ(im.fx, 100);
  EXPECT_DOUBLE_EQ(im.cx, 31.5);
  EXPECT_DOUBLE_EQ(im.depth_scale, 0.1);
  ASSERT_TRUE(im.camera_from_world);
  EXPECT_NEAR(im.camera_from_world->translation().z(), 0.8, 1e-12);
  ASSERT_EQ(im.ground_truth.size(), 1u);
  EXPECT_NEAR(im.ground_truth[0].camera_from_model.translation().y(), -0.02, 1e-12);

  const Pose flange_from_sensor = testing::platform1().sensor.calibration.sensor_pose;
  const Scan scan = load_bop_scan(s, 0, one_object_mapping(), flange_from_sensor);
  // The camera sits 0.8 m above the world origin (world = base here), looking down.
  const Pose base_from_camera = scan.base_from_sensor(flange_from_sensor);
  EXPECT_NEAR((base_from_camera.translation() - Eigen::Vector3d(0, 0, 0.8)).norm(), 0, 1e-9);
  EXPECT_NEAR((base_from_camera.linear() * Eigen::Vector3d::UnitZ() - Eigen::Vector3d(0, 0, -1)).norm(), 0, 1e-9);
  ASSERT_EQ(scan.estimates.size(), 1u);
  EXPECT_EQ(scan.estimates[0].object, "t_part");
  EXPECT_EQ(scan.estimates[0].frame, PoseFrame::kSensor);
  EXPECT_DOUBLE_EQ(scan.estimates[0].score, 1.0);  // no scene_gt_info.json
  EXPECT_EQ(scan.cloud.finite_count(), 64u * 48u - 1u);
  EXPECT_NEAR(scan.cloud.points[100].z(), 0.75, 1e-6);
  fs::remove_all(dir);
}

TEST(BopScene, CollectsInconsistentImageIdsAsSkippedImages) {
  const fs::path dir = scratch_dir("ids");
  write_scene(dir, R"({"0": [{"obj_id": 1, "cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [0, 0, 700]}],)"
                   R"( "4": [{"obj_id": 1, "cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [0, 0, 700]}]})");
  const BopScene s = load_bop_scene(dir.string());
  EXPECT_EQ(s.image_ids, std::vector<int>{0});
  ASSERT_EQ(s.skipped.size(), 1u);
  EXPECT_EQ(s.skipped[0].first, 4);
  EXPECT_NE(s.skipped[0].second.find("scene_gt.json has image 4"), std::string::npos) << s.skipped[0].second;
  fs::remove_all(dir);
}

TEST(BopScene, SkipsAnImageWhoseRotationIsNotARotation) {
  const fs::path dir = scratch_dir("rot");
  write_scene(dir, R"({"0": [{"obj_id": 1, "cam_R_m2c": [2, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [0, 0, 700]}]})");
  const BopScene s = load_bop_scene(dir.string());
  EXPECT_TRUE(s.image_ids.empty());
  ASSERT_EQ(s.skipped.size(), 1u);
  EXPECT_NE(s.skipped[0].second.find("0[0].cam_R_m2c"), std::string::npos) << s.skipped[0].second;
  EXPECT_NE(s.skipped[0].second.find("not a rotation"), std::string::npos);
  fs::remove_all(dir);
}

TEST(BopScene, MissingOrBrokenJsonIsAnErrorNamingTheFile) {
  const fs::path dir = scratch_dir("json");
  EXPECT_THROW(load_bop_scene(dir.string()), InputError);
  write_text(dir / "scene_camera.json", "{\"0\": {");
  write_text(dir / "scene_gt.json", "{}");
  try {
    load_bop_scene(dir.string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("scene_camera.json"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("not valid JSON"), std::string::npos);
  }
  fs::remove_all(dir);
}

// Each of these was accepted: bench then "solved" parts 0.5 mm in front of the camera.
TEST(BopScene, FieldsOutOfTheirRangeSkipTheImageNamingFileAndKey) {
  auto skipped_reason = [](const std::string& tag, const std::string& gt, const std::string& camera,
                           const std::string& info) {
    const fs::path dir = scratch_dir(tag);
    write_scene(dir, gt);
    if (!camera.empty()) write_text(dir / "scene_camera.json", camera);
    if (!info.empty()) write_text(dir / "scene_gt_info.json", info);
    const BopScene s = load_bop_scene(dir.string());
    fs::remove_all(dir);
    EXPECT_TRUE(s.image_ids.empty()) << tag;
    return s.skipped.size() == 1 ? s.skipped[0].second : std::string("(not skipped)");
  };
  const std::string metres = skipped_reason(
      "metres", R"({"0": [{"obj_id": 1, "cam_R_m2c": [1, 0, 0, 0, -1, 0, 0, 0, -1], "cam_t_m2c": [0.01, -0.02, 0.7]}]})",
      "", "");
  EXPECT_NE(metres.find("scene_gt.json: 0[0].cam_t_m2c[2]"), std::string::npos) << metres;
  EXPECT_NE(metres.find("metres instead of millimetres"), std::string::npos) << metres;
  const std::string scale = skipped_reason(
      "scale", "",
      R"({"0": {"cam_K": [100, 0, 31.5, 0, 100, 23.5, 0, 0, 1], "depth_scale": 100,)"
      R"( "cam_R_w2c": [1, 0, 0, 0, -1, 0, 0, 0, -1], "cam_t_w2c": [0, 0, 800]}})",
      "");
  EXPECT_NE(scale.find("scene_camera.json: 0.depth_scale"), std::string::npos) << scale;
  const std::string visible = skipped_reason("visib", "", "", R"({"0": [{"visib_fract": 1.7}]})");
  EXPECT_NE(visible.find("scene_gt_info.json: 0[0].visib_fract"), std::string::npos) << visible;
}

TEST(BopScene, NumbersBeyondADoubleAndDirectoriesAreInputErrors) {
  const fs::path dir = scratch_dir("overflow");
  write_scene(dir);
  write_text(dir / "scene_gt.json", R"({"0": [{"obj_id": 1, "cam_R_m2c": [1, 0, 0, 0, -1, 0, 0, 0, -1], "cam_t_m2c": [1e400, 0, 700]}]})");
  try {
    load_bop_scene(dir.string());
    ADD_FAILURE() << "1e400 was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("scene_gt.json"), std::string::npos) << e.what();
  }
  fs::remove(dir / "scene_gt.json");
  fs::create_directories(dir / "scene_gt.json");
  try {
    load_bop_scene(dir.string());
    ADD_FAILURE() << "a directory was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(BopScan, UnknownObjectIdsAndMissingDepthAreErrorsNamingTheFile) {
  const fs::path dir = scratch_dir("unknown");
  write_scene(dir, R"({"0": [{"obj_id": 9, "cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [0, 0, 700]}]})");
  const BopScene s = load_bop_scene(dir.string());
  const Pose f = testing::platform1().sensor.calibration.sensor_pose;
  try {
    load_bop_scan(s, 0, one_object_mapping(), f);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("object id 9"), std::string::npos) << e.what();
  }
  BopMapping ignoring = one_object_mapping();
  ignoring.ignore_objects.insert(9);
  const Scan scan = load_bop_scan(s, 0, ignoring, f);
  EXPECT_TRUE(scan.estimates.empty());
  fs::remove(dir / "depth" / "000000.png");
  try {
    load_bop_scan(s, 0, ignoring, f);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("000000.png"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(BopScan, VisibilityFiltersEstimatesAndNoiseIsSeededPerImage) {
  const fs::path dir = scratch_dir("visib");
  write_scene(dir, R"({"0": [{"obj_id": 1, "cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [0, 0, 700]},)"
                   R"( {"obj_id": 1, "cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [50, 0, 720]}]})");
  write_text(dir / "scene_gt_info.json", R"({"0": [{"visib_fract": 0.2}, {"visib_fract": 0.9}]})");
  const BopScene s = load_bop_scene(dir.string());
  const Pose f = testing::platform1().sensor.calibration.sensor_pose;
  BopMapping m = one_object_mapping();
  m.min_visible_fraction = 0.5;
  const Scan exact = load_bop_scan(s, 0, m, f);
  EXPECT_EQ(exact.ground_truth.size(), 2u);
  ASSERT_EQ(exact.estimates.size(), 1u);
  EXPECT_DOUBLE_EQ(exact.estimates[0].score, 0.9);
  EXPECT_NEAR(exact.estimates[0].pose.translation().x(), 0.05, 1e-12);

  m.translation_noise_mm = 2.0;
  m.rotation_noise_deg = 1.0;
  const Scan a = load_bop_scan(s, 0, m, f), b = load_bop_scan(s, 0, m, f);
  const double moved = (a.estimates[0].pose.translation() - exact.estimates[0].pose.translation()).norm();
  EXPECT_GT(moved, 1e-5);
  EXPECT_LT(moved, 0.02);  // 2 mm per axis: 10 sigma
  EXPECT_TRUE(a.estimates[0].pose.isApprox(b.estimates[0].pose, 0.0));
  m.noise_seed = 2;
  const Scan c = load_bop_scan(s, 0, m, f);
  EXPECT_FALSE(a.estimates[0].pose.isApprox(c.estimates[0].pose, 1e-12));
  fs::remove_all(dir);
}

TEST(BopScan, WithoutAnyCameraPoseTheMappingMustPlaceTheCamera) {
  const fs::path dir = scratch_dir("nocam");
  write_scene(dir);
  write_text(dir / "scene_camera.json", R"({"0": {"cam_K": [100, 0, 31.5, 0, 100, 23.5, 0, 0, 1], "depth_scale": 0.1}})");
  const BopScene s = load_bop_scene(dir.string());
  const Pose f = testing::platform1().sensor.calibration.sensor_pose;
  try {
    load_bop_scan(s, 0, one_object_mapping(), f);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "base_from_camera");
  }
  BopMapping m = one_object_mapping();
  Pose cam = Pose::Identity();
  cam.translation() = Eigen::Vector3d(0.1, 0.2, 1.0);
  m.base_from_camera = cam;
  const Scan scan = load_bop_scan(s, 0, m, f);
  EXPECT_TRUE(scan.base_from_sensor(f).isApprox(cam, 1e-12));
  fs::remove_all(dir);
}

TEST(BopMapping, RoundTripsAndRejectsBadFilesWithTheKey) {
  const fs::path dir = scratch_dir("mapping");
  BopMapping m = one_object_mapping();
  m.objects[3] = "bent_sheet";
  m.ignore_objects = {7, 8};
  m.min_visible_fraction = 0.25;
  m.translation_noise_mm = 1.5;
  m.rotation_noise_deg = 0.5;
  m.noise_seed = 11;
  m.base_from_world.translation() = Eigen::Vector3d(0.5, 0, 0.1);
  m.models_info = (dir / "models" / "models_info.json").string();
  save_bop_mapping((dir / "m.yaml").string(), m);
  const BopMapping back = load_bop_mapping((dir / "m.yaml").string());
  EXPECT_EQ(back.objects, m.objects);
  EXPECT_EQ(back.ignore_objects, m.ignore_objects);
  EXPECT_DOUBLE_EQ(back.min_visible_fraction, 0.25);
  EXPECT_DOUBLE_EQ(back.translation_noise_mm, 1.5);
  EXPECT_EQ(back.noise_seed, 11u);
  EXPECT_TRUE(back.base_from_world.isApprox(m.base_from_world, 1e-15));
  EXPECT_EQ(fs::path(back.models_info).lexically_normal(), fs::path(m.models_info).lexically_normal());

  write_text(dir / "bad.yaml", "objects: {zero: t_part}\n");
  try {
    load_bop_mapping((dir / "bad.yaml").string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("'zero' is not a BOP object id"), std::string::npos) << e.what();
  }
  write_text(dir / "frac.yaml", "objects: {1: t_part}\nmin_visible_fraction: 1.5\n");
  EXPECT_THROW(load_bop_mapping((dir / "frac.yaml").string()), InputError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace binpick
