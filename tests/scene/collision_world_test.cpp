#include "binpick/scene/collision_world.h"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <thread>

#include "binpick/core/error.h"
#include "binpick/scene/synthetic_bin.h"
#include "scene/scene_test_util.h"

namespace binpick {
namespace {

using binpick::testing::box_mesh;
using binpick::testing::grid_scan;
using binpick::testing::test_bin;

Pose at(const BinGeometry& bin, double x, double y, double z) {
  Pose p = bin.base_from_bin;
  p.translation() = bin.base_from_bin * Eigen::Vector3d(x, y, z);
  return p;
}

Body box_body(const std::string& name, const Eigen::Vector3d& size) {
  return Body{name, {{name, Box{size}, Pose::Identity()}}};
}

// Floor everywhere and one 10 x 10 cm part with its top at z = 0.1025 (mid-voxel).
double one_part(double x, double y) {
  if (std::abs(x - 0.05) < 0.05 && std::abs(y) < 0.05) return 0.1025;
  return 0.0025;
}

// Two 6 x 6 cm parts, tops at 0.0825, facing each other at x = -0.0075 and x = 0.0075
// (all faces mid-voxel, so no surface lies on a voxel boundary).
double two_parts(double x, double y) {
  if (std::abs(y) < 0.03 && ((x > -0.0675 && x < -0.0075) || (x > 0.0075 && x < 0.0675))) return 0.0825;
  return 0.0025;
}

BinMap map_of(const BinGeometry& bin, double (*height_at)(double, double), bool fill = true) {
  const Pose base_from_sensor = sensor_above_bin(bin, 0.6);
  BinMapOptions o;
  o.fill_occluded = fill;
  return BinMap::build(grid_scan(bin, base_from_sensor, 0.002, height_at), base_from_sensor, bin, o);
}

TEST(CollisionWorld, BoxInsideAWallCollidesAndOneAboveTheBinDoesNot) {
  const BinGeometry bin = test_bin();
  const CollisionWorld world(bin, {}, BinMap(bin));
  const BodySet bodies({box_body("gripper", {0.03, 0.03, 0.05})});
  CollisionScratch scratch(world, bodies);
  CollisionReport report;

  // Centred in the +x wall (inner half-width 0.2, wall 1 cm thick).
  EXPECT_TRUE(scratch.collides({at(bin, 0.205, 0.0, 0.1)}, {}, &report));
  ASSERT_EQ(report.contacts.size(), 1u);
  EXPECT_EQ(report.contacts[0].obstacle, Obstacle::kBinWall);
  EXPECT_EQ(report.contacts[0].obstacle_name, "bin_wall_x_pos");
  // Poking through the floor.
  report.clear();
  EXPECT_TRUE(scratch.collides({at(bin, 0.0, 0.0, 0.0)}, {}, &report));
  EXPECT_EQ(report.contacts.at(0).obstacle_name, "bin_floor");
  // Above the rim, above the bin's middle, inside the empty bin: free.
  EXPECT_FALSE(scratch.collides({at(bin, 0.0, 0.0, 0.35)}));
  EXPECT_FALSE(scratch.collides({at(bin, 0.205, 0.0, 0.35)}));
  EXPECT_FALSE(scratch.collides({at(bin, 0.0, 0.0, 0.1)}));
  // 1 mm clear of the wall's inner face (x = 0.2): free; 1 mm into it: collides.
  EXPECT_FALSE(scratch.collides({at(bin, 0.2 - 0.015 - 0.001, 0.0, 0.1)}));
  EXPECT_TRUE(scratch.collides({at(bin, 0.2 - 0.015 + 0.001, 0.0, 0.1)}));
  // Ignoring the bin lets the wall pass.
  EXPECT_FALSE(scratch.collides({at(bin, 0.205, 0.0, 0.1)}, {kBodyIgnoresBin}));
}

TEST(CollisionWorld, ScratchMayOutliveTheWorldAndBodiesItWasMadeFrom) {
  const BinGeometry bin = test_bin();
  CollisionScratch scratch(CollisionWorld(bin, {}, BinMap(bin)), BodySet({box_body("gripper", {0.03, 0.03, 0.05})}));
  EXPECT_TRUE(scratch.collides({at(bin, 0.205, 0.0, 0.1)}));
  EXPECT_FALSE(scratch.collides({at(bin, 0.0, 0.0, 0.1)}));
}

TEST(CollisionWorld, StaticShapesCollideAndAreNamed) {
  const BinGeometry bin = test_bin();
  Pose base_from_pillar = Pose::Identity();
  base_from_pillar.translation() = Eigen::Vector3d(0.0, 0.8, 0.5);
  const CollisionWorld world(bin, {{"pillar", Cylinder{0.1, 1.0}, base_from_pillar}}, BinMap(bin));
  const BodySet bodies({box_body("tool", {0.05, 0.05, 0.05})});
  CollisionScratch scratch(world, bodies);
  Pose near = Pose::Identity();
  near.translation() = Eigen::Vector3d(0.0, 0.8 - 0.1 - 0.02, 0.5);
  CollisionReport report;
  EXPECT_TRUE(scratch.collides({near}, {}, &report));
  EXPECT_EQ(report.contacts.at(0).obstacle, Obstacle::kStatic);
  EXPECT_EQ(report.contacts.at(0).obstacle_name, "pillar");
  EXPECT_FALSE(scratch.collides({near}, {kBodyIgnoresStatic}));
  near.translation().y() -= 0.02;
  EXPECT_FALSE(scratch.collides({near}));
}

// with_static_clearance grows each primitive and the bin's four walls by the clearance
// on every side (a probe half the clearance off its surface meets the grown shape, one
// 1.5 clearances off does not), from the shapes as given (growing again does not add up),
// leaves meshes, the floor and the listed shapes as they are, and refuses what is not a
// distance.
TEST(CollisionWorld, StaticClearanceGrowsEveryPrimitiveByItOnEverySide) {
  const BinGeometry bin = test_bin();
  constexpr double c = 0.01;
  Pose centre = Pose::Identity();
  centre.translation() = Eigen::Vector3d(0.0, 0.8, 0.5);
  struct Case {
    Shape shape;
    std::vector<Eigen::Vector3d> surface;  // points on its surface, offset along the direction from the centre
    std::vector<Eigen::Vector3d> normal;
    bool grows;
  };
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(), z = Eigen::Vector3d::UnitZ();
  const std::vector<Case> cases{
      {Box{Eigen::Vector3d(0.1, 0.2, 0.3)}, {0.05 * x, 0.1 * y, 0.15 * z}, {x, y, z}, true},
      {Sphere{0.05}, {0.05 * x, -0.05 * z}, {x, -z}, true},
      {Cylinder{0.05, 0.2}, {0.05 * x, 0.1 * z, -0.1 * z}, {x, z, -z}, true},
      {Capsule{0.05, 0.2}, {0.05 * y, 0.15 * z}, {y, z}, true},
      {Mesh{testing::box_mesh(Eigen::Vector3d(0.1, 0.1, 0.1)), false}, {0.05 * x}, {x}, false},
  };
  const BodySet probe({box_body("probe", {0.001, 0.001, 0.001})});
  for (size_t k = 0; k < cases.size(); ++k) {
    const Case& cs = cases[k];
    const CollisionWorld plain(bin, {{"fixture", cs.shape, centre}}, BinMap(bin));
    const CollisionWorld grown = plain.with_static_clearance(c);
    EXPECT_EQ(plain.static_clearance(), 0);
    EXPECT_EQ(grown.static_clearance(), c);
    ASSERT_EQ(grown.static_shapes_in_base().size(), 1u);
    EXPECT_EQ(std::get_if<Mesh>(&grown.static_shapes_in_base()[0].shape) != nullptr,
              std::get_if<Mesh>(&cs.shape) != nullptr);  // the shapes as given
    const CollisionWorld again = grown.with_static_clearance(c);
    CollisionScratch p(plain, probe), g(grown, probe), a(again, probe);
    for (size_t i = 0; i < cs.surface.size(); ++i) {
      auto probe_at = [&](double gap) {
        Pose q = centre;
        q.translation() += cs.surface[i] + cs.normal[i] * (gap + 0.0005);
        return std::vector<Pose>{q};
      };
      SCOPED_TRACE("shape " + std::to_string(k) + " point " + std::to_string(i));
      EXPECT_FALSE(p.collides(probe_at(0.5 * c)));
      EXPECT_EQ(g.collides(probe_at(0.5 * c)), cs.grows);
      EXPECT_FALSE(g.collides(probe_at(1.5 * c)));
      EXPECT_FALSE(a.collides(probe_at(1.5 * c)));  // grown from the given shape, not twice
      EXPECT_TRUE(p.collides(probe_at(-0.0005)));  // across the surface
    }
  }
  // The walls grow too (probes half a clearance over a wall's top, inside a wall's inner
  // face), the floor does not (over its top, under its underside), and the listed shapes
  // stay as given.
  const CollisionWorld plain(bin, {}, BinMap(bin));
  const CollisionWorld grown = plain.with_static_clearance(c);
  const double lx = bin.inner_size.x(), ly = bin.inner_size.y(), h = bin.inner_size.z();
  const double half_probe = 0.0005;
  struct OffWall {
    std::string where;
    Eigen::Vector3d touching;  // the probe's centre when it touches the wall's face
    Eigen::Vector3d out;       // the face's outward normal
    bool grows;
  };
  const std::vector<OffWall> off_walls{
      {"over x wall", {lx / 2 + bin.wall_thickness / 2, 0, h + half_probe}, z, true},
      {"inside y wall", {0, ly / 2 - half_probe, h / 2}, -y, true},
      {"inside -x wall", {-lx / 2 + half_probe, 0, h / 2}, x, true},
      {"over floor", {0.02, -0.03, half_probe}, z, false},
      {"under floor", {0, 0, -bin.floor_thickness - half_probe}, -z, false},
  };
  CollisionScratch p(plain, probe), g(grown, probe), a(grown.with_static_clearance(c), probe);
  for (const auto& [where, xyz, out, grows] : off_walls) {
    auto probe_at = [&](double gap) {
      const Eigen::Vector3d q = xyz + out * gap;
      return std::vector<Pose>{at(bin, q.x(), q.y(), q.z())};
    };
    SCOPED_TRACE(where);
    EXPECT_FALSE(p.collides(probe_at(0.5 * c)));
    EXPECT_EQ(g.collides(probe_at(0.5 * c)), grows);
    EXPECT_FALSE(g.collides(probe_at(1.5 * c)));
    EXPECT_FALSE(a.collides(probe_at(1.5 * c)));
    EXPECT_TRUE(p.collides(probe_at(-2 * half_probe)));
  }
  ASSERT_EQ(grown.wall_shapes_in_bin().size(), plain.wall_shapes_in_bin().size());
  for (size_t i = 0; i < plain.wall_shapes_in_bin().size(); ++i) {
    EXPECT_TRUE(std::get<Box>(grown.wall_shapes_in_bin()[i].shape).size.isApprox(
        std::get<Box>(plain.wall_shapes_in_bin()[i].shape).size));
  }
  for (const double bad : {-0.001, 1.5, std::nan("")}) {
    EXPECT_THROW(plain.with_static_clearance(bad), InputError) << bad;
  }
}

TEST(CollisionWorld, GripperPushedIntoAnOccludedRegionCollides) {
  const BinGeometry bin = test_bin();
  const CollisionWorld world(bin, {}, map_of(bin, one_part));
  const CollisionWorld surface_world(bin, {}, map_of(bin, one_part, /*fill=*/false));
  // A finger 1 x 1 x 4 cm that reached under the part's visible top.
  const BodySet bodies({box_body("finger", {0.01, 0.01, 0.04})});
  CollisionScratch scratch(world, bodies);
  CollisionScratch surface_scratch(surface_world, bodies);
  CollisionReport report;
  EXPECT_TRUE(scratch.collides({at(bin, 0.05, 0.0, 0.05)}, {}, &report));
  EXPECT_EQ(report.contacts.at(0).obstacle, Obstacle::kBinMap);
  // Without the fill the unseen inside would look free: that is what the fill prevents.
  EXPECT_FALSE(surface_scratch.collides({at(bin, 0.05, 0.0, 0.05)}));
  // Above the part and beside it (above the floor) the finger is free in both.
  EXPECT_FALSE(scratch.collides({at(bin, 0.05, 0.0, 0.13)}));
  EXPECT_FALSE(scratch.collides({at(bin, -0.1, 0.0, 0.03)}));
}

TEST(CollisionWorld, TargetClearingLetsTheToolTouchItsPartWhileTheNeighbourBlocks) {
  const BinGeometry bin = test_bin();
  const BinMap map = map_of(bin, two_parts);
  const Pose base_from_target = at(bin, 0.0375, 0.0, 0.04125);
  const BinMap cleared = map.without_object(*box_mesh({0.06, 0.06, 0.0825}), base_from_target, 0.003);
  const CollisionWorld world = CollisionWorld(bin, {}, map).with_target_map(cleared);
  // The tool's pad 2 x 2 x 2 cm pressed 4.5 mm into the target's top.
  const BodySet bodies({box_body("pad", {0.02, 0.02, 0.02}), box_body("link", {0.02, 0.02, 0.02})});
  CollisionScratch scratch(world, bodies);
  const Pose far_away = at(bin, 0.0, 0.0, 0.5);
  const Pose on_target = at(bin, 0.0375, 0.0, 0.078 + 0.01);
  const Pose on_neighbour = at(bin, -0.0375, 0.0, 0.078 + 0.01);
  const std::vector<uint32_t> pad_touches{kBodyTouchesTarget, kBodyDefault};
  EXPECT_TRUE(scratch.collides({on_target, far_away}));  // full map: the part is there
  EXPECT_FALSE(scratch.collides({on_target, far_away}, pad_touches));
  CollisionReport report;
  EXPECT_TRUE(scratch.collides({on_neighbour, far_away}, pad_touches, &report));
  EXPECT_EQ(report.contacts.at(0).obstacle, Obstacle::kBinMap);
  // Only the flagged body sees the cleared map.
  EXPECT_TRUE(scratch.collides({far_away, on_target}, pad_touches));
  // Down the 15 mm gap between the parts, the 2 cm pad reaches 2.5 mm into each: the
  // target's side is cleared, the neighbour's still blocks; shifted 12.5 mm towards the
  // target it overlaps only the cleared region.
  report.clear();
  EXPECT_TRUE(scratch.collides({at(bin, 0.0, 0.0, 0.05), far_away}, pad_touches, &report));
  EXPECT_EQ(report.contacts.at(0).obstacle, Obstacle::kBinMap);
  EXPECT_FALSE(scratch.collides({at(bin, 0.0125, 0.0, 0.05), far_away}, pad_touches));
}

TEST(CollisionWorld, ReportListsEveryCollidingBodyInOrder) {
  const BinGeometry bin = test_bin();
  const CollisionWorld world(bin, {}, map_of(bin, one_part));
  const BodySet bodies({box_body("a", {0.02, 0.02, 0.02}), box_body("b", {0.02, 0.02, 0.02}),
                        box_body("c", {0.02, 0.02, 0.02})});
  CollisionScratch scratch(world, bodies);
  CollisionReport report;
  EXPECT_TRUE(scratch.collides({at(bin, 0.05, 0.0, 0.05), at(bin, 0.0, 0.0, 0.4), at(bin, -0.205, 0.0, 0.1)}, {}, &report));
  ASSERT_EQ(report.contacts.size(), 2u);
  EXPECT_EQ(report.contacts[0].body, 0u);
  EXPECT_EQ(report.contacts[0].obstacle, Obstacle::kBinMap);
  EXPECT_EQ(report.contacts[1].body, 2u);
  EXPECT_EQ(report.contacts[1].obstacle_name, "bin_wall_x_neg");
  EXPECT_GT(report.fcl_calls, 0u);
  EXPECT_THROW(scratch.collides({at(bin, 0, 0, 0)}), std::invalid_argument);
}

TEST(CollisionWorld, BodiesCollideUnlessThePairIsAllowed) {
  const BinGeometry bin = test_bin();
  const CollisionWorld world(bin, {}, BinMap(bin));
  const BodySet bodies({box_body("upper_arm", {0.1, 0.05, 0.05}), box_body("forearm", {0.1, 0.05, 0.05}),
                        Body{"tool", {{"cup", Cylinder{0.02, 0.05}, Pose::Identity()}}}});
  CollisionScratch scratch(world, bodies);
  const Pose a = at(bin, 0.0, 0.0, 0.5), b = at(bin, 0.09, 0.0, 0.5), c = at(bin, 0.5, 0.0, 0.5);
  AllowedPairs none(3);
  std::pair<size_t, size_t> pair{9, 9};
  EXPECT_TRUE(scratch.bodies_collide({a, b, c}, none, &pair));
  EXPECT_EQ(pair, std::make_pair(size_t{0}, size_t{1}));
  AllowedPairs adjacent(3);
  adjacent.allow(1, 0);
  EXPECT_FALSE(scratch.bodies_collide({a, b, c}, adjacent));
  EXPECT_TRUE(scratch.bodies_collide({a, b, at(bin, 0.0, 0.0, 0.54)}, adjacent, &pair));
  EXPECT_EQ(pair, std::make_pair(size_t{0}, size_t{2}));
}

TEST(CollisionWorld, DegenerateShapesAreInputErrors) {
  EXPECT_THROW(BodySet({box_body("flat", {0.1, 0.0, 0.1})}), InputError);
  EXPECT_THROW(BodySet({Body{"m", {{"empty", Mesh{std::make_shared<TriangleMesh>()}, Pose::Identity()}}}}), InputError);
  auto bad = std::make_shared<TriangleMesh>(*box_mesh({0.1, 0.1, 0.1}));
  bad->triangles[0][1] = 99;
  EXPECT_THROW(BodySet({Body{"m", {{"bad", Mesh{bad}, Pose::Identity()}}}}), InputError);
  const BinGeometry bin = test_bin();
  EXPECT_THROW(CollisionWorld(bin, {{"neg", Sphere{-1}, Pose::Identity()}}, BinMap(bin)), InputError);
}

// --- Oracle: the octree query against every occupied leaf as a box ------------------------

// Separating-axis test of an oriented box (centre c, rotation R, half extents h) against
// an axis-aligned box (centre a, half extents e): 15 axes (Gottschalk et al. 1996).
bool obb_overlaps_aabb(const Eigen::Vector3d& c, const Eigen::Matrix3d& R, const Eigen::Vector3d& h,
                       const Eigen::Vector3d& a, const Eigen::Vector3d& e) {
  const Eigen::Vector3d d = c - a;
  std::vector<Eigen::Vector3d> axes = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(),
                                       R.col(0), R.col(1), R.col(2)};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d n = Eigen::Vector3d::Unit(i).cross(R.col(j));
      if (n.norm() > 1e-9) axes.push_back(n.normalized());
    }
  for (const auto& n : axes) {
    const double ra = e.x() * std::abs(n.x()) + e.y() * std::abs(n.y()) + e.z() * std::abs(n.z());
    const double rb = h.x() * std::abs(n.dot(R.col(0))) + h.y() * std::abs(n.dot(R.col(1))) + h.z() * std::abs(n.dot(R.col(2)));
    if (std::abs(n.dot(d)) > ra + rb) return false;
  }
  return true;
}

