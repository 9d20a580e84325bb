// The only translation unit of the kinematics layer that sees assimp and Open3D.
#include "kinematics/link_geometry.h"

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <open3d/geometry/Qhull.h>
#include <open3d/geometry/TriangleMesh.h>
#include <open3d/utility/Logging.h>
#include <sys/stat.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>
#include <cstdlib>
#include <vector>
#include <utility>
#include <cstring>
#include <cctype>
#include <filesystem>
#include <map>
#include <mutex>
#include <tuple>

#include "binpick/core/error.h"
#include "core/input_file.h"

namespace binpick::kinematics_internal {
namespace fs = std::filesystem;
namespace {

// More triangles than any robot link's collision mesh has (vendor support packages ship
// a few thousand per link); a mesh that large is a visual mesh named by mistake.
constexpr std::size_t kMaxTriangles = 2'000'000;
// No link of a robot arm is 50 m long: a mesh that is, is in millimetres without a scale.
constexpr double kMaxExtent = 50.0;

// A package's name: the <name> in its package.xml, else its folder's name.
std::string package_name(const fs::path& dir) {
  std::error_code ec;
  const fs::path xml = dir / "package.xml";
  if (!fs::is_regular_file(xml, ec)) return "";
  std::string text;
  try {
    text = read_input_file(xml.string(), 1 << 20);
  } catch (const InputError&) {
    return dir.filename().string();
  }
  const size_t open = text.find("<name>");
  const size_t close = open == std::string::npos ? open : text.find("</name>", open);
  if (close == std::string::npos) return dir.filename().string();
  std::string name = text.substr(open + 6, close - open - 6);
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!name.empty() && blank(name.back())) name.pop_back();
  while (!name.empty() && blank(name.front())) name.erase(name.begin());
  return name;
}

// The folder of package `name` below `root`, as ROS crawls: a folder with a package.xml
// is a package and is not searched further; folders with an ignore marker and hidden
// folders are skipped. Depth-limited, in sorted order so that the first match is stable.
std::string find_package(const fs::path& root, const std::string& name, int depth) {
  std::error_code ec;
  if (!fs::is_directory(root, ec)) return "";
  if (fs::exists(root / "package.xml", ec)) return package_name(root) == name ? root.string() : "";
  for (const char* marker : {"CATKIN_IGNORE", "COLCON_IGNORE", "AMENT_IGNORE"}) {
    if (fs::exists(root / marker, ec)) return "";
  }
  if (depth == 0) return "";
  std::vector<fs::path> children;
  for (fs::directory_iterator it(root, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string leaf = it->path().filename().string();
    if (!leaf.empty() && leaf[0] != '.' && it->is_directory(ec)) children.push_back(it->path());
  }
  std::sort(children.begin(), children.end());
  for (const fs::path& c : children) {
    std::string found = find_package(c, name, depth - 1);
    if (!found.empty()) return found;
  }
  return "";
}

std::string joined(const std::vector<std::string>& dirs) {
  std::string s;
  for (const auto& d : dirs) s += (s.empty() ? "" : ", ") + d;
  return s.empty() ? "(none)" : s;
}

// Triangles of every mesh of the scene, node transforms (and a COLLADA file's unit)
// applied by assimp; points and lines dropped.
void collect(const aiScene& scene, const std::string& path, TriangleMesh* out) {
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[m];
    const int base = static_cast<int>(out->vertices.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D& p = mesh.mVertices[v];
      const Eigen::Vector3d x(p.x, p.y, p.z);
      if (!x.allFinite()) throw InputError(path, "vertex " + std::to_string(v), "not finite");
      out->vertices.push_back(x);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;
      Eigen::Vector3i t;
      for (int k = 0; k < 3; ++k) {
        if (face.mIndices[k] >= mesh.mNumVertices) {
          throw InputError(path, "face " + std::to_string(f), "vertex index out of range");
        }
        t[k] = base + static_cast<int>(face.mIndices[k]);
      }
      out->triangles.push_back(t);
      if (out->triangles.size() > kMaxTriangles) {
        throw InputError(path, "", "more than " + std::to_string(kMaxTriangles) +
                                       " triangles: too many for a collision mesh (a visual mesh?)");
      }
    }
  }
}

// assimp 5.2's COLLADA reader parses the numbers of an element with a routine that does
// not move past a character that is not a digit: a stray byte in a <p> list loops
// forever while its index vector grows (found by ./x fuzz), and whitespace before the
// first number of a <v> list is misread (assimp#4877). So before assimp sees a COLLADA
// file, the text of every numeric element must be numbers and whitespace only, and the
// whitespace at its ends is dropped.
std::string checked_collada(const std::string& path, const std::string& text) {
  struct Numeric {
    const char* name;
    const char* allowed;  // besides digits and whitespace
  };
  static const Numeric kNumeric[] = {{"p", ""},          {"v", ""},      {"vcount", ""},     {"h", ""},
                                     {"int_array", "+-"}, {"float_array", "+-.eE"}, {"matrix", "+-.eE"},
                                     {"translate", "+-.eE"}, {"rotate", "+-.eE"}, {"scale", "+-.eE"}};
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  const auto line_of = [&](size_t at) {
    return "line " + std::to_string(1 + std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
  };
  // Content ranges [begin, end) to keep, in text order, with their ends trimmed.
  std::vector<std::pair<size_t, size_t>> trimmed;
  for (const Numeric& e : kNumeric) {
    const std::string open = std::string("<") + e.name, close = std::string("</") + e.name;
    for (size_t at = text.find(open); at != std::string::npos; at = text.find(open, at + 1)) {
      const size_t after = at + open.size();
      if (after >= text.size() || !(text[after] == '>' || blank(text[after]) || text[after] == '/')) continue;
      const size_t gt = text.find('>', after);
      if (gt == std::string::npos) throw InputError(path, line_of(at), "<" + std::string(e.name) + "> is not closed");
      if (text[gt - 1] == '/') continue;  // <p/>
      const size_t end = text.find(close, gt);
      if (end == std::string::npos) throw InputError(path, line_of(at), "<" + std::string(e.name) + "> has no end tag");
      size_t b = gt + 1, z = end;
      for (size_t i = b; i < z; ++i) {
        const char c = text[i];
        if (!(std::isdigit(static_cast<unsigned char>(c)) || blank(c) || std::strchr(e.allowed, c))) {
          throw InputError(path, line_of(i), "<" + std::string(e.name) + "> holds a character that is not part of a number");
        }
      }
      while (b < z && blank(text[b])) ++b;
      while (z > b && blank(text[z - 1])) --z;
      if (std::strstr(e.name, "_array")) {
        // An array without its count (or with another) crashes the reader (./x fuzz).
        const std::string tag = text.substr(at, gt - at);
        size_t c = tag.find(" count=\"");
        if (c == std::string::npos) c = tag.find(" count='");
        long long declared = -1;
        if (c != std::string::npos) declared = std::atoll(tag.c_str() + c + 8);
        long long found = 0;
        for (size_t i = b; i < z; ++i) found += !blank(text[i]) && (i == b || blank(text[i - 1]));
        if (declared != found) {
          throw InputError(path, line_of(at), "<" + std::string(e.name) + "> holds " + std::to_string(found) +
                                                  " numbers, its count attribute " +
                                                  (declared < 0 ? std::string("is missing") : "says " + std::to_string(declared)));
        }
      }
      trimmed.push_back({gt + 1, b});  // drop [gt + 1, b)
      trimmed.push_back({z, end});     // drop [z, end)
      at = end;
    }
  }
  std::sort(trimmed.begin(), trimmed.end());
  std::string out;
  out.reserve(text.size());
  size_t from = 0;
  for (const auto& [drop_from, drop_to] : trimmed) {
    if (drop_from < from) continue;  // nested or repeated (cannot happen for these elements)
    out.append(text, from, drop_from - from);
    from = drop_to;
  }
  out.append(text, from, std::string::npos);
  return out;
}

TriangleMesh read_mesh(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext != ".stl" && ext != ".dae" && ext != ".obj") {
    throw InputError(path, "", "unknown collision mesh type '" + ext + "' (supported: .stl, .dae, .obj)");
  }
  std::string bytes = read_input_file(path);
  if (bytes.empty()) throw InputError(path, "", "the file is empty");
  if (ext == ".dae") bytes = checked_collada(path, bytes);
  Assimp::Importer importer;
  // URDF meshes are z-up: assimp would turn a COLLADA Z_UP file to y-up.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const unsigned flags = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices |
                         aiProcess_ValidateDataStructure;
  const aiScene* scene = importer.ReadFileFromMemory(bytes.data(), bytes.size(), flags, ext.c_str() + 1);
  if (!scene || !scene->mRootNode) {
    throw InputError(path, "", std::string("cannot read mesh: ") + importer.GetErrorString());
  }
  TriangleMesh mesh;
  collect(*scene, path, &mesh);
  if (mesh.triangles.empty()) throw InputError(path, "", "mesh has no triangles");
  return mesh;
}

// The convex hull of the mesh's vertices, or nothing when they are flat.
std::shared_ptr<TriangleMesh> hull_of(const TriangleMesh& mesh) {
  open3d::utility::SetVerbosityLevel(open3d::utility::VerbosityLevel::Error);
  try {
    const auto result = open3d::geometry::Qhull::ComputeConvexHull(mesh.vertices);
    const auto& h = std::get<0>(result);
    if (!h || h->triangles_.size() < 4) return nullptr;
    auto out = std::make_shared<TriangleMesh>();
    out->vertices = h->vertices_;
    out->triangles = h->triangles_;
    return out;
  } catch (const std::exception&) {
    return nullptr;  // qhull refuses a flat or degenerate point set
  }
}

struct CacheKey {
  std::string path;
  std::uintmax_t size;
  std::int64_t mtime_ns;
  double sx, sy, sz;
  int mode;
  bool operator<(const CacheKey& o) const {
    return std::tie(path, size, mtime_ns, sx, sy, sz, mode) < std::tie(o.path, o.size, o.mtime_ns, o.sx, o.sy, o.sz, o.mode);
  }
};

}  // namespace

