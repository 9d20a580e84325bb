// The robot of a vendor support package (collision meshes of 770 to 1,660 triangles per
// link) against the bundled primitive robot, in the same run:
//
// BM_RobotState/<model>/<clear>: one full robot + tool state against the bin map of a
//   recorded scan (walls, static geometry, the map; no self-collision), at seeded random
//   configurations with the flange from 5 cm below to 20 cm above the bin's rim, the tool
//   in the bin or just over it (clear = 1: only states where nothing is touched, so that
//   every body is tested to the end). Models:
//     0 primitives  the bundled URDF's boxes and cylinders
//     1 convex      the meshes' convex hulls (the default)
//     2 mesh        the meshes as BVHs
//     3 mesh_fcl    every shape through FCL's own octree path (the meshes BVH-vs-octree,
//                   the tool's boxes box-vs-octree): what a plain FCL user gets
//   Goals: convex <= 30 us, mesh <= 100 us per state.
// BM_PickPlan/<model 0-2>: whole picks on the recorded scans (map, filter, plan), the
//   mesh robot within 2x of the primitive robot.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <random>

#include "binpick/grasping/pick_scene.h"
#include "binpick/grasping/robot_bodies.h"
#include "binpick/objects/object_model.h"
#include "binpick/planning/pick_planner.h"
#include "binpick/scene/scan.h"
#include "support/vendor_robot.h"

namespace binpick {
namespace {
namespace fs = std::filesystem;

const std::string kSource = BINPICK_SOURCE_DIR;

const test::VendorPackage& package() { return test::process_vendor_package(kSource); }

const Cell& cell_of(int model) {
  static const Cell primitives = load_cell(kSource + "/robots/platform1.cell.yaml");
  static const Cell convex = load_cell(package().cell);
  static const Cell mesh = [] {
    CellLoadOptions o;
    o.collision = LinkCollision::kMesh;
    return load_cell(package().cell, nullptr, o);
  }();
  return model == 0 ? primitives : model == 1 ? convex : mesh;
}

std::string scan_dir(int i) {
  char name[16];
  std::snprintf(name, sizeof name, "%04d", i);
  return kSource + "/benchmarks/data/platform1/binpick/" + name;
}

// Seeded configurations with the flange from 5 cm below to 20 cm above the bin's rim
// and, in `clear`, only those where the convex robot (which contains the others) touches
// nothing: the planner's common case on a path that works.
struct StateSet {
  std::vector<JointVector> mixed, clear;
};

const StateSet& states() {
  static const StateSet s = [] {
    const Cell& cell = cell_of(1);
    const RobotBodies robot(cell);
    const PickScene scene = make_pick_scene(cell, load_scan(scan_dir(0)));
    RobotScratch scratch(robot, scene.world);
    std::mt19937_64 rng(11);
    StateSet out;
    const Eigen::Vector3d centre = cell.bin.base_from_bin.translation();
    const double rim = centre.z() + cell.bin.inner_size.z();
    while (out.mixed.size() < 256 || out.clear.size() < 256) {
      const JointVector q = random_configuration(*cell.robot, rng);
      const Eigen::Vector3d f = cell.base_from_flange(q).translation();
      if (std::abs(f.x() - centre.x()) > cell.bin.inner_size.x() / 2 ||
          std::abs(f.y() - centre.y()) > cell.bin.inner_size.y() / 2 || f.z() < rim - 0.05 || f.z() > rim + 0.20) {
        continue;
      }
      if (out.mixed.size() < 256) out.mixed.push_back(q);
      if (out.clear.size() < 256 && !scratch.world_collision(q)) out.clear.push_back(q);
    }
    return out;
  }();
  return s;
}

void BM_RobotState(benchmark::State& state) {
  const int model = static_cast<int>(state.range(0));
  const bool clear_only = state.range(1) == 1;
  const Cell& cell = cell_of(model);
  const RobotBodies robot(cell);
  const PickScene scene = make_pick_scene(cell, load_scan(scan_dir(0)));
  CollisionScratch scratch(scene.world, robot.bodies());
  scratch.set_fcl_only(model == 3);
  std::vector<std::vector<Pose>> poses;
  for (const JointVector& q : clear_only ? states().clear : states().mixed) {
    poses.emplace_back();
    robot.body_poses(q, &poses.back());
  }
  size_t i = 0, hits = 0, checks = 0;
  for (auto _ : state) {
    const bool hit = scratch.collides(poses[i], robot.flags(false));
    hits += hit;
    ++checks;
    i = (i + 1) % poses.size();
    benchmark::DoNotOptimize(hit);
  }
  state.counters["colliding"] = static_cast<double>(hits) / static_cast<double>(checks);
  const char* names[] = {"primitives", "convex", "mesh", "mesh_fcl"};
  state.SetLabel(std::string(names[model]) + (clear_only ? " clear" : " mixed"));
}
BENCHMARK(BM_RobotState)->ArgsProduct({{0, 1, 2, 3}, {0, 1}})->Unit(benchmark::kMicrosecond);

void BM_PickPlan(benchmark::State& state) {
  const int model = static_cast<int>(state.range(0));
  const ObjectModel part = load_object_model(kSource + "/objects/t_part/object.yaml");
  const PickPlanner planner(cell_of(model), {part});
  std::vector<Scan> scans;
  for (int i = 0; i < 10; ++i) scans.push_back(load_scan(scan_dir(i)));
  PlanOptions o;
  o.budget_ms = 60000;
  o.grasp_budget_ms = 20000;
  o.check_budget = 400000;
  o.grasp_check_budget = 100000;
  size_t i = 0, solved = 0, plans = 0;
  for (auto _ : state) {
    const PickPlan p = planner.plan(scans[i], scans[i].estimates, o);
    solved += p.status == PlanStatus::kSolved;
    ++plans;
    i = (i + 1) % scans.size();
  }
  state.counters["solved"] = static_cast<double>(solved) / static_cast<double>(plans);
  const char* names[] = {"primitives", "convex", "mesh"};
  state.SetLabel(names[model]);
}
BENCHMARK(BM_PickPlan)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace binpick

BENCHMARK_MAIN();
