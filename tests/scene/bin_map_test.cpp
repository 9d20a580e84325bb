#include "binpick/scene/bin_map.h"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "binpick/core/error.h"
#include "binpick/scene/synthetic_bin.h"
#include "scene/scene_test_util.h"

namespace binpick {
namespace {

using binpick::testing::box_mesh;
using binpick::testing::grid_scan;
using binpick::testing::scratch_dir;
using binpick::testing::test_bin;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

Eigen::Vector3d in_base(const BinGeometry& bin, double x, double y, double z) {
  return bin.base_from_bin * Eigen::Vector3d(x, y, z);
}

// Floor everywhere, and the top of a 10 x 10 cm part at z = 0.1025 whose footprint is
// centred at (0.05, 0): the part's inside and the space under it are never observed.
// (Heights sit mid-voxel so that rounding cannot move a point to the next voxel.)
double one_part(double x, double y) {
  if (std::abs(x - 0.05) < 0.05 && std::abs(y) < 0.05) return 0.1025;
  return 0.0025;
}

// A 240 x 180 scan of 14 seeded boxes in the bin.
SyntheticBinScan small_pile(const BinGeometry& bin, const Pose& base_from_sensor, std::uint64_t seed) {
  SyntheticBinOptions o;
  o.width = 240;
  o.height = 180;
  o.focal_px = 210;
  o.box_count = 14;
  o.seed = seed;
  return make_synthetic_bin_scan(bin, base_from_sensor, o);
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(BinMap, EveryPointInTheBinLandsInAnOccupiedVoxel) {
  const BinGeometry bin = test_bin();
  const Pose base_from_sensor = sensor_above_bin(bin, 0.6);
  SyntheticBinOptions o;
  o.width = 160;
  o.height = 120;
  o.focal_px = 140;
  o.box_count = 15;
  o.seed = 11;
  const SyntheticBinScan scan = make_synthetic_bin_scan(bin, base_from_sensor, o);
  const BinMap map = BinMap::build(scan.cloud_in_sensor, base_from_sensor, bin);
  ASSERT_EQ(map.status(), BinMapStatus::kOk);
  EXPECT_GT(map.stats().points_in_volume, 1000u);
  EXPECT_LT(map.stats().points_in_volume, map.stats().finite_points);  // the ground is cropped
  size_t checked = 0;
  for (const auto& p : scan.cloud_in_sensor.points) {
    if (!p.allFinite()) continue;
    const Eigen::Vector3d p_bin = bin.base_from_bin.inverse() * (base_from_sensor * p.cast<double>());
    if (std::abs(p_bin.x()) > 0.2 || std::abs(p_bin.y()) > 0.15 || p_bin.z() < 0) continue;
    ++checked;
    ASSERT_TRUE(map.is_occupied(base_from_sensor * p.cast<double>())) << p_bin.transpose();
  }
  EXPECT_GT(checked, 1000u);
}

TEST(BinMap, OctreeLeavesCoverExactlyTheOccupiedVoxels) {
  const BinGeometry bin = test_bin();
  const Pose base_from_sensor = sensor_above_bin(bin, 0.6);
  const BinMap map = BinMap::build(grid_scan(bin, base_from_sensor, 0.004, one_part), base_from_sensor, bin);
  const double r = map.resolution();
  double cells = 0;
  size_t pruned = 0;
  for (const MapVoxel& v : map.occupied_leaves()) {
    cells += std::pow(v.size / r, 3);
    pruned += v.size > 1.5 * r;
    // Each leaf's centre is occupied, and so are the centres of its corner cells.
    const Eigen::Vector3d c = bin.base_from_bin * v.centre_in_bin;
    EXPECT_TRUE(map.is_occupied(c));
    const double d = v.size / 2 - r / 2;
    EXPECT_TRUE(map.is_occupied(bin.base_from_bin * (v.centre_in_bin + Eigen::Vector3d(d, d, d))));
    EXPECT_TRUE(map.is_occupied(bin.base_from_bin * (v.centre_in_bin - Eigen::Vector3d(d, d, d))));
  }
  EXPECT_DOUBLE_EQ(cells, static_cast<double>(map.occupied_voxel_count()));
  EXPECT_GT(pruned, 0u);  // the filled pile is stored as whole blocks
  EXPECT_EQ(map.stats().octree_leaves, map.occupied_leaves().size());
}

TEST(BinMap, SpaceUnderTheVisibleSurfaceIsOccupied) {
  const BinGeometry bin = test_bin();
  const Pose base_from_sensor = sensor_above_bin(bin, 0.6);
  const PointCloud cloud = grid_scan(bin, base_from_sensor, 0.004, one_part);
  const BinMap filled = BinMap::build(cloud, base_from_sensor, bin);
  BinMapOptions surface_only;
  surface_only.fill_occluded = false;
  const BinMap surface = BinMap::build(cloud, base_from_sensor, bin, surface_only);
  // Under the part's top, never observed.
  for (double z : {0.01, 0.05, 0.09}) {
    EXPECT_TRUE(filled.is_occupied(in_base(bin, 0.05, 0.0, z))) << z;
    EXPECT_FALSE(surface.is_occupied(in_base(bin, 0.05, 0.0, z))) << z;
  }
  // The observed top and floor are occupied either way; above them is free.
  EXPECT_TRUE(surface.is_occupied(in_base(bin, 0.05, 0.0, 0.101)));
  EXPECT_TRUE(filled.is_occupied(in_base(bin, -0.1, 0.0, 0.001)));
  EXPECT_FALSE(filled.is_occupied(in_base(bin, 0.05, 0.0, 0.12)));
  EXPECT_FALSE(filled.is_occupied(in_base(bin, -0.1, 0.0, 0.02)));
  EXPECT_GT(filled.occupied_voxel_count(), surface.occupied_voxel_count());
}

TEST(BinMap, HolesTakeTheHighestNeighbour) {
  const BinGeometry bin = test_bin();
  const Pose base_from_sensor = sensor_above_bin(bin, 0.6);
  // A 16 mm hole without returns in the middle of the part's top: the columns
  // x in [0.045, 0.055), y in [-0.005, 0.005) have no point.
  auto with_hole = [](double x, double y) {
    if (std::abs(x - 0.05) < 0.008 && std::abs(y) < 0.008) return kNan;
    return one_part(x, y);
  };
  const PointCloud cloud = grid_scan(bin, base_from_sensor, 0.002, with_hole);
  const BinMap map = BinMap::build(cloud, base_from_sensor, bin);
  EXPECT_TRUE(map.is_occupied(in_base(bin, 0.05, 0.0, 0.05)));
  EXPECT_EQ(map.stats().unobserved_columns, 0u);
  BinMapOptions no_fill;
  no_fill.hole_fill_radius = 0;
  const BinMap unfilled = BinMap::build(cloud, base_from_sensor, bin, no_fill);
  EXPECT_FALSE(unfilled.is_occupied(in_base(bin, 0.0501, 0.0001, 0.05)));
  EXPECT_FALSE(unfilled.is_occupied(in_base(bin, 0.0499, -0.0001, 0.05)));
  EXPECT_TRUE(unfilled.is_occupied(in_base(bin, 0.0601, 0.0001, 0.05)));
  EXPECT_GT(unfilled.stats().unobserved_columns, 0u);
}

TEST(BinMap, CloudOutsideTheBinGivesAnEmptyMapWithStatus) {
  const BinGeometry bin = test_bin();
  const Pose base_from_sensor = sensor_above_bin(bin, 0.6);
  PointCloud cloud;  // 2 m beside the bin
  for (int i = 0; i < 100; ++i) cloud.points.emplace_back(2.0f + 0.01f * i, 0.0f, 0.5f);
  cloud.width = 100;
  cloud.height = 1;
  const BinMap map = BinMap::build(cloud, base_from_sensor, bin);
  EXPECT_EQ(map.status(), BinMapStatus::kNoPointsInBin);
  EXPECT_EQ(map.occupied_voxel_count(), 0u);
  EXPECT_TRUE(map.occupied_bounds_in_bin().isEmpty());
  EXPECT_TRUE(map.occupied_leaves().empty());
  EXPECT_EQ(map.stats().finite_points, 100u);

  const BinMap empty_cloud_map = BinMap::build(PointCloud{}, base_from_sensor, bin);
  EXPECT_EQ(empty_cloud_map.status(), BinMapStatus::kNoPointsInBin);
}

TEST(BinMap, TargetClearingRemovesThePartButNotItsNeighbour) {
  const BinGeometry bin = test_bin();
  const Pose base_from_sensor = sensor_above_bin(bin, 0.6);
  // Two 6 x 6 cm parts, tops at 0.0825, 15 mm apart (faces at x = -0.0075 and 0.0075,
  // all mid-voxel).
  auto two_parts = [](double x, double y) {
    if (std::abs(y) < 0.03 && ((x > -0.0675 && x < -0.0075) || (x > 0.0075 && x < 0.0675))) return 0.0825;
    return 0.0025;
  };
  const BinMap map = BinMap::build(grid_scan(bin, base_from_sensor, 0.002, two_parts), base_from_sensor, bin);
  Pose base_from_target = bin.base_from_bin;
  base_from_target.translation() = in_base(bin, 0.0375, 0.0, 0.04125);
  const auto mesh = box_mesh(Eigen::Vector3d(0.06, 0.06, 0.0825));
  const BinMap cleared = map.without_object(*mesh, base_from_target, 0.003);

  // The target's inside and top are gone; the neighbour and the floor beside stay.
  EXPECT_TRUE(map.is_occupied(in_base(bin, 0.0375, 0.0, 0.04)));
  EXPECT_FALSE(cleared.is_occupied(in_base(bin, 0.0375, 0.0, 0.04)));
  EXPECT_FALSE(cleared.is_occupied(in_base(bin, 0.0375, 0.0, 0.0825)));
  EXPECT_FALSE(cleared.is_occupied(in_base(bin, 0.066, 0.029, 0.08)));
  EXPECT_TRUE(cleared.is_occupied(in_base(bin, -0.0375, 0.0, 0.04)));
  EXPECT_TRUE(cleared.is_occupied(in_base(bin, -0.0375, 0.0, 0.0825)));
  EXPECT_TRUE(cleared.is_occupied(in_base(bin, -0.0085, 0.0, 0.04)));  // the neighbour's facing side
  EXPECT_TRUE(cleared.is_occupied(in_base(bin, 0.15, 0.0, 0.0025)));   // the floor beside
  EXPECT_LT(cleared.occupied_voxel_count(), map.occupied_voxel_count());
  // The input map is unchanged.
  EXPECT_TRUE(map.is_occupied(in_base(bin, 0.0375, 0.0, 0.04)));

  // A rotated target pose clears a rotated region: the part turned by 90 degrees about
  // the bin's y axis lies flat; its footprint then spans 8 cm along x.
  Pose lying = base_from_target;
  lying.linear() = bin.base_from_bin.linear() * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const BinMap cleared_lying = map.without_object(*mesh, lying, 0.0);
  EXPECT_FALSE(cleared_lying.is_occupied(in_base(bin, 0.0375, 0.0, 0.04)));
  EXPECT_TRUE(cleared_lying.is_occupied(in_base(bin, 0.0375, 0.0, 0.0775)));  // above the lying part
}

// Clearing recomputes only the blocks around the target and moves only the faces of the
// bounds it reached: the result must equal a map made from scratch from the same voxels
// (save and load write and re-read the octree, and load recomputes everything).
TEST(BinMap, TargetClearingMatchesAMapRebuiltFromItsVoxels) {
  const auto dir = scratch_dir();
  const BinGeometry bin = test_bin();
  const Pose base_from_sensor = sensor_above_bin(bin, 0.6);
  const SyntheticBinScan scan = small_pile(bin, base_from_sensor, 8);
  const BinMap map = BinMap::build(scan.cloud_in_sensor, base_from_sensor, bin);
  ASSERT_GT(scan.boxes_in_base.size(), 3u);
  for (size_t i = 0; i < scan.boxes_in_base.size(); ++i) {
    const PlacedShape& part = scan.boxes_in_base[i];
    const BinMap cleared = map.without_object(*box_mesh(std::get<Box>(part.shape).size), part.parent_from_shape, 0.003);
    const std::string path = (dir / ("cleared" + std::to_string(i) + ".bt")).string();
    cleared.save(path);
    const BinMap fresh = BinMap::load(path, bin);
    ASSERT_EQ(cleared.occupied_voxel_count(), fresh.occupied_voxel_count()) << "box " << i;
    ASSERT_LT(cleared.occupied_voxel_count(), map.occupied_voxel_count()) << "box " << i;
    ASSERT_TRUE(cleared.occupied_bounds_in_bin().isApprox(fresh.occupied_bounds_in_bin(), 1e-12)) << "box " << i;
    EXPECT_EQ(cleared.stats().octree_leaves, fresh.stats().octree_leaves) << "box " << i;
    // Every voxel centre of the map's bounds agrees between the grid and the octree.
    const Eigen::AlignedBox3d b = map.occupied_bounds_in_bin();
    const double r = map.resolution();
    for (double z = b.min().z() + r / 2; z < b.max().z(); z += r)
      for (double y = b.min().y() + r / 2; y < b.max().y(); y += r)
        for (double x = b.min().x() + r / 2; x < b.max().x(); x += r) {
          const Eigen::Vector3d p = bin.base_from_bin * Eigen::Vector3d(x, y, z);
          ASSERT_EQ(cleared.is_occupied(p), fresh.is_occupied(p)) << "box " << i << " at " << p.transpose();
        }
  }

  // One part standing alone holds the top of the bounds: clearing it lowers them to the
  // floor, as a map made from the remaining voxels has them.
  const BinMap single = BinMap::build(grid_scan(bin, base_from_sensor, 0.004, one_part), base_from_sensor, bin);
  Pose base_from_part = bin.base_from_bin;
  base_from_part.translation() = in_base(bin, 0.05, 0.0, 0.05125);
  const BinMap floor_only = single.without_object(*box_mesh(Eigen::Vector3d(0.1, 0.1, 0.1025)), base_from_part, 0.003);
  floor_only.save((dir / "floor_only.bt").string());
  const BinMap fresh = BinMap::load((dir / "floor_only.bt").string(), bin);
  EXPECT_EQ(floor_only.occupied_voxel_count(), fresh.occupied_voxel_count());
  EXPECT_TRUE(floor_only.occupied_bounds_in_bin().isApprox(fresh.occupied_bounds_in_bin(), 1e-12));
  EXPECT_LT(floor_only.occupied_bounds_in_bin().max().z(), 0.006);
  EXPECT_GT(single.occupied_bounds_in_bin().max().z(), 0.1);
}

// A copy in a window holds what the full copy holds inside the window, nothing the full
// copy does not, and is a map in its own right: its count, bounds and pyramid (the
// octree is written from it) equal a map made from scratch from its voxels.
TEST(BinMap, TargetClearingInAWindowKeepsTheFullCopyThere) {
  const auto dir = scratch_dir();
  const BinGeometry bin = test_bin();
  const Pose base_from_sensor = sensor_above_bin(bin, 0.6);
  const SyntheticBinScan scan = small_pile(bin, base_from_sensor, 11);
  const BinMap map = BinMap::build(scan.cloud_in_sensor, base_from_sensor, bin);
  const double r = map.resolution();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> grow(0.0, 0.12);
  ASSERT_GT(scan.boxes_in_base.size(), 3u);
  size_t smaller = 0;
  for (size_t i = 0; i < scan.boxes_in_base.size(); ++i) {
    const PlacedShape& part = scan.boxes_in_base[i];
    const auto mesh = box_mesh(std::get<Box>(part.shape).size);
    const Pose bin_from_part = bin.base_from_bin.inverse() * part.parent_from_shape;
    Eigen::AlignedBox3d window;
    for (const Eigen::Vector3d& v : mesh->vertices) window.extend(bin_from_part * v);
    window.min() -= Eigen::Vector3d(grow(rng), grow(rng), grow(rng));
    window.max() += Eigen::Vector3d(grow(rng), grow(rng), grow(rng));
    const BinMap full = map.without_object(*mesh, part.parent_from_shape, 0.01);
    const BinMap part_of = map.without_object(*mesh, part.parent_from_shape, 0.01, window);
    smaller += part_of.occupied_voxel_count() < full.occupied_voxel_count();
    const Eigen::AlignedBox3d b = map.occupied_bounds_in_bin();
    size_t inside = 0;
    for (double z = b.min().z() + r / 2; z < b.max().z(); z += r)
      for (double y = b.min().y() + r / 2; y < b.max().y(); y += r)
        for (double x = b.min().x() + r / 2; x < b.max().x(); x += r) {
          const Eigen::Vector3d c(x, y, z), p = bin.base_from_bin * c;
          if (window.contains(c)) {
            ++inside;
            ASSERT_EQ(part_of.is_occupied(p), full.is_occupied(p)) << "box " << i << " at " << c.transpose();
          } else if (part_of.is_occupied(p)) {
            ASSERT_TRUE(full.is_occupied(p)) << "box " << i << " at " << c.transpose();
          }
        }
    ASSERT_GT(inside, 0u);
    const std::string path = (dir / ("window" + std::to_string(i) + ".bt")).string();
    part_of.save(path);
    const BinMap fresh = BinMap::load(path, bin);
    ASSERT_EQ(part_of.occupied_voxel_count(), fresh.occupied_voxel_count()) << "box " << i;
    ASSERT_TRUE(part_of.occupied_bounds_in_bin().isApprox(fresh.occupied_bounds_in_bin(), 1e-12))
        << "box " << i << ": " << part_of.occupied_bounds_in_bin().min().transpose() << " - "
        << part_of.occupied_bounds_in_bin().max().transpose() << " against " << fresh.occupied_bounds_in_bin().min().transpose()
        << " - " << fresh.occupied_bounds_in_bin().max().transpose();
    EXPECT_EQ(part_of.stats().octree_leaves, fresh.stats().octree_leaves) << "box " << i;
  }
  EXPECT_GT(smaller, 0u);  // the windows do drop voxels

  // A window beside the map keeps nothing; a bad window is refused.
  const auto mesh = box_mesh(Eigen::Vector3d(0.06, 0.06, 0.08));
  const Eigen::AlignedBox3d far(Eigen::Vector3d(5, 5, 5), Eigen::Vector3d(6, 6, 6));
  const BinMap none = map.without_object(*mesh, bin.base_from_bin, 0.003, far);
  EXPECT_EQ(none.occupied_voxel_count(), 0u);
  EXPECT_TRUE(none.occupied_bounds_in_bin().isEmpty());
  EXPECT_FALSE(none.is_occupied(bin.base_from_bin * Eigen::Vector3d(0, 0, 0.0025)));
  const Eigen::AlignedBox3d huge(Eigen::Vector3d::Constant(-1e12), Eigen::Vector3d::Constant(1e12));
  EXPECT_EQ(map.without_object(*mesh, bin.base_from_bin, 0.003, huge).occupied_voxel_count(),
            map.without_object(*mesh, bin.base_from_bin, 0.003).occupied_voxel_count());
  EXPECT_THROW(map.without_object(*mesh, bin.base_from_bin, 0.003, Eigen::AlignedBox3d()), InputError);
  Eigen::AlignedBox3d nan_box(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(kNan, 1, 1));
  EXPECT_THROW(map.without_object(*mesh, bin.base_from_bin, 0.003, nan_box), InputError);
}

TEST(BinMap, TargetClearingRejectsBadInput) {
  const BinGeometry bin = test_bin();
  const BinMap map(bin);
  const auto mesh = box_mesh(Eigen::Vector3d(0.06, 0.06, 0.08));
  EXPECT_THROW(map.without_object(*mesh, bin.base_from_bin, -0.001), InputError);
  Pose nan_pose = bin.base_from_bin;
  nan_pose.translation().x() = kNan;
  EXPECT_THROW(map.without_object(*mesh, nan_pose, 0.003), InputError);
}

TEST(BinMap, SaveLoadRoundTrip) {
  const auto dir = scratch_dir();
  const BinGeometry bin = test_bin();
  const Pose base_from_sensor = sensor_above_bin(bin, 0.6);
  const BinMap map = BinMap::build(grid_scan(bin, base_from_sensor, 0.004, one_part), base_from_sensor, bin);
  const std::string path = (dir / "map.bt").string();
  map.save(path);
  EXPECT_EQ(read_bytes(path).rfind("# Octomap OcTree binary file", 0), 0u);
  const BinMap back = BinMap::load(path, bin);
  EXPECT_EQ(back.occupied_voxel_count(), map.occupied_voxel_count());
  EXPECT_EQ(back.stats().octree_leaves, map.stats().octree_leaves);
  EXPECT_DOUBLE_EQ(back.resolution(), map.resolution());
  EXPECT_TRUE(back.occupied_bounds_in_bin().isApprox(map.occupied_bounds_in_bin()));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.25, 0.25);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d p = in_base(bin, u(rng), u(rng), u(rng) * 0.5 + 0.1);
    ASSERT_EQ(back.is_occupied(p), map.is_occupied(p)) << p.transpose();
  }
  // Saving the loaded map gives the same bytes.
  back.save((dir / "again.bt").string());
  EXPECT_EQ(read_bytes((dir / "again.bt").string()), read_bytes(path));
}

TEST(BinMap, LoadRejectsMissingAndMalformedFiles) {
  const auto dir = scratch_dir();
  const BinGeometry bin = test_bin();
  EXPECT_THROW(BinMap::load((dir / "none.bt").string(), bin), InputError);
  binpick::testing::write_text(dir / "text.bt", "hello\n");
  EXPECT_THROW(BinMap::load((dir / "text.bt").string(), bin), InputError);
  binpick::testing::write_text(dir / "cut.bt", "# Octomap OcTree binary file\nid OcTree\nsize 12\nres 0.005\ndata\n\x01");
  EXPECT_THROW(BinMap::load((dir / "cut.bt").string(), bin), InputError);
}

// octomap takes the header on trust and reads the body without looking for its end;
// each of these was accepted or read past the end of the file.
TEST(BinMap, LoadChecksTheHeaderAndTheTreeBeforeOctomapReadsIt) {
  const auto dir = scratch_dir();
  const BinGeometry bin = test_bin();
  const Pose base_from_sensor = sensor_above_bin(bin, 0.6);
  const std::string path = (dir / "map.bt").string();
  BinMap::build(grid_scan(bin, base_from_sensor, 0.004, one_part), base_from_sensor, bin).save(path);
  const std::string good = read_bytes(path);
  auto error_for = [&](std::string bytes) {
    const std::string p = (dir / "bad.bt").string();
    binpick::testing::write_text(p, bytes);
    try {
      BinMap::load(p, bin);
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(p, 0), 0u) << e.what();
      return std::string(e.what());
    }
    return std::string();
  };
  auto replaced = [&](const std::string& key, const std::string& line) {
    std::string b = good;
    const size_t at = b.find("\n" + key + " ") + 1;
    return b.replace(at, b.find('\n', at) - at, line);
  };
  EXPECT_EQ(error_for(good), "");
  EXPECT_NE(error_for(replaced("res", "res 1e300")).find("resolution must be in"), std::string::npos);
  EXPECT_NE(error_for(replaced("id", "id ColorOcTree")).find("OcTree maps only"), std::string::npos);
  EXPECT_NE(error_for(replaced("size", "size 7")).find("the tree has"), std::string::npos);
  EXPECT_NE(error_for(good.substr(0, good.size() - 3)).find("truncated"), std::string::npos);
  EXPECT_NE(error_for(good + "xx").find("bytes after the tree"), std::string::npos);
}

