// Collision meshes from a vendor-style support package: package:// resolution, every
// format and unit, convex hulls, the cache, SRDF pairs and the errors a user meets.
#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>

#include "binpick/core/error.h"
#include "binpick/kinematics/kinematic_chain.h"
#include "binpick/kinematics/robot_check.h"
#include "binpick/kinematics/srdf.h"
#include "kinematics/test_util.h"
#include "support/vendor_robot.h"

namespace binpick {
namespace {
namespace fs = std::filesystem;

const test::VendorPackage& package() { return test::process_vendor_package(BINPICK_SOURCE_DIR); }

UrdfOptions vendor_options(LinkCollision mode = LinkCollision::kConvexHull) {
  UrdfOptions o;
  o.tip_link = "flange";
  o.package_path = {package().root};
  o.collision = mode;
  return o;
}

Eigen::AlignedBox3d bounds_of(const LinkInfo& link) {
  Eigen::AlignedBox3d box;
  for (const PlacedShape& s : link.collision) {
    if (const auto* m = std::get_if<Mesh>(&s.shape)) {
      for (const auto& v : m->mesh->vertices) box.extend(s.parent_from_shape * v);
    } else if (const auto* b = std::get_if<Box>(&s.shape)) {
      for (int c = 0; c < 8; ++c) {
        const Eigen::Vector3d corner((c & 1 ? 0.5 : -0.5) * b->size.x(), (c & 2 ? 0.5 : -0.5) * b->size.y(),
                                     (c & 4 ? 0.5 : -0.5) * b->size.z());
        box.extend(s.parent_from_shape * corner);
      }
    } else if (const auto* y = std::get_if<Cylinder>(&s.shape)) {
      // The bundled cylinders lie along a link axis: their box is exact.
      for (int c = 0; c < 8; ++c) {
        const Eigen::Vector3d corner((c & 1 ? 1 : -1) * y->radius, (c & 2 ? 1 : -1) * y->radius,
                                     (c & 4 ? 0.5 : -0.5) * y->length);
        box.extend(s.parent_from_shape * corner);
      }
    }
  }
  return box;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(LinkGeometry, VendorPackageHasGeometryOnEveryMovingLink) {
  const KinematicChain chain = KinematicChain::from_urdf(package().urdf, vendor_options());
  EXPECT_EQ(chain.meshes_loaded(), 7);
  EXPECT_TRUE(chain.missing_meshes().empty());
  EXPECT_TRUE(chain.warnings().empty()) << chain.warnings().front();
  int moving_bodies = 0;
  for (const LinkInfo& l : chain.links()) {
    if (l.frame_only) {
      EXPECT_EQ(l.name, "flange");
      continue;
    }
    ASSERT_EQ(l.collision.size(), 1u) << l.name;
    const auto* m = std::get_if<Mesh>(&l.collision[0].shape);
    ASSERT_NE(m, nullptr) << l.name;
    EXPECT_TRUE(m->convex) << l.name;
    moving_bodies += l.moving ? 1 : 0;
  }
  EXPECT_EQ(moving_bodies, 6);
}

// Each link's mesh, whatever its format and unit, spans exactly the bundled URDF's
// primitives it was made from: a wrong COLLADA unit, a lost node transform, an ignored
// URDF scale or a y-up turn would each move or resize a box by centimetres or more.
TEST(LinkGeometry, EveryFormatAndUnitLandsWhereTheBundledPrimitivesAre) {
  const KinematicChain bundled = KinematicChain::from_urdf(test::kr5_urdf());
  for (LinkCollision mode : {LinkCollision::kMesh, LinkCollision::kConvexHull}) {
    const KinematicChain vendor = KinematicChain::from_urdf(package().urdf, vendor_options(mode));
    for (size_t i = 0; i < bundled.links().size(); ++i) {
      if (bundled.links()[i].collision.empty()) continue;
      const Eigen::AlignedBox3d want = bounds_of(bundled.links()[i]);
      const Eigen::AlignedBox3d got = bounds_of(vendor.links()[i]);
      EXPECT_LT((want.min() - got.min()).cwiseAbs().maxCoeff(), 2e-6) << vendor.links()[i].name << " " << to_string(mode);
      EXPECT_LT((want.max() - got.max()).cwiseAbs().maxCoeff(), 2e-6) << vendor.links()[i].name << " " << to_string(mode);
    }
  }
}

TEST(LinkGeometry, MeshModeKeepsEveryTriangleAndHullsAreSmallerAndContainTheMesh) {
  const KinematicChain mesh = KinematicChain::from_urdf(package().urdf, vendor_options(LinkCollision::kMesh));
  const KinematicChain hull = KinematicChain::from_urdf(package().urdf, vendor_options(LinkCollision::kConvexHull));
  for (size_t i = 0; i < mesh.links().size(); ++i) {
    if (mesh.links()[i].collision.empty()) continue;
    const auto& m = std::get<Mesh>(mesh.links()[i].collision[0].shape);
    const auto& h = std::get<Mesh>(hull.links()[i].collision[0].shape);
    EXPECT_FALSE(m.convex);
    EXPECT_GE(m.mesh->triangles.size(), 500u) << mesh.links()[i].name;
    EXPECT_LE(m.mesh->triangles.size(), 3000u) << mesh.links()[i].name;
    EXPECT_LT(h.mesh->vertices.size(), m.mesh->vertices.size());
    // Every mesh vertex lies on the inner side of every hull face (outward or inward
    // orientation alike: the centroid tells which side is inside).
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (const auto& v : h.mesh->vertices) centroid += v;
    centroid /= static_cast<double>(h.mesh->vertices.size());
    for (const auto& t : h.mesh->triangles) {
      const Eigen::Vector3d a = h.mesh->vertices[t[0]];
      Eigen::Vector3d n = (h.mesh->vertices[t[1]] - a).cross(h.mesh->vertices[t[2]] - a);
      if (n.norm() < 1e-15) continue;
      n.normalize();
      if (n.dot(centroid - a) > 0) n = -n;
      for (const auto& v : m.mesh->vertices) ASSERT_LE(n.dot(v - a), 1e-9) << mesh.links()[i].name;
    }
  }
}

TEST(LinkGeometry, ProcessedMeshesAreCachedPerFileScaleAndMode) {
  const KinematicChain a = KinematicChain::from_urdf(package().urdf, vendor_options());
  const KinematicChain b = KinematicChain::from_urdf(package().urdf, vendor_options());
  const KinematicChain c = KinematicChain::from_urdf(package().urdf, vendor_options(LinkCollision::kMesh));
  const auto mesh_of = [](const KinematicChain& k) { return std::get<Mesh>(k.links()[1].collision[0].shape).mesh.get(); };
  EXPECT_EQ(mesh_of(a), mesh_of(b));
  EXPECT_NE(mesh_of(a), mesh_of(c));
  // A file that changes is read again.
  const fs::path copy = fs::path(package().root) / "cache_test";
  fs::remove_all(copy);
  fs::create_directories(copy);
  fs::copy(package().package_dir, copy / "kr5_support", fs::copy_options::recursive);
  UrdfOptions o = vendor_options();
  o.package_path = {copy.string()};
  const std::string urdf = (copy / "kr5_support/urdf/kr5_sixx_r650.urdf").string();
  const KinematicChain before = KinematicChain::from_urdf(urdf, o);
  const fs::path stl = copy / "kr5_support/meshes/collision/link_5.stl";
  std::ofstream(stl, std::ios::app) << "solid extra\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0.5\nvertex 0.01 0 0.5\n"
                                       "vertex 0 0.01 0.5\nendloop\nendfacet\nendsolid extra\n";
  const KinematicChain after = KinematicChain::from_urdf(urdf, o);
  EXPECT_NE(std::get<Mesh>(before.links()[5].collision[0].shape).mesh.get(),
            std::get<Mesh>(after.links()[5].collision[0].shape).mesh.get());
  EXPECT_GT(bounds_of(after.links()[5]).max().z(), 0.49);
}

TEST(LinkGeometry, WithoutThePackagePathTheErrorNamesTheUriAndWhereItLooked) {
  UrdfOptions o = vendor_options();
  o.package_path = {"/nonexistent/ws/src"};
  const std::string e = error_of([&] { KinematicChain::from_urdf(package().urdf, o); });
  EXPECT_NE(e.find(package().urdf), std::string::npos) << e;
  EXPECT_NE(e.find("link 'base_link'"), std::string::npos) << e;
  EXPECT_NE(e.find("package 'kr5_support'"), std::string::npos) << e;
  EXPECT_NE(e.find("package://kr5_support/meshes/collision/base_link.obj"), std::string::npos) << e;
  EXPECT_NE(e.find("/nonexistent/ws/src"), std::string::npos) << e;
  EXPECT_NE(e.find("ROS_PACKAGE_PATH"), std::string::npos) << e;
}

TEST(LinkGeometry, AllowMissingMeshesListsTheLinksLeftWithoutGeometry) {
  UrdfOptions o = vendor_options();
  o.package_path.clear();
  o.allow_missing_meshes = true;
  const KinematicChain chain = KinematicChain::from_urdf(package().urdf, o);
  ASSERT_EQ(chain.missing_meshes().size(), 7u);
  EXPECT_EQ(chain.missing_meshes()[1].link, "link_1");
  EXPECT_EQ(chain.missing_meshes()[1].uri, "package://kr5_support/meshes/collision/link_1.stl");
  EXPECT_EQ(chain.warnings().size(), 7u);
  for (const LinkInfo& l : chain.links()) EXPECT_TRUE(l.collision.empty()) << l.name;
}

TEST(LinkGeometry, PackagesAreFoundBelowTheRootsOfRosPackagePath) {
  // ROS_PACKAGE_PATH names a workspace's src folder; the package sits two levels down.
  const fs::path ws = fs::path(package().root) / "ws";
  fs::remove_all(ws);
  fs::create_directories(ws / "src/vendor");
  fs::copy(package().package_dir, ws / "src/vendor/kuka_kr5_support", fs::copy_options::recursive);
  // A decoy with the right folder name but another package inside must not be taken.
  fs::create_directories(ws / "src/aaa/kr5_support");
  std::ofstream(ws / "src/aaa/kr5_support/package.xml") << "<package><name>something_else</name></package>";
  ::setenv("ROS_PACKAGE_PATH", ("/nonexistent:" + (ws / "src").string() + ":").c_str(), 1);
  const std::vector<std::string> dirs = ros_package_path();
  ::unsetenv("ROS_PACKAGE_PATH");
  ASSERT_EQ(dirs.size(), 2u);
  UrdfOptions o = vendor_options();
  o.package_path = dirs;
  const KinematicChain chain = KinematicChain::from_urdf(package().urdf, o);
  EXPECT_EQ(chain.meshes_loaded(), 7);
}

TEST(LinkGeometry, RelativePathsAndFileUrisResolve) {
  const std::string stl = package().package_dir + "/meshes/collision/link_1.stl";
  const std::string urdf = test::write_scratch("r.urdf", R"(<robot name="r">
  <link name="a"><collision><geometry><mesh filename="file://)" + stl + R"("/></geometry></collision></link>
  <link name="b"><collision><geometry><mesh filename="link_1.stl"/></geometry></collision></link>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
</robot>)");
  fs::copy_file(stl, fs::path(urdf).parent_path() / "link_1.stl", fs::copy_options::overwrite_existing);
  const KinematicChain chain = KinematicChain::from_urdf(urdf);
  EXPECT_EQ(chain.meshes_loaded(), 2);
}

TEST(LinkGeometryBadInput, EveryBadMeshIsAnErrorNamingTheFileAndTheLink) {
  const std::string dir = fs::path(test::write_scratch("placeholder", "")).parent_path().string();
  const auto urdf_with = [&](const std::string& file, const std::string& scale) {
    return test::write_scratch("m.urdf", R"(<robot name="r"><link name="a"/>
  <link name="b"><collision><geometry><mesh filename=")" + file + "\"" + scale + R"(/></geometry></collision></link>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/></joint></robot>)");
  };
  std::ofstream(dir + "/empty.stl");
  std::ofstream(dir + "/garbage.dae") << "<COLLADA><library_geometries><geometry><mesh><source";
  std::ofstream(dir + "/part.step") << "ISO-10303-21;";
  struct Case {
    std::string file, scale, says;
  };
  const std::vector<Case> cases = {
      {"empty.stl", "", "empty"},
      {"garbage.dae", "", "cannot read mesh"},
      {"part.step", "", "unknown collision mesh type '.step'"},
      {"missing.stl", "", "missing.stl"},
      {"http://example.com/a.stl", "", "unsupported URI scheme"},
      {"file://relative/a.stl", "", "not an absolute file:// URI"},
      // link_3 is written in millimetres: without its scale it is 400 m long.
      {package().package_dir + "/meshes/collision/link_3.stl", "", "millimetres"},
      {package().package_dir + "/meshes/collision/link_3.stl", " scale=\"0 0 0\"", "scale"},
  };
  for (const Case& c : cases) {
    const std::string urdf = urdf_with(c.file, c.scale);
    const std::string e = error_of([&] { KinematicChain::from_urdf(urdf); });
    EXPECT_NE(e.find(urdf), std::string::npos) << c.file << ": " << e;
    EXPECT_NE(e.find("link 'b'"), std::string::npos) << c.file << ": " << e;
    EXPECT_NE(e.find(c.says), std::string::npos) << c.file << ": " << e;
  }
}

// assimp's COLLADA reader loops forever on a stray byte in an index list and misreads
// whitespace before the first number; binpick checks and trims numeric elements first.
TEST(LinkGeometryBadInput, ColladaNumbersAreCheckedAndTrimmedBeforeAssimpReadsThem) {
  const std::string dae = package().package_dir + "/meshes/collision/link_4.dae";
  std::ifstream in(dae);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto urdf_for = [&](const std::string& name, const std::string& body) {
    const std::string mesh = test::write_scratch(name, body);
    return test::write_scratch(name + ".urdf", R"(<robot name="r"><link name="a"/>
  <link name="b"><collision><geometry><mesh filename=")" + mesh + R"("/></geometry></collision></link>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/></joint></robot>)");
  };
  UrdfOptions exact;
  exact.collision = LinkCollision::kMesh;
  const KinematicChain original = KinematicChain::from_urdf(urdf_for("original.dae", text), exact);
  // Line breaks and spaces around every list: the same mesh.
  std::string spaced = text;
  for (const std::string tag : {"<p>", "<float_array id=\"g-pos-array\" count=", "<matrix sid=\"transform\">"}) {
    const size_t at = spaced.find(tag);
    ASSERT_NE(at, std::string::npos) << tag;
    const size_t gt = spaced.find('>', at);
    spaced.insert(gt + 1, "\n   \t ");
  }
  const KinematicChain same = KinematicChain::from_urdf(urdf_for("spaced.dae", spaced), exact);
  const auto& a = *std::get<Mesh>(original.links()[1].collision[0].shape).mesh;
  const auto& b = *std::get<Mesh>(same.links()[1].collision[0].shape).mesh;
  ASSERT_EQ(a.triangles.size(), b.triangles.size());
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  for (size_t i = 0; i < a.vertices.size(); ++i) ASSERT_TRUE(a.vertices[i].isApprox(b.vertices[i], 1e-12)) << i;
  // A stray byte in the index list: refused at once, naming the line.
  std::string stray = text;
  const size_t p = stray.find("<p>") + 3;
  stray.insert(stray.find(' ', p), "\xe3");
  const std::string e = error_of([&] { KinematicChain::from_urdf(urdf_for("stray.dae", stray)); });
  EXPECT_NE(e.find("<p> holds a character that is not part of a number"), std::string::npos) << e;
  EXPECT_NE(e.find(": line "), std::string::npos) << e;
}

TEST(Srdf, ReadsDisabledPairsAndRefusesLinksTheUrdfDoesNotHave) {
  const KinematicChain chain = KinematicChain::from_urdf(package().urdf, vendor_options());
  const Srdf srdf = read_srdf(package().srdf, chain);
  ASSERT_EQ(srdf.disabled.size(), 7u);
  EXPECT_EQ(srdf.disabled[0].link1, "base_link");
  EXPECT_EQ(srdf.disabled[0].link2, "link_1");
  EXPECT_EQ(srdf.disabled[0].reason, "Adjacent");
  EXPECT_GT(srdf.disabled[0].line, 1);

  const std::string unknown = test::write_scratch(
      "u.srdf", "<robot name=\"r\">\n<disable_collisions link1=\"link_1\" link2=\"link_2\"/>\n"
                "<disable_collisions link1=\"link_1\" link2=\"gripper_finger\" reason=\"Never\"/>\n</robot>\n");
  std::string e = error_of([&] { read_srdf(unknown, chain); });
  EXPECT_NE(e.find(unknown + ": line 3"), std::string::npos) << e;
  EXPECT_NE(e.find("gripper_finger"), std::string::npos) << e;

  const std::string half = test::write_scratch("h.srdf", "<robot>\n<disable_collisions link1=\"link_1\"/>\n</robot>\n");
  e = error_of([&] { read_srdf(half, chain); });
  EXPECT_NE(e.find("line 2"), std::string::npos) << e;
  EXPECT_NE(e.find("link2"), std::string::npos) << e;

  const std::string broken = test::write_scratch("b.srdf", "<robot>\n<disable_collisions link1=\"a\"\n");
  e = error_of([&] { read_srdf(broken, chain); });
  EXPECT_NE(e.find("malformed XML"), std::string::npos) << e;
  const std::string other = test::write_scratch("o.srdf", "<launch/>\n");
  e = error_of([&] { read_srdf(other, chain); });
  EXPECT_NE(e.find("root element must be <robot>"), std::string::npos) << e;
}

TEST(RobotCheck, ReportsTheCollisionModel) {
  RobotCheckOptions o;
  o.tip_link = "flange";
  o.samples = 20;
  o.package_path = {package().root};
  o.srdf = package().srdf;
  const RobotCheckReport r = check_robot(package().urdf, o);
  EXPECT_EQ(r.collision.moving_links, 6);
  EXPECT_EQ(r.collision.links_with_geometry, 6);
  EXPECT_EQ(r.collision.meshes_loaded, 7);
  EXPECT_EQ(r.collision.shapes, 7);
  EXPECT_EQ(r.collision.disabled_pairs, 7);
  EXPECT_TRUE(r.collision.missing.empty());
  EXPECT_NE(robot_check_json(r).find("\"links_with_geometry\": 6"), std::string::npos);

  o.package_path.clear();
  const RobotCheckReport bare = check_robot(package().urdf, o);
  EXPECT_EQ(bare.collision.links_with_geometry, 0);
  ASSERT_EQ(bare.collision.missing.size(), 7u);
  EXPECT_TRUE(bare.passed);  // the kinematics are fine; the report says what is missing
}

}  // namespace
}  // namespace binpick