struct RandomBody {
  Shape shape;
  Pose base_from_body;
};

std::string describe(const RandomBody& b, const BinGeometry& bin) {
  std::ostringstream s;
  s.precision(17);
  s << "shape index " << b.shape.index() << ", bin_from_body:\n" << (bin.base_from_bin.inverse() * b.base_from_body).matrix();
  return s.str();
}

// Both narrow phases (binpick's voxel pyramid and FCL's octree, for every kind of shape,
// triangle meshes included) against FCL on each occupied leaf as a box, and boxes also
// against a separating-axis test written here.
TEST(CollisionWorldOracle, OctreeQueryMatchesPerVoxelBoxes) {
  const BinGeometry bin = test_bin();
  const Pose base_from_sensor = sensor_above_bin(bin, 0.6);
  SyntheticBinOptions o;
  o.width = 200;
  o.height = 150;
  o.focal_px = 170;
  o.box_count = 12;
  o.seed = 21;
  const BinMap map = BinMap::build(make_synthetic_bin_scan(bin, base_from_sensor, o).cloud_in_sensor, base_from_sensor, bin);
  const CollisionWorld world(bin, {}, map);
  const std::vector<MapVoxel> leaves = map.occupied_leaves();
  ASSERT_GT(leaves.size(), 100u);
  const Eigen::AlignedBox3d bounds = map.occupied_bounds_in_bin();

  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(0, 1);
  int hits = 0, misses = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const double s1 = 0.005 + 0.05 * u(rng), s2 = 0.005 + 0.05 * u(rng), s3 = 0.005 + 0.05 * u(rng);
    Shape shape;
    switch (trial % 6) {
      case 0: shape = Box{Eigen::Vector3d(s1, s2, s3)}; break;
      case 1: shape = Cylinder{s1 / 2, s2}; break;
      case 2: shape = Sphere{s1 / 2}; break;
      case 3: shape = Capsule{s1 / 2, s2}; break;
      case 4: shape = Mesh{box_mesh(Eigen::Vector3d(s1, s2, s3)), true}; break;  // a convex hull
      default: {
        // Triangles: a tetrahedron off the body's origin, which fills only a sixth of its
        // bounding box, so a test of the box alone would be caught.
        auto m = std::make_shared<TriangleMesh>();
        const Eigen::Vector3d o(0.5 * s3, -0.3 * s1, 0.2 * s2);
        m->vertices = {o, o + Eigen::Vector3d(3 * s1, 0, 0), o + Eigen::Vector3d(0, 3 * s2, 0), o + Eigen::Vector3d(0, 0, 3 * s3)};
        m->triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
        shape = Mesh{m, false};
        break;
      }
    }
    Pose bin_from_body = Pose::Identity();
    const Eigen::Quaterniond q(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
    bin_from_body.linear() = q.normalized().toRotationMatrix();
    for (int a = 0; a < 3; ++a) {
      bin_from_body.translation()[a] = bounds.min()[a] - 0.02 + u(rng) * (bounds.sizes()[a] + 0.04);
    }
    const RandomBody body{shape, bin.base_from_bin * bin_from_body};
    const BodySet bodies({Body{"b", {{"b", shape, Pose::Identity()}}}});
    CollisionScratch scratch(world, bodies);
    const bool fast = scratch.collides({body.base_from_body}, {kBodyIgnoresBin});
    scratch.set_fcl_only(true);
    const bool via_fcl = scratch.collides({body.base_from_body}, {kBodyIgnoresBin});

    // Brute force over the leaves, each an FCL box; boxes also by the separating axes.
    std::shared_ptr<fcl::CollisionGeometryd> g;
    if (const auto* b = std::get_if<Box>(&shape)) g = std::make_shared<fcl::Boxd>(b->size);
    if (const auto* c = std::get_if<Cylinder>(&shape)) g = std::make_shared<fcl::Cylinderd>(c->radius, c->length);
    if (const auto* s = std::get_if<Sphere>(&shape)) g = std::make_shared<fcl::Sphered>(s->radius);
    if (const auto* k = std::get_if<Capsule>(&shape)) g = std::make_shared<fcl::Capsuled>(k->radius, k->length);
    fcl::Transform3d oracle_from_body = fcl::Transform3d::Identity();
    if (const auto* m = std::get_if<Mesh>(&shape); m && m->convex) {
      // The hull as the box it is: FCL's box test is the oracle for binpick's GJK path.
      Eigen::AlignedBox3d b;
      for (const auto& v : m->mesh->vertices) b.extend(v);
      g = std::make_shared<fcl::Boxd>(b.sizes());
      oracle_from_body.translation() = b.center();
    } else if (m) {
      // The triangles themselves, one FCL mesh against each voxel.
      std::vector<fcl::Triangle> tris;
      for (const auto& t : m->mesh->triangles) tris.emplace_back(t[0], t[1], t[2]);
      auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
      model->beginModel(static_cast<int>(tris.size()), static_cast<int>(m->mesh->vertices.size()));
      model->addSubModel(m->mesh->vertices, tris);
      model->endModel();
      g = model;
    }
    const fcl::Transform3d bin_from_oracle = bin_from_body * oracle_from_body;
    bool oracle = false, sat = false;
    for (const MapVoxel& v : leaves) {
      fcl::Boxd voxel(Eigen::Vector3d::Constant(v.size));
      fcl::Transform3d tf = fcl::Transform3d::Identity();
      tf.translation() = v.centre_in_bin;
      fcl::CollisionRequestd request;
      fcl::CollisionResultd result;
      fcl::collide(g.get(), bin_from_oracle, &voxel, tf, request, result);
      oracle = oracle || result.isCollision();
      if (const auto* b = std::get_if<Box>(&shape)) {
        sat = sat || obb_overlaps_aabb(bin_from_body.translation(), bin_from_body.linear(), b->size / 2, v.centre_in_bin,
                                       Eigen::Vector3d::Constant(v.size / 2));
      }
    }
    ASSERT_EQ(fast, oracle) << "trial " << trial << ": " << describe(body, bin);
    ASSERT_EQ(via_fcl, oracle) << "trial " << trial << ": " << describe(body, bin);
    if (std::holds_alternative<Box>(shape)) {
      ASSERT_EQ(fast, sat) << "trial " << trial << ": " << describe(body, bin);
    }
    (fast ? hits : misses)++;
  }
  // Both outcomes occur often enough for the comparison to mean something.
  EXPECT_GT(hits, 80);
  EXPECT_GT(misses, 80);
}

