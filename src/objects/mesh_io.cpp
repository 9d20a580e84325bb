// Mesh loading through Open3D; the only translation unit of this layer that sees it.
// Every file is checked before Open3D reads it: Open3D triangulates faces without
// checking their indices and sizes its buffers from the header, so a face with an index
// out of range or a header that lies would crash it.
#include <open3d/geometry/TriangleMesh.h>
#include <open3d/io/TriangleMeshIO.h>
#include <open3d/utility/Logging.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "binpick/core/error.h"
#include "binpick/objects/object_model.h"
#include "core/atomic_file.h"
#include "core/input_file.h"
#include "core/ply_layout.h"

namespace binpick {
namespace {

// The lines of a text file that carry data (blank lines and # comments dropped), with
// their line numbers.
struct TextLine {
  int number;
  std::vector<std::string> words;
};

std::vector<TextLine> data_lines(const std::string& bytes) {
  std::vector<TextLine> out;
  std::istringstream in(bytes);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    std::istringstream ws(line);
    TextLine t{n, {}};
    std::string w;
    while (ws >> w) t.words.push_back(w);
    if (!t.words.empty()) out.push_back(std::move(t));
  }
  return out;
}

bool parse_long(const std::string& word, long long* v) {
  char* end = nullptr;
  errno = 0;
  *v = std::strtoll(word.c_str(), &end, 10);
  return end != word.c_str() && *end == '\0' && errno == 0;
}

bool parse_double(const std::string& word) {
  char* end = nullptr;
  std::strtod(word.c_str(), &end);
  return end != word.c_str() && *end == '\0';
}

std::string line_at(int n) { return "line " + std::to_string(n); }

// OFF: "OFF", then "vertices faces edges", the vertices, then per face "n i1 ... in".
// Returns the number of vertices declared.
long long check_off(const std::string& path, const std::string& bytes) {
  const std::vector<TextLine> lines = data_lines(bytes);
  if (lines.empty() || lines[0].words[0] != "OFF") throw InputError(path, "line 1", "not an OFF file (expected 'OFF')");
  std::vector<std::string> counts(lines[0].words.begin() + 1, lines[0].words.end());
  size_t next = 1;
  int counts_line = lines[0].number;
  if (counts.empty()) {
    if (lines.size() < 2) throw InputError(path, "line 2", "no 'vertices faces edges' line");
    counts = lines[1].words;
    counts_line = lines[1].number;
    next = 2;
  }
  long long nv = 0, nf = 0;
  const long long limit = static_cast<long long>(lines.size());  // a vertex or face takes a line
  if (counts.size() < 2 || !parse_long(counts[0], &nv) || !parse_long(counts[1], &nf) || nv < 0 || nf < 0 ||
      nv > limit || nf > limit) {
    throw InputError(path, line_at(counts_line), "expected 'vertices faces edges' counts that the file can hold");
  }
  if (static_cast<long long>(lines.size() - next) != nv + nf) {
    throw InputError(path, line_at(counts_line), "declares " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                                                     " faces, the file has " + std::to_string(lines.size() - next) +
                                                     " data lines");
  }
  for (long long i = 0; i < nv; ++i) {
    const TextLine& l = lines[next + static_cast<size_t>(i)];
    if (l.words.size() < 3 || !parse_double(l.words[0]) || !parse_double(l.words[1]) || !parse_double(l.words[2])) {
      throw InputError(path, line_at(l.number), "vertex " + std::to_string(i) + ": expected x y z");
    }
  }
  for (long long f = 0; f < nf; ++f) {
    const TextLine& l = lines[next + static_cast<size_t>(nv + f)];
    long long n = 0;
    if (!parse_long(l.words[0], &n) || n < 3 || n > 1024 || static_cast<long long>(l.words.size()) < n + 1) {
      throw InputError(path, line_at(l.number), "face " + std::to_string(f) + ": expected 'n i1 ... in' with n in [3, 1024]");
    }
    for (long long k = 1; k <= n; ++k) {
      long long v = 0;
      if (!parse_long(l.words[static_cast<size_t>(k)], &v) || v < 0 || v >= nv) {
        throw InputError(path, line_at(l.number), "face " + std::to_string(f) + ": vertex index '" +
                                                      l.words[static_cast<size_t>(k)].substr(0, 40) +
                                                      "' out of range (the file has " + std::to_string(nv) + " vertices)");
      }
    }
  }
  return nv;
}

// OBJ: only the statements a mesh needs, each checked. The reader (assimp, through
// Open3D) dispatches on a line's first character, so "fXYZ 1 2 3" is a face to it: every
// first word must be a known statement. Every index of a face, line or point ("i",
// "i/t", "i//n", "i/t/n", negative counting back) must name a vertex, texture
// coordinate or normal defined before it. Material files are not read (a collision mesh
// needs none, and mtllib would open another path).
void check_obj(const std::string& path, const std::string& bytes) {
  long long defined[3] = {0, 0, 0};  // v, vt, vn
  static const char* kinds[] = {"vertex", "texture coordinate", "normal"};
  for (const TextLine& l : data_lines(bytes)) {
    const std::string& key = l.words[0];
    const std::string where = line_at(l.number);
    if (key == "v" || key == "vt" || key == "vn" || key == "vp") {
      const size_t need = key == "v" || key == "vn" ? 3 : 1;
      if (l.words.size() < need + 1) throw InputError(path, where, "'" + key + "' needs " + std::to_string(need) + " numbers");
      for (size_t i = 1; i < l.words.size(); ++i) {
        if (!parse_double(l.words[i])) throw InputError(path, where, "'" + l.words[i].substr(0, 40) + "' is not a number");
      }
      if (key != "vp") ++defined[key == "v" ? 0 : key == "vt" ? 1 : 2];
    } else if (key == "f" || key == "l" || key == "p") {
      const size_t least = key == "f" ? 3 : key == "l" ? 2 : 1;
      if (l.words.size() < least + 1 || l.words.size() > 1025) {
        throw InputError(path, where, "'" + key + "' needs " + std::to_string(least) + " to 1024 vertices");
      }
      for (size_t i = 1; i < l.words.size(); ++i) {
        const std::string& w = l.words[i];
        size_t b = 0;
        for (int part = 0; part < 3; ++part) {
          size_t e = w.find('/', b);
          if (e == std::string::npos) e = w.size();
          const std::string s = w.substr(b, e - b);
          if (s.empty()) {
            if (part == 0) throw InputError(path, where, "'" + w.substr(0, 40) + "' has no vertex index");
          } else {
            long long v = 0;
            if (!parse_long(s, &v) || v == 0 || v > defined[part] || v < -defined[part]) {
              throw InputError(path, where, std::string(kinds[part]) + " index '" + s.substr(0, 40) + "' out of range (" +
                                                std::to_string(defined[part]) + " defined before this line)");
            }
          }
          if (e == w.size()) break;
          b = e + 1;
          if (part == 2) throw InputError(path, where, "'" + w.substr(0, 40) + "' has more than three indices");
        }
      }
    } else if (key == "o" || key == "g" || key == "s" || key == "usemtl") {
      // names, groups, smoothing, material names: nothing to check
    } else if (key == "mtllib") {
      throw InputError(path, where, "material libraries are not read (a collision mesh needs none): remove 'mtllib'");
    } else {
      throw InputError(path, where, "unknown OBJ statement '" + key.substr(0, 40) + "'");
    }
  }
  if (defined[0] == 0) throw InputError(path, "", "no vertices");
}

// Binary STL: an 80-byte header, the triangle count, 50 bytes per triangle. Open3D reads
// binary STL only; the file's length must match the count it declares.
void check_stl(const std::string& path, const std::string& bytes) {
  if (bytes.size() < 84) throw InputError(path, "", "too short for a binary STL file (84-byte header)");
  std::uint32_t n = 0;
  for (int i = 3; i >= 0; --i) n = (n << 8) | static_cast<unsigned char>(bytes[80 + static_cast<size_t>(i)]);
  const std::uint64_t want = 84 + 50 * static_cast<std::uint64_t>(n);
  if (bytes.size() != want) {
    throw InputError(path, "header", "declares " + std::to_string(n) + " triangles, which take " + std::to_string(want) +
                                         " bytes; the file has " + std::to_string(bytes.size()) +
                                         (bytes.compare(0, 5, "solid") == 0 ? " (ASCII STL is not supported: convert it to binary)" : ""));
  }
}

}  // namespace

