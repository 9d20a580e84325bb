// The only translation unit that includes Open3D (its headers are heavy to compile).
#include <open3d/geometry/PointCloud.h>
#include <open3d/io/PointCloudIO.h>
#include <open3d/utility/Logging.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "binpick/core/error.h"
#include "binpick/scene/point_cloud.h"
#include "core/atomic_file.h"
#include "core/input_file.h"
#include "core/ply_layout.h"

namespace binpick {
namespace {

using open3d::utility::VerbosityLevel;

// Open3D reports failures on stdout through its logger; binpick reports them as
// InputError instead, so silence the logger below Error while a file is read or written.
class QuietOpen3d {
 public:
  QuietOpen3d() : saved_(open3d::utility::GetVerbosityLevel()) {
    open3d::utility::SetVerbosityLevel(VerbosityLevel::Error);
  }
  ~QuietOpen3d() { open3d::utility::SetVerbosityLevel(saved_); }
  QuietOpen3d(const QuietOpen3d&) = delete;
  QuietOpen3d& operator=(const QuietOpen3d&) = delete;

 private:
  VerbosityLevel saved_;
};

// What a PCD header declares, checked against the bytes that follow DATA before Open3D
// reads the file: Open3D sizes its buffers from SIZE, COUNT and the compressed sizes and
// trusts POINTS, so a header that lies crashes it or yields fewer points than declared.
struct PcdLayout {
  long long width = 0, height = 0, points = 0;
};

long long parse_count(const std::string& path, const std::string& where, const std::string& word, long long max) {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(word.c_str(), &end, 10);
  if (end == word.c_str() || *end != '\0' || errno != 0 || v < 0 || v > max) {
    throw InputError(path, where, "'" + word.substr(0, 40) + "' is not a count in [0, " + std::to_string(max) + "]");
  }
  return v;
}

std::uint32_t read_u32(const std::string& bytes, size_t at) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(bytes[at + static_cast<size_t>(i)]);
  return v;
}

PcdLayout check_pcd(const std::string& path, const std::string& bytes) {
  PcdLayout out;
  std::vector<std::string> fields;
  std::vector<long long> sizes, counts;
  std::vector<char> types;
  bool have[6] = {false, false, false, false, false, false};  // FIELDS SIZE TYPE WIDTH HEIGHT POINTS
  const long long max_points = static_cast<long long>(bytes.size());  // a point takes at least a byte
  HeaderLines header(bytes);
  std::string line, data;
  while (data.empty()) {
    if (!header.next(&line)) throw InputError(path, "header", "no DATA line");
    const std::string where = header.where();
    std::istringstream ss(line);
    std::string key, word;
    ss >> key;
    std::vector<std::string> w;
    while (ss >> word) w.push_back(word);
    if (key.empty() || key[0] == '#' || key == "VERSION" || key == "VIEWPOINT") continue;
    if (key == "FIELDS") {
      if (w.size() > 256) throw InputError(path, where + " FIELDS", std::to_string(w.size()) + " fields, more than 256");
      fields = w;
      have[0] = true;
    } else if (key == "SIZE") {
      for (const auto& x : w) {
        const long long v = parse_count(path, where + " SIZE", x, 8);
        if (v != 1 && v != 2 && v != 4 && v != 8) throw InputError(path, where + " SIZE", "a field size must be 1, 2, 4 or 8 bytes, got " + x);
        sizes.push_back(v);
      }
      have[1] = true;
    } else if (key == "TYPE") {
      for (const auto& x : w) {
        if (x != "F" && x != "I" && x != "U") throw InputError(path, where + " TYPE", "a field type must be F, I or U, got '" + x.substr(0, 20) + "'");
        types.push_back(x[0]);
      }
      have[2] = true;
    } else if (key == "COUNT") {
      for (const auto& x : w) {
        const long long v = parse_count(path, where + " COUNT", x, 4096);
        if (v < 1) throw InputError(path, where + " COUNT", "a field count must be at least 1");
        counts.push_back(v);
      }
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      if (w.size() != 1) throw InputError(path, where + " " + key, "expected one number");
      const long long v = parse_count(path, where + " " + key, w[0], max_points);
      if (key == "WIDTH") out.width = v, have[3] = true;
      if (key == "HEIGHT") out.height = v, have[4] = true;
      if (key == "POINTS") out.points = v, have[5] = true;
    } else if (key == "DATA") {
      if (w.size() != 1 || (w[0] != "ascii" && w[0] != "binary" && w[0] != "binary_compressed")) {
        throw InputError(path, where + " DATA", "expected ascii, binary or binary_compressed");
      }
      data = w[0];
    } else {
      throw InputError(path, where, "unknown PCD header keyword '" + key.substr(0, 40) + "'");
    }
  }
  const char* names[] = {"FIELDS", "SIZE", "TYPE", "WIDTH", "HEIGHT", "POINTS"};
  for (int i = 0; i < 6; ++i) {
    if (!have[i]) throw InputError(path, "header", std::string("no ") + names[i] + " line");
  }
  if (counts.empty()) counts.assign(fields.size(), 1);
  if (sizes.size() != fields.size() || types.size() != fields.size() || counts.size() != fields.size()) {
    throw InputError(path, "header", "FIELDS, SIZE, TYPE and COUNT list " + std::to_string(fields.size()) + ", " +
                                         std::to_string(sizes.size()) + ", " + std::to_string(types.size()) + " and " +
                                         std::to_string(counts.size()) + " entries; they must agree");
  }
  for (const char* axis : {"x", "y", "z"}) {
    const auto it = std::find(fields.begin(), fields.end(), axis);
    if (it == fields.end()) throw InputError(path, "FIELDS", std::string("no '") + axis + "' field");
    const size_t i = static_cast<size_t>(it - fields.begin());
    if (types[i] != 'F' || (sizes[i] != 4 && sizes[i] != 8) || counts[i] != 1) {
      throw InputError(path, "FIELDS", std::string("field '") + axis + "' must be a single float (TYPE F, SIZE 4 or 8, COUNT 1)");
    }
  }
  for (size_t i = 0; i < fields.size(); ++i) {
    if (types[i] == 'F' && sizes[i] != 4 && sizes[i] != 8) {
      throw InputError(path, "SIZE", "float field '" + fields[i] + "' must have size 4 or 8");
    }
  }
  if (out.width * out.height != out.points) {
    throw InputError(path, "POINTS", "WIDTH x HEIGHT = " + std::to_string(out.width) + " x " + std::to_string(out.height) +
                                         " does not equal POINTS " + std::to_string(out.points));
  }
  long long point_bytes = 0, values = 0;
  for (size_t i = 0; i < fields.size(); ++i) {
    point_bytes += sizes[i] * counts[i];
    values += counts[i];
  }
  const size_t body = header.body();
  const long long have_bytes = static_cast<long long>(bytes.size() - body);
  const std::string declared = "POINTS " + std::to_string(out.points);
  if (data == "binary") {
    if (have_bytes != out.points * point_bytes) {
      throw InputError(path, "DATA binary", declared + " of " + std::to_string(point_bytes) + " bytes need " +
                                                std::to_string(out.points * point_bytes) + " bytes of data, the file has " +
                                                std::to_string(have_bytes) + (have_bytes < out.points * point_bytes ? " (truncated?)" : ""));
    }
  } else if (data == "binary_compressed") {
    if (have_bytes < 8) throw InputError(path, "DATA binary_compressed", "no compressed size header (truncated?)");
    const long long compressed = read_u32(bytes, body), uncompressed = read_u32(bytes, body + 4);
    if (uncompressed != out.points * point_bytes) {
      throw InputError(path, "DATA binary_compressed", "uncompressed size " + std::to_string(uncompressed) + " bytes, but " +
                                                           declared + " of " + std::to_string(point_bytes) + " bytes need " +
                                                           std::to_string(out.points * point_bytes));
    }
    if (compressed + 8 != have_bytes) {
      throw InputError(path, "DATA binary_compressed", "compressed size " + std::to_string(compressed) + " bytes, the file has " +
                                                           std::to_string(have_bytes - 8) + " after the size header");
    }
    if (out.points > 0 && compressed == 0) throw InputError(path, "DATA binary_compressed", "empty compressed data");
  } else {
    // ascii: one line per point, `values` numbers each.
    long long lines = 0;
    int at_line = header.number();
    size_t p = body;
    while (p < bytes.size()) {
      size_t eol = bytes.find('\n', p);
      if (eol == std::string::npos) eol = bytes.size();
      ++at_line;
      std::istringstream ss(bytes.substr(p, eol - p));
      p = eol + 1;
      long long n = 0;
      std::string token;
      while (ss >> token) {
        char* end = nullptr;
        std::strtod(token.c_str(), &end);
        if (end == token.c_str() || *end != '\0') {
          throw InputError(path, "line " + std::to_string(at_line), "'" + token.substr(0, 40) + "' is not a number");
        }
        ++n;
      }
      if (n == 0) continue;
      if (n != values) {
        throw InputError(path, "line " + std::to_string(at_line),
                         std::to_string(n) + " values, the header's fields need " + std::to_string(values));
      }
      ++lines;
    }
    if (lines != out.points) {
      throw InputError(path, "DATA ascii", declared + ", the file has " + std::to_string(lines) + " point lines");
    }
  }
  return out;
}

// Rewrites the WIDTH/HEIGHT lines of a PCD file written by Open3D (which writes the
// cloud as WIDTH = n, HEIGHT = 1) so that the file keeps the image layout.
std::string with_pcd_layout(const std::string& contents, int width, int height) {
  const size_t data = contents.find("\nDATA ");
  if (data == std::string::npos) return contents;
  std::istringstream header(contents.substr(0, data + 1));
  std::string out, line;
  while (std::getline(header, line)) {
    if (line.rfind("WIDTH ", 0) == 0) line = "WIDTH " + std::to_string(width);
    if (line.rfind("HEIGHT ", 0) == 0) line = "HEIGHT " + std::to_string(height);
    out += line + "\n";
  }
  return out + contents.substr(data + 1);
}

}  // namespace

