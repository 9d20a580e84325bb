#include "binpick/grasping/pick_scene.h"

#include <algorithm>
#include <chrono>
#include <cstdio>

namespace binpick {

ScanCheck check_scan(const Cell& cell, const PointCloud& cloud, const Pose& base_from_sensor, const BinMap& map) {
  ScanCheck c;
  const double near = cell.sensor.min_range * 0.9, far = cell.sensor.max_range * 1.1;
  const bool has_range = cell.sensor.max_range > 0;
  // The bin's box in its own frame: the inner volume, the walls, and a rim above it
  // as high as the bin is deep (parts sticking out of a full bin).
  const Pose bin_from_sensor = cell.bin.base_from_bin.inverse() * base_from_sensor;
  const Eigen::Vector3d half(cell.bin.inner_size.x() / 2 + cell.bin.wall_thickness,
                             cell.bin.inner_size.y() / 2 + cell.bin.wall_thickness, 0);
  const double z_lo = -cell.bin.floor_thickness, z_hi = 2 * cell.bin.inner_size.z();
  const Eigen::Matrix3f R = bin_from_sensor.linear().cast<float>();
  const Eigen::Vector3f t = bin_from_sensor.translation().cast<float>();
  const Eigen::Vector3f lo(-static_cast<float>(half.x()), -static_cast<float>(half.y()), static_cast<float>(z_lo));
  const Eigen::Vector3f hi(static_cast<float>(half.x()), static_cast<float>(half.y()), static_cast<float>(z_hi));
  for (const Eigen::Vector3f& p : cloud.points) {
    if (!p.allFinite()) continue;
    ++c.finite_points;
    if (has_range && !(p.z() >= near && p.z() <= far)) continue;
    ++c.in_range;
    const Eigen::Vector3f b = R * p + t;
    if ((b.array() >= lo.array()).all() && (b.array() <= hi.array()).all()) ++c.in_bin;
  }
  // The median range names the likely cause of a refusal; a scan that passes needs none.
  auto median_range = [&] {
    std::vector<float> ranges;
    ranges.reserve(c.finite_points);
    for (const Eigen::Vector3f& p : cloud.points) {
      if (p.allFinite()) ranges.push_back(p.z());
    }
    std::nth_element(ranges.begin(), ranges.begin() + static_cast<long>(ranges.size() / 2), ranges.end());
    return static_cast<double>(ranges[ranges.size() / 2]);
  };
  char buf[400];
  if (c.finite_points == 0) {
    c.verdict = ScanCheck::Verdict::kNoPointsInBin;
    c.problem = "the cloud has no finite point";
    return c;
  }
  if (2 * c.in_range < c.finite_points) {
    c.median_range_m = median_range();
    const double share = 100.0 * static_cast<double>(c.in_range) / static_cast<double>(c.finite_points);
    const char* cause = c.median_range_m > 50 * far     ? "the cloud looks like millimetres: binpick reads metres"
                        : c.median_range_m < 0          ? "the points lie behind the sensor: check the cloud's frame"
                        : c.median_range_m < near / 50  ? "the cloud looks scaled down (kilometres? a depth scale?)"
                                                        : "check the cloud's units and frame, and the cell's sensor.range";
    std::snprintf(buf, sizeof buf,
                  "only %.1f %% of the cloud's %zu finite points lie in the sensor's working range [%.3g, %.3g] m "
                  "(median range %.4g m): %s",
                  share, c.finite_points, cell.sensor.min_range, cell.sensor.max_range, c.median_range_m, cause);
    c.verdict = ScanCheck::Verdict::kOutOfRange;
    c.problem = buf;
    return c;
  }
  if (map.status() == BinMapStatus::kNoPointsInBin || c.in_bin == 0) {
    std::snprintf(buf, sizeof buf,
                  "no point of the cloud lies in the bin (%zu points in the working range): check the scan's "
                  "base_from_flange, the calibration's flange_from_sensor and the bin's pose in the cell file",
                  c.in_range);
    c.verdict = ScanCheck::Verdict::kNoPointsInBin;
    c.problem = buf;
    return c;
  }
  if (5 * c.in_bin < c.in_range) {
    std::snprintf(buf, sizeof buf,
                  "only %.1f %% of the points in the working range lie in the bin's box: is the scan taken from the "
                  "cell's scan pose, and the calibration current?",
                  100.0 * static_cast<double>(c.in_bin) / static_cast<double>(c.in_range));
    c.warnings.push_back(buf);
  }
  return c;
}

namespace {

Pose base_from_sensor_of(const Cell& cell, const Scan& scan) {
  return cell.sensor.calibration.mount == SensorMount::Hand ? scan.base_from_sensor(cell.sensor.calibration.sensor_pose)
                                                            : cell.sensor.calibration.sensor_pose;
}

}  // namespace

PickScene make_pick_scene(const Cell& cell, const Scan& scan, const BinMap& map) {
  const auto t0 = std::chrono::steady_clock::now();
  const Pose base_from_sensor = base_from_sensor_of(cell, scan);
  ScanCheck check;
  if (map.occupied_voxel_count() == 0) {
    check.verdict = ScanCheck::Verdict::kNoPointsInBin;
    check.problem = "the map has no occupied voxel in the bin's volume: nothing to pick";
  }
  CollisionWorld world(cell.bin, cell.static_geometry, map);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return PickScene{base_from_sensor, map, std::move(world), ms, std::move(check)};
}

PickScene make_pick_scene(const Cell& cell, const Scan& scan, const BinMapOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const Pose base_from_sensor = base_from_sensor_of(cell, scan);
  BinMap map = BinMap::build(scan.cloud, base_from_sensor, cell.bin, options);
  ScanCheck check = check_scan(cell, scan.cloud, base_from_sensor, map);
  CollisionWorld world(cell.bin, cell.static_geometry, map);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return PickScene{base_from_sensor, std::move(map), std::move(world), ms, std::move(check)};
}

}  // namespace binpick
