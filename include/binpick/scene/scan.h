// A recorded scan: the sensor's point cloud, the flange pose at capture and the pose
// estimates of the sensor's own pose estimation (Ellekilde et al., step S1 gives p).
//
// On disk a scan is a directory with scan.yaml and the cloud file (README, "Scans"):
//   cloud: cloud.pcd              # points in the sensor frame, metres
//   base_from_flange: {xyz: [x, y, z], quat_wxyz: [w, x, y, z]}
//   estimates:                    # may be empty
//     - object: t_part
//       base_from_object: {xyz: [...], quat_wxyz: [...]}   # or sensor_from_object
//       score: 0.93
//   ground_truth:                 # optional, as estimates without score
//     - object: t_part
//       sensor_from_object: {xyz: [...], quat_wxyz: [...]}
//
// The cloud maps to the base with the cell's calibration:
//   base_from_sensor = base_from_flange * flange_from_sensor.
//
//   Scan scan = load_scan("scans/0001");
//   Pose base_from_sensor = scan.base_from_sensor(calibration.flange_from_sensor);
#pragma once

#include <string>
#include <vector>

#include "binpick/core/pose.h"
#include "binpick/scene/point_cloud.h"

namespace binpick {

// The frame an object pose was given in.
enum class PoseFrame { kBase, kSensor };

struct ObjectPose {
  std::string object;
  PoseFrame frame = PoseFrame::kBase;
  Pose pose = Pose::Identity();  // base_from_object or sensor_from_object, per `frame`
  double score = 1.0;            // estimates only; ground truth keeps 1

  Pose base_from_object(const Pose& base_from_sensor) const {
    return frame == PoseFrame::kBase ? pose : base_from_sensor * pose;
  }
};

struct Scan {
  std::string cloud_file = "cloud.pcd";  // relative to the scan directory
  PointCloud cloud;                      // sensor frame
  Pose base_from_flange = Pose::Identity();
  std::vector<ObjectPose> estimates;
  std::vector<ObjectPose> ground_truth;
  std::vector<std::string> warnings;  // e.g. quaternions that had to be normalised

  Pose base_from_sensor(const Pose& flange_from_sensor) const { return base_from_flange * flange_from_sensor; }
};

// Reads dir/scan.yaml and its cloud. Throws InputError naming scan.yaml and the key
// (missing keys, NaN or non-unit poses, both or neither of base_from_object and
// sensor_from_object, an unreadable cloud, a cloud without finite points), or naming
// `dir` when it is a file rather than a directory.
Scan load_scan(const std::string& dir);

// A scan from loose files, without a scan directory: a cloud (PCD or PLY, sensor frame;
// empty `cloud_path`: no cloud, for a scene from a map file), the flange pose at
// capture, and a YAML file of estimates (`estimates:` and optionally `ground_truth:`, as
// in scan.yaml; empty path: none). Throws InputError naming the file and key.
Scan scan_from_files(const std::string& cloud_path, const Pose& base_from_flange, const std::string& estimates_path = "");

// Writes dir/scan.yaml and dir/<scan.cloud_file>; creates the directory.
void save_scan(const std::string& dir, const Scan& scan, CloudEncoding encoding = CloudEncoding::kBinary);

}  // namespace binpick
