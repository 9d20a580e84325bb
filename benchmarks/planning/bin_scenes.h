// Seeded bin scenes for the planning benchmark: T-parts dropped at random flat or tilted
// poses in platform 1's bin (kept apart by their bounding circles, lowest point on the
// floor), seen as points on their surfaces; the pose estimates are the placed poses with
// random scores. Every third scene also has a bar across the bin above the parts (a
// fixture or a sensor bracket), so that some straight transfers are blocked.
#pragma once

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <random>
#include <vector>

#include "binpick/grasping/pick_scene.h"
#include "grasping/scene_util.h"

namespace binpick::bench {

struct BinScene {
  std::uint64_t seed = 0;
  PickScene scene;
  std::vector<ObjectPose> estimates;
  std::vector<PlacedShape> obstacles;
};

inline BinScene make_bin_scene(const Cell& cell, const ObjectModel& part, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Eigen::Vector3d lo = part.mesh_min(), hi = part.mesh_max();
  const double radius = 0.5 * std::hypot(hi.x() - lo.x(), hi.y() - lo.y());
  const Eigen::Vector3d half = cell.bin.inner_size / 2;
  const int count = 3 + static_cast<int>(unit(rng) * 6);  // 3..8 parts
  std::vector<Eigen::Vector2d> centres;
  std::vector<Eigen::Vector3f> points;
  std::vector<ObjectPose> estimates;
  std::vector<PlacedShape> obstacles;
  for (int attempt = 0; attempt < 200 && static_cast<int>(centres.size()) < count; ++attempt) {
    const Eigen::Vector2d c((2 * unit(rng) - 1) * (half.x() - radius), (2 * unit(rng) - 1) * (half.y() - radius));
    bool apart = true;
    for (const auto& o : centres) apart = apart && (o - c).norm() > 2 * radius;
    if (!apart) continue;
    centres.push_back(c);
    // Yaw, an optional tilt up to 25 degrees about a random horizontal axis, upside down
    // one time in four.
    Eigen::Matrix3d r = Eigen::AngleAxisd(2 * M_PI * unit(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    if (unit(rng) < 0.5) {
      const double axis = 2 * M_PI * unit(rng);
      r = Eigen::AngleAxisd(25.0 * M_PI / 180 * unit(rng), Eigen::Vector3d(std::cos(axis), std::sin(axis), 0)).toRotationMatrix() * r;
    }
    if (unit(rng) < 0.25) r = r * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
    double lowest = 1e9;
    for (const auto& v : part.mesh->vertices) lowest = std::min(lowest, (r * v).z());
    Pose bin_from_object = Pose::Identity();
    bin_from_object.linear() = r;
    bin_from_object.translation() = Eigen::Vector3d(c.x(), c.y(), -lowest);
    const Pose base_from_object = cell.bin.base_from_bin * bin_from_object;
    testing::add_surface_points(*part.mesh, base_from_object, 0.003, &points);
    estimates.push_back({part.name, PoseFrame::kBase, base_from_object, 0.5 + 0.5 * unit(rng)});
  }
  if (seed % 3 == 0) {
    // A bar along the bin's y axis, 0.25-0.35 m above the floor, at a random x.
    Pose bin_from_bar = Pose::Identity();
    bin_from_bar.translation() = Eigen::Vector3d((2 * unit(rng) - 1) * 0.08, 0, 0.25 + 0.1 * unit(rng));
    obstacles.push_back({"bar", Box{Eigen::Vector3d(0.04, 0.5, 0.04)}, cell.bin.base_from_bin * bin_from_bar});
  }
  std::vector<PlacedShape> statics = cell.static_geometry;
  statics.insert(statics.end(), obstacles.begin(), obstacles.end());
  BinMap map = testing::map_from_points(cell.bin, points);
  CollisionWorld world(cell.bin, statics, map);
  return BinScene{seed, PickScene{Pose::Identity(), std::move(map), std::move(world), 0.0, {}}, std::move(estimates),
                  std::move(obstacles)};
}

// The q-quantile of `v` (linear between order statistics; 0 for none).
inline double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t i = static_cast<size_t>(pos);
  return i + 1 < v.size() ? v[i] + (pos - static_cast<double>(i)) * (v[i + 1] - v[i]) : v[i];
}

// main() of a scene benchmark: takes --scenes=N into *scene_count, runs the Google
// Benchmark registrations with the other arguments, then `summary`.
inline int run_scene_benchmarks(int argc, char** argv, int* scene_count, void (*summary)()) {
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--scenes=", 9) == 0) {
      *scene_count = std::max(1, std::atoi(argv[i] + 9));
    } else {
      args.push_back(argv[i]);
    }
  }
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  benchmark::RunSpecifiedBenchmarks();
  summary();
  return 0;
}

}  // namespace binpick::bench