// An octomap written by another program, in the robot's base frame: every occupied voxel
// of a binpick map put into an octomap::OcTree at its centre in the base, for a bin
// turned by 30 degrees about z so that the two grids do not line up.
std::string octomap_in_base(const BinMap& map, const BinGeometry& bin, const std::string& path, double res) {
  octomap::OcTree tree(res);
  for (const MapVoxel& v : map.occupied_leaves()) {
    const int n = std::max(1, static_cast<int>(std::lround(v.size / map.resolution())));
    for (int z = 0; z < n; ++z)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
          const Eigen::Vector3d c =
              v.centre_in_bin + map.resolution() * (Eigen::Vector3d(x, y, z) - Eigen::Vector3d::Constant((n - 1) / 2.0));
          const Eigen::Vector3d b = bin.base_from_bin * c;
          tree.updateNode(octomap::point3d(static_cast<float>(b.x()), static_cast<float>(b.y()), static_cast<float>(b.z())),
                          true);
        }
  }
  tree.writeBinary(path);
  return path;
}

BinGeometry turned_bin() {
  BinGeometry bin = test_bin();
  bin.base_from_bin.linear() = Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return bin;
}

TEST(BinMapFromOctomap, AMapOfTheSceneInTheBaseFrameMarksWhatTheScanMarks) {
  const auto dir = scratch_dir();
  const BinGeometry bin = turned_bin();
  const Pose base_from_sensor = sensor_above_bin(bin, 0.6);
  const BinMap scan_map = BinMap::build(grid_scan(bin, base_from_sensor, 0.004, one_part), base_from_sensor, bin);
  const std::string path = octomap_in_base(scan_map, bin, (dir / "scene.bt").string(), 0.005);
  const BinMap map = BinMap::from_octomap(path, bin, BinMap::Frame::kBase);
  EXPECT_EQ(map.status(), BinMapStatus::kOk);
  EXPECT_DOUBLE_EQ(map.resolution(), 0.005);
  // Resampled conservatively: every voxel the scan's map has is occupied, a few more at
  // most (the grids are 30 degrees apart).
  size_t missed = 0;
  for (const MapVoxel& v : scan_map.occupied_leaves()) missed += map.is_occupied(bin.base_from_bin * v.centre_in_bin) ? 0 : 1;
  EXPECT_EQ(missed, 0u);
  EXPECT_GE(map.occupied_voxel_count(), scan_map.occupied_voxel_count());
  EXPECT_LT(map.occupied_voxel_count(), 2 * scan_map.occupied_voxel_count());
  // Read in the bin frame instead, it lies elsewhere: refused, naming the file.
  try {
    BinMap::from_octomap(path, test_bin(), BinMap::Frame::kBin);
    ADD_FAILURE() << "a base-frame map read in the bin frame lies outside the bin";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), path);
    EXPECT_NE(std::string(e.what()).find("lies in the bin's volume"), std::string::npos) << e.what();
  }
}

