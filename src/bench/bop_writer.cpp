#include "binpick/bench/bop_writer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "bench/depth_png.h"
#include "binpick/bench/bop_dataset.h"
#include "binpick/cell/cell.h"
#include "binpick/core/error.h"
#include "binpick/objects/object_model.h"
#include "core/atomic_file.h"

namespace binpick {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json rotation_json(const Eigen::Matrix3d& r) {
  json j = json::array();
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) j.push_back(r(row, col));
  }
  return j;
}

json translation_mm_json(const Eigen::Vector3d& t) { return {t.x() * 1000.0, t.y() * 1000.0, t.z() * 1000.0}; }

void write_models(const std::vector<const ObjectModel*>& types, const fs::path& dir) {
  fs::create_directories(dir);
  json info = json::object();
  for (size_t i = 0; i < types.size(); ++i) {
    const TriangleMesh& mesh = *types[i]->mesh;
    TriangleMesh mm = mesh;
    for (Eigen::Vector3d& v : mm.vertices) v *= 1000.0;
    char name[32];
    std::snprintf(name, sizeof name, "obj_%06zu.ply", i + 1);
    save_mesh_ply(mm, (dir / name).string());
    Eigen::Vector3d lo = mm.vertices.front(), hi = lo;
    double diameter = 0;
    for (const Eigen::Vector3d& a : mm.vertices) {
      lo = lo.cwiseMin(a);
      hi = hi.cwiseMax(a);
      for (const Eigen::Vector3d& b : mm.vertices) diameter = std::max(diameter, (a - b).norm());
    }
    info[std::to_string(i + 1)] = {{"diameter", diameter},      {"min_x", lo.x()},         {"min_y", lo.y()},
                                   {"min_z", lo.z()},           {"size_x", hi.x() - lo.x()}, {"size_y", hi.y() - lo.y()},
                                   {"size_z", hi.z() - lo.z()}};
  }
  write_file_atomically((dir / "models_info.json").string(), info.dump(2) + "\n");
}

}  // namespace

