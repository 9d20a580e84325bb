#include "support/vendor_robot.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "binpick/kinematics/kinematic_chain.h"
#include "support/scratch_root.h"

namespace binpick::test {
namespace {
namespace fs = std::filesystem;

struct Soup {
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector3i> t;
  int add(const Eigen::Vector3d& p) {
    v.push_back(p);
    return static_cast<int>(v.size()) - 1;
  }
};

// A box as 6 faces of n x n quads, outward.
void add_box(const Eigen::Vector3d& size, const Pose& pose, int n, Soup* s) {
  const Eigen::Vector3d h = size / 2;
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign : {-1, 1}) {
      const int u = (axis + 1) % 3, w = (axis + 2) % 3;
      const int first = static_cast<int>(s->v.size());
      for (int i = 0; i <= n; ++i) {
        for (int j = 0; j <= n; ++j) {
          Eigen::Vector3d p;
          p[axis] = sign * h[axis];
          p[u] = -h[u] + 2 * h[u] * i / n;
          p[w] = -h[w] + 2 * h[w] * j / n;
          s->add(pose * p);
        }
      }
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          const int a = first + i * (n + 1) + j, b = a + n + 1, c = b + 1, d = a + 1;
          if (sign > 0) {
            s->t.emplace_back(a, b, c);
            s->t.emplace_back(a, c, d);
          } else {
            s->t.emplace_back(a, c, b);
            s->t.emplace_back(a, d, c);
          }
        }
      }
    }
  }
}

// A cylinder along z: `segments` sides, `rings` bands, fan caps.
void add_cylinder(double r, double length, const Pose& pose, int segments, int rings, Soup* s) {
  const int first = static_cast<int>(s->v.size());
  for (int k = 0; k <= rings; ++k) {
    const double z = -length / 2 + length * k / rings;
    for (int i = 0; i < segments; ++i) {
      const double a = 2 * M_PI * i / segments;
      s->add(pose * Eigen::Vector3d(r * std::cos(a), r * std::sin(a), z));
    }
  }
  for (int k = 0; k < rings; ++k) {
    for (int i = 0; i < segments; ++i) {
      const int a = first + k * segments + i, b = first + k * segments + (i + 1) % segments;
      s->t.emplace_back(a, b, b + segments);
      s->t.emplace_back(a, b + segments, a + segments);
    }
  }
  const int bottom = s->add(pose * Eigen::Vector3d(0, 0, -length / 2));
  const int top = s->add(pose * Eigen::Vector3d(0, 0, length / 2));
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    s->t.emplace_back(bottom, first + j, first + i);
    s->t.emplace_back(top, first + rings * segments + i, first + rings * segments + j);
  }
}

Soup link_soup(const LinkInfo& link, int segments) {
  Soup s;
  for (const PlacedShape& p : link.collision) {
    if (const auto* b = std::get_if<Box>(&p.shape)) {
      add_box(b->size, p.parent_from_shape, 8, &s);
    } else if (const auto* c = std::get_if<Cylinder>(&p.shape)) {
      add_cylinder(c->radius, c->length, p.parent_from_shape, segments, 6, &s);
    } else {
      throw std::runtime_error("vendor package: unexpected shape on link " + link.name);
    }
  }
  return s;
}

void write(const fs::path& path, const std::string& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out << bytes;
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

std::string stl_binary(const Soup& s, double unit) {
  std::string out(80, ' ');
  out.replace(0, 22, "binpick vendor package");
  auto put_u32 = [&](std::uint32_t x) { out.append(reinterpret_cast<const char*>(&x), 4); };
  auto put_f = [&](double x) {
    const float f = static_cast<float>(x);
    out.append(reinterpret_cast<const char*>(&f), 4);
  };
  put_u32(static_cast<std::uint32_t>(s.t.size()));
  for (const auto& t : s.t) {
    const Eigen::Vector3d n = (s.v[t[1]] - s.v[t[0]]).cross(s.v[t[2]] - s.v[t[0]]).normalized();
    for (int k = 0; k < 3; ++k) put_f(n[k]);
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) put_f(s.v[t[c]][k] / unit);
    out.append(2, '\0');
  }
  return out;
}

std::string stl_ascii(const Soup& s, const std::string& name) {
  std::ostringstream out;
  out.precision(9);
  out << "solid " << name << "\n";
  for (const auto& t : s.t) {
    const Eigen::Vector3d n = (s.v[t[1]] - s.v[t[0]]).cross(s.v[t[2]] - s.v[t[0]]).normalized();
    out << "  facet normal " << n.x() << " " << n.y() << " " << n.z() << "\n    outer loop\n";
    for (int c = 0; c < 3; ++c) out << "      vertex " << s.v[t[c]].x() << " " << s.v[t[c]].y() << " " << s.v[t[c]].z() << "\n";
    out << "    endloop\n  endfacet\n";
  }
  out << "endsolid " << name << "\n";
  return out.str();
}

