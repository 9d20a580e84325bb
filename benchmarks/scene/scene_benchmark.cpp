// Scene benchmarks (issue 3 targets, one core):
//  - BM_BinMapBuild: a 640x480 organised scan of a filled bin to the bin map, <= 30 ms
//    median; BM_OctomapInsertPointCloud* is octomap's own insertPointCloud (a ray per
//    point, free space carved) on the same cloud, the baseline of the same run.
//  - BM_CollisionCheckState: one robot + tool state (11 boxes and cylinders in and above
//    the bin) against walls and bin map, <= 30 us median; /1 sends every shape to FCL.
//  - BM_TargetClearing: the map without one part, once per pick; /1 in a window around
//    the part's lift only.
// Run with --benchmark_repetitions=N --benchmark_report_aggregates_only=true for medians.
#include <benchmark/benchmark.h>
#include <malloc.h>
#include <octomap/OcTree.h>

#include <random>

#include "binpick/scene/bin_map.h"
#include "binpick/scene/collision_world.h"
#include "binpick/scene/synthetic_bin.h"

namespace {

using namespace binpick;

struct Scene {
  BinGeometry bin;
  Pose base_from_sensor;
  SyntheticBinScan scan;
};

const Scene& filled_bin() {
  static const Scene scene = [] {
    Scene s;
    s.bin.base_from_bin = Pose::Identity();
    s.bin.base_from_bin.translation() = Eigen::Vector3d(0.8, 0.1, 0.3);
    s.bin.base_from_bin.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    s.bin.inner_size = Eigen::Vector3d(0.6, 0.4, 0.25);
    s.base_from_sensor = sensor_above_bin(s.bin, 0.75);
    SyntheticBinOptions o;
    o.box_count = 90;
    o.noise_sigma = 0.0005;
    o.dropout = 0.01;
    o.seed = 42;
    s.scan = make_synthetic_bin_scan(s.bin, s.base_from_sensor, o);
    return s;
  }();
  return scene;
}

// range(0) = 0: glibc's default heap; 1: a heap that keeps freed memory (trim and mmap
// thresholds raised, as a long-running planner process may configure with mallopt or
// MALLOC_TRIM_THRESHOLD_). Each build allocates ~10^5 octree nodes and frees the previous
// map's; when glibc hands those pages back to the kernel, the next build pays the page
// faults again, which is expensive on a virtual machine. Whether it does depends on
// glibc's dynamic thresholds, hence both variants.
void BM_BinMapBuild(benchmark::State& state) {
  const Scene& s = filled_bin();
  if (state.range(0) == 1) {
    mallopt(M_MMAP_THRESHOLD, 64 << 20);
    mallopt(M_TRIM_THRESHOLD, 512 << 20);
  }
  size_t voxels = 0;
  for (auto _ : state) {
    BinMap map = BinMap::build(s.scan.cloud_in_sensor, s.base_from_sensor, s.bin);
    voxels = map.occupied_voxel_count();  // the octree is written on first use, not here
    benchmark::DoNotOptimize(voxels);
  }
  if (state.range(0) == 1) {  // back to glibc's initial values
    mallopt(M_MMAP_THRESHOLD, 128 << 10);
    mallopt(M_TRIM_THRESHOLD, 128 << 10);
  }
  const BinMap map = BinMap::build(s.scan.cloud_in_sensor, s.base_from_sensor, s.bin);
  state.counters["points"] = static_cast<double>(map.stats().finite_points);
  state.counters["in_bin"] = static_cast<double>(map.stats().points_in_volume);
  state.counters["voxels"] = static_cast<double>(map.stats().occupied_voxels);
  state.counters["leaves"] = static_cast<double>(map.stats().octree_leaves);
}
BENCHMARK(BM_BinMapBuild)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// octomap's insertPointCloud on the finite points, in the same bin frame as the map;
// range(0) = 1 keeps only the points in the map's cropped volume (a fairer baseline).
void BM_OctomapInsertPointCloud(benchmark::State& state) {
  const Scene& s = filled_bin();
  const Pose bin_from_sensor = s.bin.base_from_bin.inverse() * s.base_from_sensor;
  const BinMapOptions options;
  const Eigen::Vector3d hi(0.3 + s.bin.wall_thickness + options.margin, 0.2 + s.bin.wall_thickness + options.margin,
                           0.25 + options.height_above_rim);
  const Eigen::Vector3d lo(-hi.x(), -hi.y(), -(s.bin.floor_thickness + options.margin));
  octomap::Pointcloud cloud;
  for (const auto& p : s.scan.cloud_in_sensor.points) {
    if (!p.allFinite()) continue;
    const Eigen::Vector3d q = bin_from_sensor * p.cast<double>();
    if (state.range(0) == 1 && ((q.array() < lo.array()).any() || (q.array() > hi.array()).any())) continue;
    cloud.push_back(static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z()));
  }
  const Eigen::Vector3d o = bin_from_sensor.translation();
  for (auto _ : state) {
    octomap::OcTree tree(options.resolution);
    tree.insertPointCloud(cloud, octomap::point3d(o.x(), o.y(), o.z()));
    benchmark::DoNotOptimize(tree.size());
  }
  state.counters["points"] = static_cast<double>(cloud.size());
}
BENCHMARK(BM_OctomapInsertPointCloud)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);

