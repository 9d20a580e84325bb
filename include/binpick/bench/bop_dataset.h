// BOP datasets (the standard format of 6D object pose benchmarks, used by bin-picking
// sets such as ITODD, XYZ-IBD and IPD; layout of the bop_toolkit documentation) read as
// binpick scans, and written by the benchmark-data generator.
//
// A BOP scene directory holds
//   scene_camera.json   per image id: cam_K (3x3, row-major, pixels), depth_scale (depth in
//                       mm = PNG value x depth_scale), optional cam_R_w2c (3x3) and
//                       cam_t_w2c (mm): the world-to-camera transform;
//   scene_gt.json       per image id: [{obj_id, cam_R_m2c (3x3, row-major), cam_t_m2c (mm)}];
//   scene_gt_info.json  optional, per image id, same order: [{visib_fract, ...}];
//   depth/IIIIII.png    16-bit greyscale depth, OpenCV camera (z forward, x right, y down,
//                       the centre of pixel (u, v) at image coordinates (u, v)).
// Models (PLY in mm) and models_info.json (per obj_id: diameter, min_x.., size_x..) sit in
// the dataset's models/ directory.
//
// A mapping file (YAML) says what binpick needs and BOP does not:
//   objects: {1: t_part}          # BOP obj_id -> binpick object (object.yaml name)
//   ignore_objects: [7]           # ids in the scenes that are not picked (else: skipped)
//   base_from_world: {xyz: [...], quat_wxyz: [...]}   # with cam_R_w2c / cam_t_w2c
//   base_from_camera: {xyz: [...], quat_wxyz: [...]}  # for images without them
//   min_visible_fraction: 0.5     # estimates need this visib_fract (scene_gt_info.json)
//   estimate_noise: {translation_mm: 1.0, rotation_deg: 0.5, seed: 1}   # optional
//   models_info: ../models/models_info.json   # optional, relative to the mapping file
// Each image becomes a Scan: the depth back-projected with cam_K into an organised cloud
// in the camera (= sensor) frame, in metres; the ground-truth poses as ground truth; the
// ground-truth poses of mapped objects that are visible enough as the pose estimates
// (score = visib_fract, or 1 without scene_gt_info.json), perturbed by the stated noise
// (seeded per image, so a dataset reads the same every time). base_from_flange is chosen
// so that base_from_flange * flange_from_sensor of the cell is the camera pose.
//
//   BopMapping m = load_bop_mapping("ipd/binpick_mapping.yaml");
//   BopScene s = load_bop_scene("ipd/test/000001");
//   Scan scan = load_bop_scan(s, s.image_ids[0], m, cell.calibration.flange_from_sensor);
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "binpick/core/pose.h"
#include "binpick/scene/scan.h"

namespace binpick {

struct BopMapping {
  std::string source;                    // the mapping file
  std::map<int, std::string> objects;    // obj_id -> binpick object name
  std::set<int> ignore_objects;
  Pose base_from_world = Pose::Identity();
  std::optional<Pose> base_from_camera;
  double min_visible_fraction = 0.0;
  double translation_noise_mm = 0, rotation_noise_deg = 0;
  std::uint64_t noise_seed = 1;
  std::string models_info;               // path to models_info.json, or empty
};

// Throws InputError naming the file and key (no objects, an id below 1, a pose that is not
// a pose, a fraction outside [0, 1], negative noise).
BopMapping load_bop_mapping(const std::string& path);
void save_bop_mapping(const std::string& path, const BopMapping& mapping);

struct BopGroundTruth {
  int obj_id = 0;
  Pose camera_from_model = Pose::Identity();  // metres
  double visible_fraction = -1;               // -1: no scene_gt_info.json
};

struct BopImage {
  int id = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  double depth_scale = 1;                       // mm per PNG unit
  std::optional<Pose> camera_from_world;        // metres
  std::vector<BopGroundTruth> ground_truth;
};

struct BopScene {
  std::string dir;
  std::vector<int> image_ids;                   // usable images, ascending
  std::map<int, BopImage> images;
  // Images that cannot be used, with the reason (an id in one file and not the other,
  // a malformed entry); the run goes on without them.
  std::vector<std::pair<int, std::string>> skipped;
};

// Reads the scene's JSON files. Throws InputError naming the file and key when a file is
// missing or not JSON, or when nothing in it is usable; problems of single images are
// collected in `skipped` instead.
BopScene load_bop_scene(const std::string& dir);

// The path of an image's depth PNG.
std::string bop_depth_path(const BopScene& scene, int image_id);

// One image as a scan. Throws InputError naming the file and key: missing or wrong-bit-depth
// depth PNG, a depth image whose size disagrees with cam_K's principal point, an obj_id
// the mapping neither maps nor ignores, no camera pose at all.
Scan load_bop_scan(const BopScene& scene, int image_id, const BopMapping& mapping, const Pose& flange_from_sensor);

// models_info.json: obj_id -> model size (x, y, z extents) in metres. Throws InputError.
std::map<int, Eigen::Vector3d> load_bop_model_sizes(const std::string& path);

}  // namespace binpick
