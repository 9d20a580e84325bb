// A vendor robot support package dropped into a cell: its meshes become the robot's
// collision bodies, the cell checks pass, and what the planner plans on recorded scans
// with the meshes' convex hulls passes the independent dense check with the exact
// triangle meshes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "binpick/cell/cell_check.h"
#include "binpick/core/error.h"
#include "binpick/grasping/grasp_filter.h"
#include "binpick/grasping/pick_scene.h"
#include "binpick/grasping/robot_bodies.h"
#include "binpick/objects/object_model.h"
#include "binpick/planning/pick_planner.h"
#include "binpick/scene/scan.h"
#include "support/vendor_robot.h"

namespace binpick {
namespace {
namespace fs = std::filesystem;

const test::VendorPackage& package() { return test::process_vendor_package(BINPICK_SOURCE_DIR); }

CellLoadOptions no_environment() {
  CellLoadOptions o;
  o.use_ros_package_path = false;
  return o;
}

TEST(VendorCell, LoadsWithMeshesAndPassesEveryCellCheck) {
  std::vector<std::string> warnings;
  const Cell cell = load_cell(package().cell, &warnings, no_environment());
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  EXPECT_EQ(cell.robot->meshes_loaded(), 7);
  ASSERT_TRUE(cell.srdf.has_value());
  CellCheckReport report = check_cell(cell);
  const RobotBodies robot(cell);
  for (CellCheckItem& i : check_cell_collisions(cell, robot)) report.items.push_back(std::move(i));
  for (const CellCheckItem& i : report.items) EXPECT_TRUE(i.ok) << i.name << ": " << i.detail;
  EXPECT_EQ(robot.srdf_pairs(), 7u);
  // Six moving links, base_link (never moving) and the tool: eight bodies.
  EXPECT_EQ(robot.bodies().size(), 8u);
}

TEST(VendorCell, WithoutThePackagePathTheCellIsRefusedNamingTheMeshAndWhereItLooked) {
  try {
    load_cell(package().cell_no_path, nullptr, no_environment());
    FAIL() << "a cell whose meshes cannot be found must not load";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(e.source(), package().cell_no_path);
    EXPECT_NE(m.find("robot.urdf"), std::string::npos) << m;
    EXPECT_NE(m.find("package://kr5_support/"), std::string::npos) << m;
    EXPECT_NE(m.find("package path: (none)"), std::string::npos) << m;
  }
  // Given by the caller (the CLI's --package-path), it loads.
  CellLoadOptions o = no_environment();
  o.package_path = {package().root};
  EXPECT_EQ(load_cell(package().cell_no_path, nullptr, o).robot->meshes_loaded(), 7);
  // Allowed to be missing: the links are left bare and the cell check says so.
  o.package_path.clear();
  o.allow_missing_meshes = true;
  std::vector<std::string> warnings;
  const Cell bare = load_cell(package().cell_no_path, &warnings, o);
  EXPECT_EQ(warnings.size(), 7u);
  const RobotBodies robot(bare);
  const std::vector<CellCheckItem> items = check_cell_collisions(bare, robot);
  ASSERT_FALSE(items.empty());
  EXPECT_FALSE(items[0].ok);
  EXPECT_NE(items[0].detail.find("link_1"), std::string::npos) << items[0].detail;
}

TEST(VendorCell, AnSrdfThatLeavesAdjacentLinksCheckedFailsThePoseCheckNamingThePair) {
  // Without the adjacent pairs the hulls of neighbouring links overlap at every pose.
  const fs::path dir = fs::path(package().root) / "bad_srdf";
  fs::create_directories(dir);
  const std::string srdf = (dir / "empty.srdf").string();
  { std::ofstream(srdf) << "<robot name=\"kr5_sixx_r650\"/>\n"; }
  std::ifstream in(package().cell);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t at = text.find(package().srdf);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, package().srdf.size(), srdf);
  const std::string cell_path = (dir / "cell.yaml").string();
  { std::ofstream(cell_path) << text; }
  const Cell cell = load_cell(cell_path, nullptr, no_environment());
  const RobotBodies robot(cell);
  const std::vector<CellCheckItem> items = check_cell_collisions(cell, robot);
  ASSERT_EQ(items.size(), 2u);
  EXPECT_FALSE(items[1].ok);
  EXPECT_NE(items[1].detail.find("home: "), std::string::npos) << items[1].detail;
  EXPECT_NE(items[1].detail.find(" touches link_"), std::string::npos) << items[1].detail;
}

TEST(VendorCell, PlansOnRecordedScansPassTheDenseCheckWithTheExactMeshes) {
  const Cell hull_cell = load_cell(package().cell, nullptr, no_environment());
  CellLoadOptions exact = no_environment();
  exact.collision = LinkCollision::kMesh;
  const Cell mesh_cell = load_cell(package().cell, nullptr, exact);
  const ObjectModel part = load_object_model(std::string(BINPICK_SOURCE_DIR) + "/objects/t_part/object.yaml");
  const PickPlanner planner(hull_cell, {part});
  const PickPlanner exact_planner(mesh_cell, {part});
  PlanOptions o;
  o.budget_ms = 60000;
  o.grasp_budget_ms = 20000;
  o.check_budget = 400000;
  o.grasp_check_budget = 100000;
  int solved = 0, checked_segments = 0;
  for (int i = 0; i < 6; ++i) {
    char name[16];
    std::snprintf(name, sizeof name, "%04d", i);
    const Scan scan = load_scan(std::string(BINPICK_SOURCE_DIR) + "/benchmarks/data/platform1/binpick/" + name);
    const PickPlan p = planner.plan(scan, scan.estimates, o);
    EXPECT_NE(p.status, PlanStatus::kInvalidTrajectory) << name << ": " << p.message;
    if (p.status != PlanStatus::kSolved) continue;
    ++solved;
    // The exact meshes lie inside their hulls: a hull-clear motion is mesh-clear.
    const PickScene scene = make_pick_scene(mesh_cell, scan);
    RobotScratch scratch(exact_planner.robot(),
                         make_pick_world(scene.world, part, p.base_from_object, exact_planner.options().target_padding_m));
    const TrajectoryCheck check = exact_planner.grasp_planner().check(p.trajectory, p.trajectory.waypoints.front(), scratch,
                                                                      o.motion.resolution_m);
    EXPECT_TRUE(check.ok) << name << ": " << check.problem;
    checked_segments += static_cast<int>(p.trajectory.waypoints.size()) - 1;
  }
  EXPECT_GE(solved, 4) << "of 6 recorded scans";
  EXPECT_GT(checked_segments, 0);
}

}  // namespace
}  // namespace binpick