// A closed ellipsoid mesh (8 x 5 x 3 cm, 2000 triangles), the size of a small part.
TriangleMesh part_mesh() {
  TriangleMesh m;
  const int stacks = 25, slices = 40;
  m.vertices.emplace_back(0, 0, 0.015);
  for (int i = 1; i < stacks; ++i) {
    const double theta = M_PI * i / stacks;
    for (int j = 0; j < slices; ++j) {
      const double phi = 2 * M_PI * j / slices;
      m.vertices.emplace_back(0.04 * std::sin(theta) * std::cos(phi), 0.025 * std::sin(theta) * std::sin(phi),
                              0.015 * std::cos(theta));
    }
  }
  m.vertices.emplace_back(0, 0, -0.015);
  const int last = static_cast<int>(m.vertices.size()) - 1;
  auto ring = [&](int i, int j) { return 1 + (i - 1) * slices + (j % slices); };
  for (int j = 0; j < slices; ++j) {
    m.triangles.emplace_back(0, ring(1, j), ring(1, j + 1));
    m.triangles.emplace_back(last, ring(stacks - 1, j + 1), ring(stacks - 1, j));
    for (int i = 1; i + 1 < stacks; ++i) {
      m.triangles.emplace_back(ring(i, j), ring(i + 1, j), ring(i + 1, j + 1));
      m.triangles.emplace_back(ring(i, j), ring(i + 1, j + 1), ring(i, j + 1));
    }
  }
  return m;
}

// Target clearing once per pick: the map without one part (mesh + 3 mm padding).
// /1: the copy in a window around the part's 10 cm lift only, as each estimate's way out
// is checked (PickPlanner; the ratio to /0 is the window's gain).
void BM_TargetClearing(benchmark::State& state) {
  const Scene& s = filled_bin();
  const BinMap map = BinMap::build(s.scan.cloud_in_sensor, s.base_from_sensor, s.bin);
  const TriangleMesh mesh = part_mesh();
  const Pose base_from_part = s.scan.boxes_in_base.front().parent_from_shape;
  Eigen::AlignedBox3d lift;
  const Pose bin_from_part = s.bin.base_from_bin.inverse() * base_from_part;
  for (const Eigen::Vector3d& v : mesh.vertices) {
    lift.extend(bin_from_part * v);
    lift.extend(bin_from_part * v + s.bin.base_from_bin.linear().transpose() * Eigen::Vector3d(0, 0, 0.1));
  }
  const bool window = state.range(0) == 1;
  size_t removed = 0;
  for (auto _ : state) {
    const BinMap cleared = window ? map.without_object(mesh, base_from_part, 0.003, lift)
                                  : map.without_object(mesh, base_from_part, 0.003);
    removed = cleared.occupied_voxel_count();
    benchmark::DoNotOptimize(removed);
  }
  state.counters["triangles"] = static_cast<double>(mesh.triangles.size());
  state.counters["kept_voxels"] = static_cast<double>(removed);
}
BENCHMARK(BM_TargetClearing)->ArgName("window")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// An arm of six links hanging from above the bin down to a tool of five shapes.
std::vector<Body> robot_and_tool() {
  auto cyl = [](const std::string& n, double r, double l) { return Body{n, {{n, Cylinder{r, l}, Pose::Identity()}}}; };
  std::vector<Body> bodies = {cyl("link1", 0.09, 0.30), cyl("link2", 0.07, 0.45), cyl("link3", 0.06, 0.40),
                              cyl("link4", 0.05, 0.25), cyl("link5", 0.045, 0.12)};
  bodies.push_back(Body{"link6", {{"flange", Box{Eigen::Vector3d(0.08, 0.08, 0.03)}, Pose::Identity()}}});
  Body tool{"tool", {}};
  auto add = [&](const std::string& n, Shape shape, double z) {
    Pose p = Pose::Identity();
    p.translation().z() = z;
    tool.shapes.push_back({n, shape, p});
  };
  add("tool_body", Box{Eigen::Vector3d(0.06, 0.10, 0.05)}, 0.025);
  add("finger_a", Box{Eigen::Vector3d(0.01, 0.02, 0.06)}, 0.08);
  add("finger_b", Box{Eigen::Vector3d(0.01, 0.02, 0.06)}, 0.08);
  add("sensor", Box{Eigen::Vector3d(0.05, 0.12, 0.04)}, 0.02);
  add("hose", Cylinder{0.01, 0.1}, 0.05);
  tool.shapes[1].parent_from_shape.translation().x() = 0.02;
  tool.shapes[2].parent_from_shape.translation().x() = -0.02;
  tool.shapes[3].parent_from_shape.translation().y() = 0.09;
  tool.shapes[4].parent_from_shape.translation().y() = -0.06;
  bodies.push_back(tool);
  return bodies;
}