TEST(BinMapFromOctomap, ThePileUnderAnObservedSurfaceIsFilled) {
  const auto dir = scratch_dir();
  const BinGeometry bin = test_bin();
  // Only a surface: a 10 x 10 cm layer 6 cm above the floor, as a ray-cast octomap has it.
  octomap::OcTree tree(0.005);
  for (double x = -0.05; x < 0.05; x += 0.005)
    for (double y = -0.05; y < 0.05; y += 0.005) {
      const Eigen::Vector3d b = bin.base_from_bin * Eigen::Vector3d(x + 0.0025, y + 0.0025, 0.0625);
      tree.updateNode(octomap::point3d(static_cast<float>(b.x()), static_cast<float>(b.y()), static_cast<float>(b.z())), true);
    }
  const std::string path = (dir / "surface.bt").string();
  tree.writeBinary(path);
  const BinMap map = BinMap::from_octomap(path, bin, BinMap::Frame::kBase);
  EXPECT_TRUE(map.is_occupied(in_base(bin, 0.0, 0.0, 0.03)));   // under the surface
  EXPECT_FALSE(map.is_occupied(in_base(bin, 0.0, 0.0, 0.09)));  // above it
  EXPECT_FALSE(map.is_occupied(in_base(bin, 0.12, 0.0, 0.03))); // beside it
  BinMapOptions surface_only;
  surface_only.fill_occluded = false;
  EXPECT_FALSE(BinMap::from_octomap(path, bin, BinMap::Frame::kBase, surface_only).is_occupied(in_base(bin, 0, 0, 0.03)));
}

