#include "binpick/scene/scan.h"

#include <filesystem>

#include "binpick/core/error.h"
#include "core/atomic_file.h"
#include "core/yaml_reader.h"

namespace binpick {
namespace {

namespace fs = std::filesystem;

std::vector<ObjectPose> read_object_poses(const yaml::Node& list, bool with_score, std::vector<std::string>* warnings) {
  std::vector<ObjectPose> poses;
  if (list.raw().IsNull()) return poses;  // "estimates:" with nothing after it
  for (size_t i = 0; i < list.size(); ++i) {
    const yaml::Node item = list.at(i);
    ObjectPose p;
    p.object = item["object"].str();
    if (p.object.empty()) item["object"].fail("object name is empty");
    const bool in_base = item.has("base_from_object");
    const bool in_sensor = item.has("sensor_from_object");
    if (in_base == in_sensor) {
      item.fail(in_base ? "give either base_from_object or sensor_from_object, not both"
                        : "missing key 'base_from_object' (or 'sensor_from_object')");
    }
    p.frame = in_base ? PoseFrame::kBase : PoseFrame::kSensor;
    p.pose = item[in_base ? "base_from_object" : "sensor_from_object"].pose(warnings);
    if (with_score) p.score = item["score"].num();
    poses.push_back(p);
  }
  return poses;
}

void emit_object_poses(YAML::Emitter& out, const std::vector<ObjectPose>& poses, bool with_score) {
  out << YAML::BeginSeq;
  for (const ObjectPose& p : poses) {
    out << YAML::BeginMap << YAML::Key << "object" << YAML::Value << p.object;
    out << YAML::Key << (p.frame == PoseFrame::kBase ? "base_from_object" : "sensor_from_object") << YAML::Value;
    yaml::emit_pose(out, p.pose);
    if (with_score) out << YAML::Key << "score" << YAML::Value << p.score;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
}

PointCloud read_scan_cloud(const std::string& path, const std::string& name, const yaml::Node* key) {
  PointCloud cloud;
  try {
    cloud = read_point_cloud(path);
  } catch (const InputError& e) {
    if (!key) throw;
    key->fail("cannot read '" + name + "': " + e.problem());
  }
  if (cloud.finite_count() == 0) {
    const std::string problem = "point cloud '" + name + "' has no finite points (" +
                                std::to_string(cloud.points.size()) + " points, all NaN or none)";
    if (!key) throw InputError(path, "", problem);
    key->fail(problem);
  }
  return cloud;
}

}  // namespace

Scan scan_from_files(const std::string& cloud_path, const Pose& base_from_flange, const std::string& estimates_path) {
  Scan scan;
  if (!base_from_flange.matrix().allFinite()) throw InputError("scan", "base_from_flange", "pose is not finite");
  scan.base_from_flange = base_from_flange;
  if (!cloud_path.empty()) {
    scan.cloud_file = cloud_path;
    scan.cloud = read_scan_cloud(cloud_path, cloud_path, nullptr);
  } else {
    scan.cloud_file.clear();
  }
  if (!estimates_path.empty()) {
    const yaml::Node root = yaml::Node::load_file(estimates_path);
    scan.estimates = read_object_poses(root["estimates"], /*with_score=*/true, &scan.warnings);
    if (const auto gt = root.optional("ground_truth")) {
      scan.ground_truth = read_object_poses(*gt, /*with_score=*/false, &scan.warnings);
    }
    root.check_keys();
  }
  return scan;
}

Scan load_scan(const std::string& dir) {
  std::error_code ec;
  if (fs::is_regular_file(dir, ec)) {
    throw InputError(dir, "", "is a file, expected a scan directory holding scan.yaml and its cloud");
  }
  const std::string yaml_path = (fs::path(dir) / "scan.yaml").string();
  const yaml::Node root = yaml::Node::load_file(yaml_path);
  Scan scan;
  const yaml::Node cloud_key = root["cloud"];
  scan.cloud_file = cloud_key.str();
  if (scan.cloud_file.empty()) cloud_key.fail("cloud file name is empty");
  scan.base_from_flange = root["base_from_flange"].pose(&scan.warnings);
  scan.estimates = read_object_poses(root["estimates"], /*with_score=*/true, &scan.warnings);
  if (const auto gt = root.optional("ground_truth")) {
    scan.ground_truth = read_object_poses(*gt, /*with_score=*/false, &scan.warnings);
  }

  scan.cloud = read_scan_cloud((fs::path(dir) / scan.cloud_file).string(), scan.cloud_file, &cloud_key);
  root.check_keys();
  return scan;
}

void save_scan(const std::string& dir, const Scan& scan, CloudEncoding encoding) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir, "", "cannot create directory: " + ec.message());
  if (scan.cloud_file.empty() || fs::path(scan.cloud_file).has_parent_path()) {
    throw InputError(dir, "cloud", "cloud file name must be a plain file name, got '" + scan.cloud_file + "'");
  }
  write_point_cloud((fs::path(dir) / scan.cloud_file).string(), scan.cloud, encoding);

  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  out << YAML::Key << "cloud" << YAML::Value << scan.cloud_file;
  out << YAML::Key << "base_from_flange" << YAML::Value;
  yaml::emit_pose(out, scan.base_from_flange);
  out << YAML::Key << "estimates" << YAML::Value;
  emit_object_poses(out, scan.estimates, /*with_score=*/true);
  if (!scan.ground_truth.empty()) {
    out << YAML::Key << "ground_truth" << YAML::Value;
    emit_object_poses(out, scan.ground_truth, /*with_score=*/false);
  }
  out << YAML::EndMap;
  write_file_atomically((fs::path(dir) / "scan.yaml").string(), std::string(out.c_str()) + "\n");
}

}  // namespace binpick
