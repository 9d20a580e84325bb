// Shared by the scene tests: a scratch directory per test, a standard bin, box meshes and grid scans.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <cmath>
#include <memory>

#include "binpick/core/shapes.h"
#include "support/scratch.h"
#include "binpick/scene/point_cloud.h"

namespace binpick::testing {

inline void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// A 40 x 30 x 20 cm bin, rotated and shifted in the base frame so that frame mix-ups show.
inline BinGeometry test_bin() {
  BinGeometry bin;
  bin.base_from_bin = Pose::Identity();
  bin.base_from_bin.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  bin.base_from_bin.translation() = Eigen::Vector3d(0.7, -0.2, 0.25);
  bin.inner_size = Eigen::Vector3d(0.4, 0.3, 0.2);
  bin.wall_thickness = 0.01;
  bin.floor_thickness = 0.01;
  return bin;
}

// A closed box mesh centred on its frame, triangles wound outwards.
inline std::shared_ptr<TriangleMesh> box_mesh(const Eigen::Vector3d& size) {
  auto m = std::make_shared<TriangleMesh>();
  for (int i = 0; i < 8; ++i) {
    m->vertices.emplace_back((i & 1 ? 0.5 : -0.5) * size.x(), (i & 2 ? 0.5 : -0.5) * size.y(), (i & 4 ? 0.5 : -0.5) * size.z());
  }
  m->triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                  {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

// A scan of flat tops as a sensor straight above the bin sees them: a regular grid of
// points (spacing `step`) in the bin frame at height height_at(x, y) (NaN: no return),
// mapped to the sensor frame of `base_from_sensor`.
template <class HeightAt>
PointCloud grid_scan(const BinGeometry& bin, const Pose& base_from_sensor, double step, HeightAt height_at) {
  PointCloud cloud;
  const Pose sensor_from_bin = base_from_sensor.inverse() * bin.base_from_bin;
  const int nx = static_cast<int>(bin.inner_size.x() / step), ny = static_cast<int>(bin.inner_size.y() / step);
  cloud.width = nx;
  cloud.height = ny;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const double x = -bin.inner_size.x() / 2 + (i + 0.5) * step, y = -bin.inner_size.y() / 2 + (j + 0.5) * step;
      const double z = height_at(x, y);
      cloud.points.push_back(std::isfinite(z) ? Eigen::Vector3f((sensor_from_bin * Eigen::Vector3d(x, y, z)).cast<float>())
                                              : Eigen::Vector3f::Constant(std::nanf("")));
    }
  }
  return cloud;
}

}  // namespace binpick::testing