size_t PointCloud::finite_count() const {
  size_t n = 0;
  for (const auto& p : points) n += p.allFinite() ? 1 : 0;
  return n;
}

PointCloud PointCloud::unorganised(std::vector<Eigen::Vector3f> points) {
  PointCloud c;
  c.width = static_cast<int>(points.size());
  c.height = points.empty() ? 0 : 1;
  c.points = std::move(points);
  return c;
}

PointCloud read_point_cloud(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext != ".pcd" && ext != ".ply") throw InputError(path, "", "unknown point cloud type '" + ext + "' (expected .pcd or .ply)");
  const std::string bytes = read_input_file(path);
  long long declared = 0;
  PcdLayout pcd;
  if (ext == ".pcd") {
    pcd = check_pcd(path, bytes);
    declared = pcd.points;
  } else {
    declared = static_cast<long long>(check_ply(path, bytes).vertices);
  }

  open3d::geometry::PointCloud o3d_cloud;
  bool ok = false;
  try {
    QuietOpen3d quiet;
    // Keep NaN points: an organised cloud marks a pixel without a return with NaN, and
    // dropping them would lose the image layout (Open3D 0.16 defaults to keeping them).
    const open3d::io::ReadPointCloudOption options("auto", /*remove_nan_points=*/false,
                                                   /*remove_infinite_points=*/false, /*print_progress=*/false);
    ok = open3d::io::ReadPointCloud(path, o3d_cloud, options);
  } catch (const std::exception& e) {
    throw InputError(path, "", std::string("cannot read point cloud: ") + e.what());
  }
  if (!ok) throw InputError(path, "", "cannot read point cloud (not a valid " + ext.substr(1) + " file?)");
  if (static_cast<long long>(o3d_cloud.points_.size()) != declared) {
    throw InputError(path, "", "read " + std::to_string(o3d_cloud.points_.size()) + " points, the header declares " +
                                   std::to_string(declared));
  }

  std::vector<Eigen::Vector3f> points;
  points.reserve(o3d_cloud.points_.size());
  for (const auto& p : o3d_cloud.points_) points.push_back(p.cast<float>());
  PointCloud cloud = PointCloud::unorganised(std::move(points));
  if (ext == ".pcd" && pcd.height > 1) {
    if (pcd.width > std::numeric_limits<int>::max() || pcd.height > std::numeric_limits<int>::max()) {
      throw InputError(path, "WIDTH", "image layout too large");
    }
    cloud.width = static_cast<int>(pcd.width);
    cloud.height = static_cast<int>(pcd.height);
  }
  return cloud;
}