TEST(CollisionWorldOracle, MeshAndConvexHullBodiesAgreeWithTheSameBox) {
  const BinGeometry bin = test_bin();
  const CollisionWorld world(bin, {}, map_of(bin, one_part));
  const Eigen::Vector3d size(0.03, 0.02, 0.05);
  const BodySet as_box({box_body("box", size)});
  const BodySet as_mesh({Body{"mesh", {{"mesh", Mesh{box_mesh(size)}, Pose::Identity()}}}});
  const BodySet as_hull({Body{"hull", {{"hull", Mesh{box_mesh(size), true}, Pose::Identity()}}}});
  CollisionScratch box_scratch(world, as_box), mesh_scratch(world, as_mesh), hull_scratch(world, as_hull);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  int hits = 0;
  for (int i = 0; i < 300; ++i) {
    Pose p = at(bin, -0.2 + 0.4 * u(rng), -0.15 + 0.3 * u(rng), 0.15 * u(rng));
    p.linear() = p.linear() * Eigen::Quaterniond(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5).normalized().toRotationMatrix();
    const bool b = box_scratch.collides({p});
    ASSERT_EQ(b, mesh_scratch.collides({p})) << i;
    ASSERT_EQ(b, hull_scratch.collides({p})) << i;
    hits += b;
  }
  EXPECT_GT(hits, 30);
  EXPECT_LT(hits, 270);
}