// Random states: the tool tip over the bin, pointing down, between 2 cm below and 15 cm
// above the local pile surface; the links stacked above it.
std::vector<std::vector<Pose>> random_states(const BinMap& map, const BinGeometry& bin, size_t count) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<std::vector<Pose>> states;
  const Eigen::AlignedBox3d bounds = map.occupied_bounds_in_bin();
  while (states.size() < count) {
    const double x = (u(rng) - 0.5) * 0.5, y = (u(rng) - 0.5) * 0.3;
    double surface = 0;
    for (double z = bounds.max().z(); z > 0; z -= map.resolution()) {
      if (map.is_occupied(bin.base_from_bin * Eigen::Vector3d(x, y, z))) {
        surface = z;
        break;
      }
    }
    const double tip_z = surface + (u(rng) * 0.17 - 0.02);
    const Eigen::Matrix3d down = (Eigen::AngleAxisd(u(rng) * 6.28, Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(M_PI + 0.3 * (u(rng) - 0.5), Eigen::Vector3d::UnitX()))
                                     .toRotationMatrix();
    // Tool frame at the flange, z towards the tip (0.11 m).
    std::vector<Pose> poses(7, Pose::Identity());
    Pose bin_from_tool = Pose::Identity();
    bin_from_tool.linear() = down;
    bin_from_tool.translation() = Eigen::Vector3d(x, y, tip_z) - down.col(2) * 0.11;
    poses[6] = bin.base_from_bin * bin_from_tool;
    const double lengths[6] = {0.30, 0.45, 0.40, 0.25, 0.12, 0.03};
    Eigen::Vector3d top = bin_from_tool.translation();
    for (int i = 5; i >= 0; --i) {
      Pose link = Pose::Identity();
      link.linear() = Eigen::AngleAxisd(0.2 * i, Eigen::Vector3d::UnitY()).toRotationMatrix();
      link.translation() = top + link.linear().col(2) * (lengths[i] / 2);
      top += link.linear().col(2) * lengths[i];
      poses[i] = bin.base_from_bin * link;
    }
    states.push_back(poses);
  }
  return states;
}

void BM_CollisionCheckState(benchmark::State& state) {
  const Scene& s = filled_bin();
  const BinMap map = BinMap::build(s.scan.cloud_in_sensor, s.base_from_sensor, s.bin);
  const CollisionWorld world(s.bin, {}, map);
  const BodySet bodies(robot_and_tool());
  CollisionScratch scratch(world, bodies);
  scratch.set_fcl_only(state.range(0) == 1);
  const auto states = random_states(map, s.bin, 256);
  size_t i = 0, hits = 0, checks = 0;
  for (auto _ : state) {
    const bool hit = scratch.collides(states[i]);
    hits += hit;
    ++checks;
    i = (i + 1) % states.size();
    benchmark::DoNotOptimize(hit);
  }
  CollisionReport report;
  size_t calls = 0;
  for (const auto& st : states) {
    report.clear();
    scratch.collides(st, {}, &report);
    calls += report.fcl_calls;
  }
  state.counters["colliding"] = static_cast<double>(hits) / static_cast<double>(checks);
  state.counters["fcl_calls"] = static_cast<double>(calls) / static_cast<double>(states.size());
}
// range(0) = 0: boxes against the voxel pyramid, cylinders through FCL; 1: all FCL.
BENCHMARK(BM_CollisionCheckState)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