BopExportSummary write_bop_dataset(const Cell& cell, const std::vector<const ObjectModel*>& part_types,
                                   const std::string& out_dir, const BopExportOptions& options) {
  if (!(options.depth_scale_mm > 0)) throw InputError("bop export options", "depth_scale_mm", "must be positive");
  if (!(options.min_visible_fraction >= 0 && options.min_visible_fraction <= 1)) {
    throw InputError("bop export options", "min_visible_fraction", "must be in [0, 1]");
  }
  if (part_types.empty()) throw InputError("bop export options", "part_types", "name at least one object");
  const fs::path root(out_dir);
  const fs::path scene_dir = root / "test" / "000001";
  std::error_code ec;
  fs::create_directories(scene_dir / "depth", ec);
  if (ec) throw InputError(out_dir, "", "cannot create the dataset directory: " + ec.message());

  BopMapping mapping;
  std::map<std::string, int> id_of;
  for (size_t i = 0; i < part_types.size(); ++i) {
    mapping.objects[static_cast<int>(i) + 1] = part_types[i]->name;
    id_of[part_types[i]->name] = static_cast<int>(i) + 1;
  }
  mapping.min_visible_fraction = options.min_visible_fraction;
  mapping.models_info = (root / "models" / "models_info.json").string();
  write_models(part_types, root / "models");

  json cameras = json::object(), gts = json::object(), infos = json::object();
  if (cell.sensor.calibration.mount != SensorMount::Hand) {
    throw InputError(cell.source, "sensor.calibration", "the benchmark data generator simulates a hand-mounted sensor");
  }
  const Pose& flange_from_sensor = cell.sensor.calibration.sensor_pose;
  const double scale = options.depth_scale_mm;
  const double min_visible = options.min_visible_fraction;

  ScanDatasetOptions so = options.scans;
  so.on_scan = [&](int index, SimulatedScan& s, std::vector<EstimateRecord>& records) {
    const PinholeIntrinsics& k = s.intrinsics;
    // The simulator's rays pass through (col + 0.5, row + 0.5) - (cx, cy); OpenCV's pixel
    // centres are at integer coordinates, so its principal point is half a pixel less.
    const double cx = k.cx - 0.5, cy = k.cy - 0.5;
    bench_internal::DepthImage depth;
    depth.width = k.width;
    depth.height = k.height;
    depth.values.assign(s.scan.cloud.points.size(), 0);
    for (size_t i = 0; i < s.scan.cloud.points.size(); ++i) {
      const Eigen::Vector3f& p = s.scan.cloud.points[i];
      if (!p.allFinite()) continue;
      const double units = std::round(static_cast<double>(p.z()) * 1000.0 / scale);
      depth.values[i] = static_cast<std::uint16_t>(std::clamp(units, 1.0, 65535.0));
    }
    char name[32];
    std::snprintf(name, sizeof name, "%06d.png", index);
    bench_internal::write_depth_png((scene_dir / "depth" / name).string(), depth);
    s.scan.cloud = bench_internal::cloud_from_depth(depth, k.fx, k.fy, cx, cy, scale);

    const Pose base_from_camera = s.scan.base_from_flange * flange_from_sensor;
    const Pose camera_from_base = base_from_camera.inverse();
    const std::string key = std::to_string(index);
    cameras[key] = {{"cam_K", {k.fx, 0.0, cx, 0.0, k.fy, cy, 0.0, 0.0, 1.0}},
                    {"depth_scale", scale},
                    {"cam_R_w2c", rotation_json(camera_from_base.linear())},
                    {"cam_t_w2c", translation_mm_json(camera_from_base.translation())}};
    json gt = json::array(), info = json::array();
    std::vector<ObjectPose> estimates;
    records.clear();
    for (size_t i = 0; i < s.scan.ground_truth.size(); ++i) {
      const ObjectPose& truth = s.scan.ground_truth[i];
      const Pose camera_from_model = camera_from_base * truth.base_from_object(base_from_camera);
      gt.push_back({{"obj_id", id_of.at(truth.object)},
                    {"cam_R_m2c", rotation_json(camera_from_model.linear())},
                    {"cam_t_m2c", translation_mm_json(camera_from_model.translation())}});
      const int part = s.ground_truth_ids[i];
      const PartVisibility* v = s.find_visibility(part);
      const double visible = v ? v->visible_fraction() : 0.0;
      info.push_back({{"visib_fract", visible}, {"px_count_visib", v ? v->visible_pixels : 0},
                      {"px_count_all", v ? v->silhouette_pixels : 0}});
      if (visible < min_visible) continue;
      ObjectPose e;
      e.object = truth.object;
      e.frame = PoseFrame::kSensor;
      e.pose = camera_from_model;
      e.score = visible;
      estimates.push_back(e);
      EstimateRecord r;
      r.part_id = part;
      r.visible_fraction = visible;
      r.base_from_estimate = truth.base_from_object(base_from_camera);
      records.push_back(r);
    }
    // In ground-truth order, as the BOP reader gives them (the planner takes the first of
    // equal scores).
    s.scan.estimates = std::move(estimates);
    gts[key] = gt;
    infos[key] = info;
  };

  BopExportSummary summary;
  summary.binpick = write_scan_dataset(cell, part_types, (root / "binpick").string(), so);
  summary.images = static_cast<int>(cameras.size());
  write_file_atomically((scene_dir / "scene_camera.json").string(), cameras.dump(1) + "\n");
  write_file_atomically((scene_dir / "scene_gt.json").string(), gts.dump(1) + "\n");
  write_file_atomically((scene_dir / "scene_gt_info.json").string(), infos.dump(1) + "\n");
  summary.mapping_file = (root / "binpick_mapping.yaml").string();
  save_bop_mapping(summary.mapping_file, mapping);
  return summary;
}

}  // namespace binpick