std::shared_ptr<const TriangleMesh> load_mesh(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext != ".ply" && ext != ".stl" && ext != ".obj" && ext != ".off") {
    throw InputError(path, "", "unknown mesh type '" + ext + "' (supported: .ply, .stl, .obj, .off)");
  }
  const std::string bytes = read_input_file(path);
  long long declared_vertices = -1;
  if (ext == ".ply") {
    const PlyLayout ply = check_ply(path, bytes);
    if (ply.faces == 0) throw InputError(path, "", "mesh has no faces");
    declared_vertices = static_cast<long long>(ply.vertices);
  } else if (ext == ".off") {
    declared_vertices = check_off(path, bytes);
  } else if (ext == ".obj") {
    check_obj(path, bytes);
  } else {
    check_stl(path, bytes);
  }

  open3d::utility::SetVerbosityLevel(open3d::utility::VerbosityLevel::Error);
  open3d::geometry::TriangleMesh o3d;
  open3d::io::ReadTriangleMeshOptions options;
  options.enable_post_processing = false;
  bool ok = false;
  try {
    ok = open3d::io::ReadTriangleMesh(path, o3d, options);
  } catch (const std::exception& e) {
    throw InputError(path, "", std::string("cannot read mesh: ") + e.what());
  }
  if (!ok) throw InputError(path, "", "cannot read mesh (supported: PLY, binary STL, OBJ, OFF)");
  if (o3d.triangles_.empty()) throw InputError(path, "", "mesh has no triangles");
  if (declared_vertices >= 0 && static_cast<long long>(o3d.vertices_.size()) != declared_vertices) {
    throw InputError(path, "", "read " + std::to_string(o3d.vertices_.size()) + " vertices, the header declares " +
                                   std::to_string(declared_vertices));
  }
  auto mesh = std::make_shared<TriangleMesh>();
  mesh->vertices = o3d.vertices_;
  for (size_t i = 0; i < mesh->vertices.size(); ++i) {
    if (!mesh->vertices[i].allFinite()) throw InputError(path, "vertex " + std::to_string(i), "not finite");
  }
  mesh->triangles.reserve(o3d.triangles_.size());
  const int nv = static_cast<int>(mesh->vertices.size());
  for (size_t i = 0; i < o3d.triangles_.size(); ++i) {
    const Eigen::Vector3i& t = o3d.triangles_[i];
    if (t.minCoeff() < 0 || t.maxCoeff() >= nv) {
      throw InputError(path, "triangle " + std::to_string(i), "vertex index out of range");
    }
    mesh->triangles.push_back(t);
  }
  return mesh;
}

void save_mesh_ply(const TriangleMesh& mesh, const std::string& path) {
  std::ostringstream out;
  out << "ply\nformat ascii 1.0\ncomment binpick object mesh, metres\n";
  out << "element vertex " << mesh.vertices.size() << "\nproperty float64 x\nproperty float64 y\nproperty float64 z\n";
  out << "element face " << mesh.triangles.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
  char buf[128];
  for (const auto& v : mesh.vertices) {
    std::snprintf(buf, sizeof buf, "%.9g %.9g %.9g\n", v.x(), v.y(), v.z());
    out << buf;
  }
  for (const auto& t : mesh.triangles) out << "3 " << t.x() << " " << t.y() << " " << t.z() << "\n";
  write_file_atomically(path, out.str());
}

}  // namespace binpick