// --- Thread safety -------------------------------------------------------------------------

TEST(CollisionWorldThreads, ConcurrentQueriesMatchSequentialResults) {
  const BinGeometry bin = test_bin();
  const BinMap map = map_of(bin, two_parts);
  const BinMap cleared = map.without_object(*box_mesh({0.06, 0.06, 0.0825}), at(bin, 0.0375, 0.0, 0.04125), 0.003);
  const CollisionWorld world = CollisionWorld(bin, {}, map).with_target_map(cleared);
  const BodySet bodies({box_body("link", {0.04, 0.04, 0.1}),
                        Body{"tool", {{"pad", Cylinder{0.015, 0.03}, Pose::Identity()},
                                      {"mesh", Mesh{box_mesh({0.02, 0.02, 0.02})}, Pose(Eigen::Translation3d(0, 0, 0.03))}}}});
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<std::vector<Pose>> states;
  for (int i = 0; i < 400; ++i) {
    states.push_back({at(bin, -0.25 + 0.5 * u(rng), -0.2 + 0.4 * u(rng), 0.3 * u(rng)),
                      at(bin, -0.25 + 0.5 * u(rng), -0.2 + 0.4 * u(rng), 0.15 * u(rng))});
  }
  const std::vector<uint32_t> flags{kBodyDefault, kBodyTouchesTarget};
  std::vector<int> expected;
  {
    CollisionScratch scratch(world, bodies);
    for (const auto& s : states) {
      CollisionReport r;
      const bool hit = scratch.collides(s, flags, &r);
      expected.push_back(hit ? static_cast<int>(1 + r.contacts.size() + 10 * r.contacts[0].body) : 0);
    }
  }
  ASSERT_GT(std::count(expected.begin(), expected.end(), 0), 20);
  ASSERT_LT(std::count(expected.begin(), expected.end(), 0), 380);
  constexpr int kThreads = 4;
  std::vector<std::vector<int>> got(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      CollisionScratch scratch(world, bodies);
      for (int round = 0; round < 3; ++round) {
        got[t].clear();
        for (size_t i = 0; i < states.size(); ++i) {
          const auto& s = states[(i + 37 * t) % states.size()];
          CollisionReport r;
          const bool hit = scratch.collides(s, flags, &r);
          got[t].push_back(hit ? static_cast<int>(1 + r.contacts.size() + 10 * r.contacts[0].body) : 0);
        }
      }
    });
  }
  for (auto& th : threads) th.join();
  for (int t = 0; t < kThreads; ++t) {
    for (size_t i = 0; i < states.size(); ++i) {
      ASSERT_EQ(got[t][i], expected[(i + 37 * t) % states.size()]) << "thread " << t << " state " << i;
    }
  }
}

}  // namespace
}  // namespace binpick