TEST(BinMapFromOctomap, BadFilesAreRefusedNamingThem) {
  const auto dir = scratch_dir();
  const BinGeometry bin = test_bin();
  octomap::OcTree coarse(0.2);
  coarse.updateNode(octomap::point3d(0.4f, 0.0f, 0.05f), true);
  const std::string path = (dir / "coarse.bt").string();
  coarse.writeBinary(path);
  try {
    BinMap::from_octomap(path, bin, BinMap::Frame::kBase);
    ADD_FAILURE() << "a 20 cm map is not a bin map";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), path);
    EXPECT_EQ(e.where(), "res");
  }
  const std::string junk = (dir / "junk.bt").string();
  std::ofstream(junk) << "# Octomap OcTree binary file\nid OcTree\nsize 3\nres 0.005\ndata\n\x03";
  EXPECT_THROW(BinMap::from_octomap(junk, bin, BinMap::Frame::kBase), InputError);
  // An empty tree is an empty map, not an error.
  octomap::OcTree empty(0.005);
  const std::string nothing = (dir / "empty.bt").string();
  empty.writeBinary(nothing);
  EXPECT_EQ(BinMap::from_octomap(nothing, bin, BinMap::Frame::kBase).occupied_voxel_count(), 0u);
}

TEST(BinMap, BuildIsDeterministic) {
  const auto dir = scratch_dir();
  const BinGeometry bin = test_bin();
  const Pose base_from_sensor = sensor_above_bin(bin, 0.6);
  SyntheticBinOptions o;
  o.width = 120;
  o.height = 90;
  o.focal_px = 100;
  o.noise_sigma = 0.001;
  o.seed = 4;
  const SyntheticBinScan a = make_synthetic_bin_scan(bin, base_from_sensor, o);
  const SyntheticBinScan b = make_synthetic_bin_scan(bin, base_from_sensor, o);
  BinMap::build(a.cloud_in_sensor, base_from_sensor, bin).save((dir / "a.bt").string());
  BinMap::build(b.cloud_in_sensor, base_from_sensor, bin).save((dir / "b.bt").string());
  EXPECT_EQ(read_bytes((dir / "a.bt").string()), read_bytes((dir / "b.bt").string()));
}

TEST(BinMap, OptionsOutOfRangeAreInputErrors) {
  const BinGeometry bin = test_bin();
  BinMapOptions o;
  o.resolution = 0;
  EXPECT_THROW(BinMap::build(PointCloud{}, Pose::Identity(), bin, o), InputError);
  o = BinMapOptions{};
  o.hole_fill_radius = -1;
  EXPECT_THROW(o.validate(), InputError);
  Pose nan_pose = Pose::Identity();
  nan_pose.translation().y() = kNan;
  EXPECT_THROW(BinMap::build(PointCloud::unorganised({{0.f, 0.f, 1.f}}), nan_pose, bin), InputError);
  BinGeometry flat = bin;
  flat.inner_size.z() = 0;
  EXPECT_THROW(BinMap::build(PointCloud{}, Pose::Identity(), flat), InputError);
}

}  // namespace
}  // namespace binpick