std::string obj(const Soup& s) {
  std::ostringstream out;
  out.precision(9);
  out << "# binpick vendor package\no base_link\n";
  for (const auto& v : s.v) out << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const auto& t : s.t) out << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  return out.str();
}

// COLLADA 1.4.1 in `unit` metres per file unit; the geometry is written shifted by
// -offset and the node's matrix moves it back, so a reader must apply both.
std::string dae(const Soup& s, double unit, const Eigen::Vector3d& offset) {
  std::ostringstream out;
  out.precision(9);
  out << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
         "<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">\n"
         "  <asset><unit name=\"unit\" meter=\""
      << unit << "\"/><up_axis>Z_UP</up_axis></asset>\n"
      << "  <library_geometries><geometry id=\"g\" name=\"g\"><mesh>\n"
      << "    <source id=\"g-pos\"><float_array id=\"g-pos-array\" count=\"" << 3 * s.v.size() << "\">";
  for (const auto& v : s.v) {
    const Eigen::Vector3d p = (v - offset) / unit;
    out << p.x() << " " << p.y() << " " << p.z() << " ";
  }
  out << "</float_array>\n      <technique_common><accessor source=\"#g-pos-array\" count=\"" << s.v.size()
      << "\" stride=\"3\"><param name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/>"
         "<param name=\"Z\" type=\"float\"/></accessor></technique_common></source>\n"
         "    <vertices id=\"g-vtx\"><input semantic=\"POSITION\" source=\"#g-pos\"/></vertices>\n"
         "    <triangles count=\""
      << s.t.size() << "\"><input semantic=\"VERTEX\" source=\"#g-vtx\" offset=\"0\"/><p>";
  for (const auto& t : s.t) out << t[0] << " " << t[1] << " " << t[2] << " ";
  const Eigen::Vector3d o = offset / unit;
  out << "</p></triangles>\n  </mesh></geometry></library_geometries>\n"
         "  <library_visual_scenes><visual_scene id=\"scene\"><node id=\"n\" name=\"n\"><matrix sid=\"transform\">1 0 0 "
      << o.x() << " 0 1 0 " << o.y() << " 0 0 1 " << o.z()
      << " 0 0 0 1</matrix><instance_geometry url=\"#g\"/></node></visual_scene></library_visual_scenes>\n"
         "  <scene><instance_visual_scene url=\"#scene\"/></scene>\n</COLLADA>\n";
  return out.str();
}

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void replace_once(std::string* text, const std::string& from, const std::string& to) {
  const size_t at = text->find(from);
  if (at == std::string::npos) throw std::runtime_error("vendor package: '" + from + "' not found");
  text->replace(at, from.size(), to);
}

}  // namespace