std::string ResourceResolver::resolve(const std::string& uri, std::string* why) const {
  const std::string package_scheme = "package://";
  const std::string file_scheme = "file://";
  if (uri.compare(0, package_scheme.size(), package_scheme) == 0) {
    const std::string rest = uri.substr(package_scheme.size());
    const size_t slash = rest.find('/');
    const std::string name = rest.substr(0, slash);
    if (name.empty() || slash == std::string::npos) {
      *why = "'" + uri + "' names no package and file (package://PACKAGE/path)";
      return "";
    }
    for (const std::string& root : package_path) {
      const std::string dir = find_package(root, name, 6);
      if (!dir.empty()) return (fs::path(dir) / rest.substr(slash + 1)).string();
    }
    *why = "package '" + name + "' of '" + uri + "' was not found in the package path: " + joined(package_path) +
           " (give --package-path DIR, robot.package_path in the cell file, or ROS_PACKAGE_PATH)";
    return "";
  }
  std::string file = uri;
  if (uri.compare(0, file_scheme.size(), file_scheme) == 0) {
    file = uri.substr(file_scheme.size());
    if (file.empty() || file[0] != '/') {
      *why = "'" + uri + "' is not an absolute file:// URI (file:///path)";
      return "";
    }
  } else if (uri.find("://") != std::string::npos) {
    *why = "'" + uri + "' has an unsupported URI scheme (supported: package://, file://, paths)";
    return "";
  }
  const fs::path p(file);
  return (p.is_absolute() ? p : fs::path(urdf_dir) / p).lexically_normal().string();
}

