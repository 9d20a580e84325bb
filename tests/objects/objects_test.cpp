#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "binpick/core/error.h"
#include "binpick/objects/object_model.h"
#include "objects/catalog.h"
#include "support/scratch.h"

namespace binpick {
namespace {

namespace fs = std::filesystem;

std::string source(const std::string& rel) { return std::string(BINPICK_SOURCE_DIR) + "/" + rel; }

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path temp_dir(const std::string& tag) { return testing::scratch_dir(tag); }

// The committed objects/ are exactly the generator's output.
TEST(Catalog, CommittedObjectsAreTheGeneratorsOutput) {
  const fs::path out = temp_dir("regen");
  catalog::write_object(catalog::make_t_part(), (out / "t_part").string());
  catalog::write_object(catalog::make_bent_sheet(), (out / "bent_sheet").string());
  for (const char* obj : {"t_part", "bent_sheet"}) {
    for (const auto& e : fs::directory_iterator(out / obj)) {
      const fs::path committed = fs::path(source("objects")) / obj / e.path().filename();
      ASSERT_TRUE(fs::exists(committed)) << committed;
      EXPECT_EQ(slurp(e.path()), slurp(committed)) << committed << " differs from the generator's output";
    }
  }
}

TEST(Catalog, SetSizesAndPrioritiesAsInThePaper) {
  const ObjectModel t = load_object_model(source("objects/t_part/object.yaml"));
  const ObjectModel s = load_object_model(source("objects/bent_sheet/object.yaml"));
  EXPECT_EQ(t.grasps.grasps.size(), 163u);
  EXPECT_EQ(s.grasps.grasps.size(), 263u);
  for (const ObjectModel* m : {&t, &s}) {
    int levels[4] = {0, 0, 0, 0};
    for (const Grasp& g : m->grasps.grasps) ++levels[g.priority];
    EXPECT_GT(levels[1], 0);
    EXPECT_GT(levels[2], 0);
    EXPECT_GT(levels[3], 0);
  }
  // Both grippers of platform 1 are used, the cup only on platform 2.
  int narrow = 0;
  for (const Grasp& g : t.grasps.grasps) narrow += g.tool == "narrow" ? 1 : 0;
  EXPECT_GT(narrow, 0);
  EXPECT_LT(narrow, 163);
  for (const Grasp& g : s.grasps.grasps) EXPECT_EQ(g.tool, "suction");
  // Meshes are in metres and about the parts' size.
  EXPECT_NEAR((t.mesh_max() - t.mesh_min()).x(), 0.080, 1e-9);
  EXPECT_GT(t.mass_kg, 0.1);
}

// No two grasps of a set are the same pose with the same tool.
TEST(Catalog, NoDuplicateGrasps) {
  for (const char* obj : {"objects/t_part/object.yaml", "objects/bent_sheet/object.yaml"}) {
    const ObjectModel m = load_object_model(source(obj));
    for (size_t i = 0; i < m.grasps.grasps.size(); ++i) {
      for (size_t j = i + 1; j < m.grasps.grasps.size(); ++j) {
        const Grasp& a = m.grasps.grasps[i];
        const Grasp& b = m.grasps.grasps[j];
        const bool same = a.tool == b.tool && translation_distance(a.object_from_tcp, b.object_from_tcp) < 1e-9 &&
                          rotation_distance(a.object_from_tcp, b.object_from_tcp) < 1e-9;
        EXPECT_FALSE(same) << a.id << " == " << b.id;
      }
    }
  }
}

TEST(GraspDatabase, SaveLoadRoundTrip) {
  GraspDatabase db = load_grasp_database(source("objects/t_part/grasps.yaml"));
  db.priority_set = "updated-1";
  db.priority_levels = static_cast<int>(db.grasps.size());
  for (size_t i = 0; i < db.grasps.size(); ++i) db.grasps[i].priority = static_cast<int>(i) + 1;
  db.grasps[3].prior_success = 0.625;
  db.grasps[4].success_estimate = 0.4375;
  db.provenance = GraspProvenance{"eq3", "log.sqlite", 1029, 10, 0.52, "2026-12-13T00:00:00Z", "baseline", "level"};
  const fs::path out = temp_dir("roundtrip") / "g.yaml";
  save_grasp_database(db, out.string());
  const GraspDatabase back = load_grasp_database(out.string());
  ASSERT_EQ(back.grasps.size(), db.grasps.size());
  EXPECT_EQ(back.priority_set, "updated-1");
  ASSERT_TRUE(back.provenance.has_value());
  EXPECT_EQ(back.provenance->attempts, 1029);
  EXPECT_EQ(*back.grasps[3].prior_success, 0.625);
  EXPECT_EQ(*back.grasps[4].success_estimate, 0.4375);
  EXPECT_EQ(back.provenance->fallback, "level");
  for (size_t i = 0; i < db.grasps.size(); ++i) {
    // Translations are written exactly; rotations go through a quaternion.
    EXPECT_EQ(back.grasps[i].object_from_tcp.translation(), db.grasps[i].object_from_tcp.translation()) << i;
    EXPECT_LT(rotation_distance(back.grasps[i].object_from_tcp, db.grasps[i].object_from_tcp), 1e-12) << i;
    EXPECT_EQ(back.grasps[i].priority, db.grasps[i].priority);
  }
}

struct BadDb {
  const char* tag;
  const char* from;
  const char* to;
  const char* expect;
};

class GraspDatabaseBadInput : public ::testing::TestWithParam<BadDb> {};

TEST_P(GraspDatabaseBadInput, NamesFileKeyAndProblem) {
  const BadDb& b = GetParam();
  std::string text = slurp(source("objects/t_part/grasps.yaml"));
  const size_t at = text.find(b.from);
  ASSERT_NE(at, std::string::npos) << b.from;
  text.replace(at, std::string(b.from).size(), b.to);
  const fs::path p = temp_dir(b.tag) / "grasps.yaml";
  std::ofstream(p) << text;
  try {
    load_grasp_database(p.string());
    FAIL() << b.tag;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(p.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find(b.expect), std::string::npos) << msg;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, GraspDatabaseBadInput,
    ::testing::Values(BadDb{"dup", "id: t002", "id: t001", "duplicate grasp id 't001'"},
                      BadDb{"priority", "priority: 2", "priority: 7", "grasps[0].priority (line"},
                      BadDb{"quat", "quat_wxyz: [0, 0.7071067811865476, 0.7071067811865475, 0]",
                            "quat_wxyz: [0, 1.5, 0.7, 0]", "unit norm"},
                      BadDb{"approach", "approach_in_tcp: [0, 0, 1]", "approach_in_tcp: [0, 0, 2]", "unit vector"},
                      BadDb{"mm", "xyz: [-0.03, 0.015000000000000001, 0]", "xyz: [-30, 15, 0]", "millimetres"},
                      BadDb{"pregrasp", "pregrasp_distance: 0.06", "pregrasp_distance: 60", "pregrasp_distance"},
                      BadDb{"levels", "priority_levels: 3", "priority_levels: 0", "priority_levels"},
                      BadDb{"estimate", "    priority: 2\n", "    priority: 2\n    success_estimate: 1.5\n", "success_estimate"},
                      BadDb{"class", "    priority: 2\n", "    priority: 2\n    class_success_estimates: {\"+w\": 0.5}\n",
                            "unknown pose class '+w'"},
                      BadDb{"class_value", "    priority: 2\n", "    priority: 2\n    class_success_estimates: {\"+z\": 2}\n",
                            "class_success_estimates.+z"}),
    [](const ::testing::TestParamInfo<BadDb>& info) { return std::string(info.param.tag); });

TEST(GraspDatabase, UnknownToolIsReported) {
  const GraspDatabase db = load_grasp_database(source("objects/t_part/grasps.yaml"));
  try {
    check_grasp_tools(db, {"suction"}, "cell.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown tool 'wide'"), std::string::npos) << e.what();
  }
}

TEST(ObjectModel, FindsObjectsByNameOrPath) {
  const std::string dir = source("objects");
  EXPECT_EQ(find_object_file("t_part", {"/nonexistent", dir}), dir + "/t_part/object.yaml");
  EXPECT_EQ(find_object_file(dir + "/t_part/object.yaml", {}), dir + "/t_part/object.yaml");
  EXPECT_THROW(find_object_file("no_such_part", {dir}), InputError);
}

TEST(ObjectModel, MissingMeshNamesTheKey) {
  const fs::path d = temp_dir("nomesh");
  fs::copy_file(source("objects/t_part/grasps.yaml"), d / "grasps.yaml");
  std::ofstream(d / "object.yaml") << "name: t_part\nmesh: gone.ply\nmass_kg: 0.2\ngrasps: grasps.yaml\n";
  try {
    load_object_model((d / "object.yaml").string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mesh (line 2)"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos) << e.what();
  }
}

// --- Meshes whose faces or headers lie (each crashed Open3D or ran out of memory) ---

// The message load_mesh gives for `contents` written as `name` ("" when it loads).
std::string mesh_error(const std::string& name, const std::string& contents) {
  const fs::path d = temp_dir("mesh");
  std::ofstream(d / name, std::ios::binary) << contents;
  try {
    load_mesh((d / name).string());
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    return e.what();
  }
  return "";
}

std::string with_first_face(std::string ply, const std::string& face) {
  const size_t header_end = ply.find("end_header\n") + 11;
  // The first face line follows the vertex lines.
  size_t at = header_end;
  const int vertices = std::stoi(ply.substr(ply.find("element vertex ") + 15));
  for (int i = 0; i < vertices; ++i) at = ply.find('\n', at) + 1;
  const size_t end = ply.find('\n', at);
  return ply.replace(at, end - at, face);
}

TEST(Mesh, FaceWithAnOutOfRangeIndexIsRefusedInEveryFormat) {
  const std::string t_part = slurp(source("objects/t_part/t_part.ply"));
  ASSERT_EQ(mesh_error("t_part.ply", t_part), "");
  const std::string bad = mesh_error("t_part.ply", with_first_face(t_part, "4 0 1 2 99999"));
  EXPECT_NE(bad.find("vertex index 99999 out of range"), std::string::npos) << bad;

  // Binary PLY: the same mesh written by binpick's own writer, re-encoded.
  std::string bin = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                    "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const float v[9] = {0, 0, 0, 0.1f, 0, 0, 0, 0.1f, 0};
  bin.append(reinterpret_cast<const char*>(v), sizeof v);
  const unsigned char face[13] = {3, 0, 0, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0};
  ASSERT_EQ(mesh_error("b.ply", bin + std::string(reinterpret_cast<const char*>(face), sizeof face)), "");
  unsigned char bad_face[17] = {4, 0, 0, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0, 0x9f, 0x86, 0x01, 0};
  EXPECT_NE(mesh_error("b.ply", bin + std::string(reinterpret_cast<const char*>(bad_face), sizeof bad_face))
                .find("vertex index 99999 out of range"),
            std::string::npos);

  const std::string off = "OFF\n3 1 0\n0 0 0\n0.1 0 0\n0 0.1 0\n";
  ASSERT_EQ(mesh_error("m.off", off + "3 0 1 2\n"), "");
  EXPECT_NE(mesh_error("m.off", off + "4 0 1 2 99999\n").find("out of range"), std::string::npos);
  const std::string obj = "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\n";
  ASSERT_EQ(mesh_error("m.obj", obj + "f 1 2 3\n"), "");
  EXPECT_NE(mesh_error("m.obj", obj + "f 1 2 99999\n").find("line 4"), std::string::npos);
}

TEST(Mesh, HeaderDeclaringMoreThanTheFileHoldsIsRefusedBeforeAllocating) {
  std::string ply = slurp(source("objects/t_part/t_part.ply"));
  const size_t at = ply.find("element vertex ");
  ply.replace(at, ply.find('\n', at) - at, "element vertex 2147483648");
  EXPECT_NE(mesh_error("huge.ply", ply).find("is not a count this"), std::string::npos);
  EXPECT_NE(mesh_error("huge.off", "OFF\n2147483648 1 0\n0 0 0\n").find("counts that the file can hold"),
            std::string::npos);
  // Binary STL: the triangle count must match the file's length.
  std::string stl(84, '\0');
  stl[80] = '\xff';
  stl[81] = '\xff';
  stl[82] = '\xff';
  stl[83] = '\x7f';
  EXPECT_NE(mesh_error("huge.stl", stl).find("declares 2147483647 triangles"), std::string::npos);
}

}  // namespace
}  // namespace binpick