void write_point_cloud(const std::string& path, const PointCloud& cloud, CloudEncoding encoding) {
  const std::string ext = lower_extension(path);
  if (ext != ".pcd" && ext != ".ply") throw InputError(path, "", "unknown point cloud type '" + ext + "' (expected .pcd or .ply)");
  if (ext == ".ply" && encoding == CloudEncoding::kBinaryCompressed) {
    throw InputError(path, "", "binary_compressed encoding exists for PCD files only");
  }
  if (static_cast<size_t>(cloud.width) * static_cast<size_t>(cloud.height) != cloud.points.size()) {
    throw InputError(path, "", "cloud layout " + std::to_string(cloud.width) + " x " + std::to_string(cloud.height) +
                                   " does not match its " + std::to_string(cloud.points.size()) + " points");
  }
  open3d::geometry::PointCloud o3d_cloud;
  o3d_cloud.points_.reserve(cloud.points.size());
  for (const auto& p : cloud.points) o3d_cloud.points_.push_back(p.cast<double>());

  // Open3D picks the format by extension, so the temporary file keeps it.
  const std::string tmp = path + ".partial" + ext;
  bool ok = false;
  try {
    QuietOpen3d quiet;
    const open3d::io::WritePointCloudOption options(encoding == CloudEncoding::kAscii,
                                                    encoding == CloudEncoding::kBinaryCompressed);
    ok = open3d::io::WritePointCloud(tmp, o3d_cloud, options);
  } catch (const std::exception& e) {
    std::remove(tmp.c_str());
    throw InputError(path, "", std::string("cannot write point cloud: ") + e.what());
  }
  if (!ok) {
    std::remove(tmp.c_str());
    throw InputError(path, "", "cannot write point cloud");
  }
  std::ifstream in(tmp, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  in.close();
  std::remove(tmp.c_str());
  std::string contents = ss.str();
  if (ext == ".pcd" && cloud.is_organised()) contents = with_pcd_layout(contents, cloud.width, cloud.height);
  write_file_atomically(path, contents);
}

}  // namespace binpick