LinkMesh load_link_mesh(const std::string& path, const Eigen::Vector3d& scale, LinkCollision mode) {
  if (!(scale.allFinite() && scale.cwiseAbs().minCoeff() > 0)) {
    throw InputError(path, "scale", "mesh scale must be finite and not zero");
  }
  struct stat st {};
  std::int64_t mtime = 0;
  std::uintmax_t size = 0;
  if (::stat(path.c_str(), &st) == 0) {
    mtime = static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1'000'000'000 + st.st_mtim.tv_nsec;
    size = static_cast<std::uintmax_t>(st.st_size);
  }
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(path, ec);
  const CacheKey key{ec ? path : canonical.string(), size, mtime, scale.x(), scale.y(), scale.z(), static_cast<int>(mode)};
  static std::mutex mutex;
  static std::map<CacheKey, LinkMesh> cache;
  {
    std::lock_guard<std::mutex> lock(mutex);
    auto it = cache.find(key);
    if (it != cache.end()) return it->second;
  }

  TriangleMesh mesh = read_mesh(path);
  for (auto& v : mesh.vertices) v = v.cwiseProduct(scale);
  Eigen::AlignedBox3d bounds;
  for (const auto& v : mesh.vertices) bounds.extend(v);
  const double extent = bounds.sizes().maxCoeff();
  if (!(extent <= kMaxExtent)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "mesh spans %.6g m after scaling, more than %.0f m (millimetres without scale=\"0.001 0.001 0.001\"?)",
                  extent, kMaxExtent);
    throw InputError(path, "", buf);
  }
  LinkMesh out;
  if (mode == LinkCollision::kConvexHull) {
    if (auto hull = hull_of(mesh)) {
      out.mesh = Mesh{std::move(hull), true};
    } else {
      out.note = "flat or degenerate: no convex hull, tested as its " + std::to_string(mesh.triangles.size()) + " triangles";
    }
  }
  if (!out.mesh.mesh) out.mesh = Mesh{std::make_shared<TriangleMesh>(std::move(mesh)), false};
  std::lock_guard<std::mutex> lock(mutex);
  cache.emplace(key, out);
  return out;
}

}  // namespace binpick::kinematics_internal