VendorPackage write_vendor_package(const std::string& root, const std::string& source_dir, int segments) {
  const fs::path src(source_dir);
  const fs::path pkg = fs::path(root) / "kr5_support";
  const KinematicChain bundled = KinematicChain::from_urdf((src / "robots/kr5_sixx_r650.urdf").string());

  struct Format {
    std::string file;
    std::string scale;  // URDF scale attribute, "" for none
  };
  const std::map<std::string, Format> formats = {
      {"base_link", {"base_link.obj", ""}},       {"link_1", {"link_1.stl", ""}},
      {"link_2", {"link_2.dae", ""}},             {"link_3", {"link_3.stl", "0.001 0.001 0.001"}},
      {"link_4", {"link_4.dae", ""}},             {"link_5", {"link_5.stl", ""}},
      {"link_6", {"link_6.dae", ""}},
  };
  for (const LinkInfo& link : bundled.links()) {
    if (link.collision.empty()) continue;
    const Soup s = link_soup(link, segments);
    const fs::path out = pkg / "meshes/collision" / formats.at(link.name).file;
    if (link.name == "base_link") write(out, obj(s));
    if (link.name == "link_1") write(out, stl_binary(s, 1.0));
    if (link.name == "link_2") write(out, dae(s, 0.001, Eigen::Vector3d(0.01, -0.02, 0.005)));
    if (link.name == "link_3") write(out, stl_binary(s, 0.001));
    if (link.name == "link_4") write(out, dae(s, 1.0, Eigen::Vector3d(0.03, 0, 0)));
    if (link.name == "link_5") write(out, stl_ascii(s, link.name));
    if (link.name == "link_6") write(out, dae(s, 0.001, Eigen::Vector3d::Zero()));
  }

  // The URDF: the bundled one with each link's primitives replaced by its mesh.
  std::string urdf = read(src / "robots/kr5_sixx_r650.urdf");
  for (const auto& [name, format] : formats) {
    const std::string open = "<link name=\"" + name + "\">";
    const size_t a = urdf.find(open);
    const size_t b = a == std::string::npos ? a : urdf.find("</link>", a);
    if (b == std::string::npos) throw std::runtime_error("vendor package: link " + name + " not in the bundled URDF");
    const std::string uri = "package://kr5_support/meshes/collision/" + format.file;
    const std::string scale = format.scale.empty() ? "" : " scale=\"" + format.scale + "\"";
    const std::string body = open + "\n    <visual><geometry><mesh filename=\"" + uri + "\"" + scale +
                             "/></geometry></visual>\n    <collision><geometry><mesh filename=\"" + uri + "\"" + scale +
                             "/></geometry></collision>\n  ";
    urdf.replace(a, b - a, body);
  }
  replace_once(&urdf, "</robot>",
               "  <link name=\"base\"/>\n  <joint name=\"base_link-base\" type=\"fixed\"><parent link=\"base_link\"/>"
               "<child link=\"base\"/><origin xyz=\"0 0 0\" rpy=\"0 0 0\"/></joint>\n"
               "  <link name=\"tool0\"/>\n  <joint name=\"flange-tool0\" type=\"fixed\"><parent link=\"flange\"/>"
               "<child link=\"tool0\"/><origin xyz=\"0 0 0\" rpy=\"0 0 0\"/></joint>\n</robot>");
  write(pkg / "urdf/kr5_sixx_r650.urdf", urdf);
  write(pkg / "package.xml",
        "<?xml version=\"1.0\"?>\n<package format=\"2\">\n  <name>kr5_support</name>\n  <version>0.1.0</version>\n"
        "  <description>KR5 sixx R650 support package (test fixture)</description>\n"
        "  <maintainer email=\"cell@example.com\">cell</maintainer>\n  <license>BSD</license>\n</package>\n");
  std::string srdf =
      "<?xml version=\"1.0\"?>\n<robot name=\"kr5_sixx_r650\">\n  <group name=\"manipulator\">"
      "<chain base_link=\"base_link\" tip_link=\"tool0\"/></group>\n";
  const char* links[] = {"base_link", "link_1", "link_2", "link_3", "link_4", "link_5", "link_6"};
  for (int i = 0; i + 1 < 7; ++i) {
    srdf += std::string("  <disable_collisions link1=\"") + links[i] + "\" link2=\"" + links[i + 1] +
            "\" reason=\"Adjacent\"/>\n";
  }
  // As a setup assistant finds it: the upper arm's end and the forearm overlap at the
  // default pose (the bundled primitives do too), so the pair is never checked.
  srdf += "  <disable_collisions link1=\"link_2\" link2=\"link_4\" reason=\"Default\"/>\n";
  srdf += "</robot>\n";
  write(pkg / "config/kr5_sixx_r650.srdf", srdf);

  VendorPackage out;
  out.root = root;
  out.package_dir = pkg.string();
  out.urdf = (pkg / "urdf/kr5_sixx_r650.urdf").string();
  out.srdf = (pkg / "config/kr5_sixx_r650.srdf").string();
  std::string cell = read(src / "robots/platform1.cell.yaml");
  replace_once(&cell, "  calibration: platform1.calib.yaml", "  calibration: " + (src / "robots/platform1.calib.yaml").string());
  std::string without = cell;
  replace_once(&cell, "  urdf: kr5_sixx_r650.urdf",
               "  urdf: " + out.urdf + "\n  package_path: " + root + "\n  srdf: " + out.srdf);
  replace_once(&without, "  urdf: kr5_sixx_r650.urdf", "  urdf: " + out.urdf + "\n  srdf: " + out.srdf);
  out.cell = (fs::path(root) / "cells/platform1_vendor.cell.yaml").string();
  out.cell_no_path = (fs::path(root) / "cells/platform1_vendor_no_path.cell.yaml").string();
  write(out.cell, cell);
  write(out.cell_no_path, without);
  return out;
}

const VendorPackage& process_vendor_package(const std::string& source_dir) {
  static const VendorPackage p = [&] {
    const fs::path root = binpick::testing::process_scratch_root() / "vendor";
    fs::remove_all(root);
    return write_vendor_package(root.string(), source_dir);
  }();
  return p;
}

}  // namespace binpick::test
