#include "binpick/calibration/pose_log.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "binpick/core/error.h"
#include "core/input_file.h"
#include "core/atomic_file.h"

namespace binpick {
namespace {

constexpr int kFieldsPerPose = 7;  // x y z qw qx qy qz

std::string trim(const std::string& s) {
  size_t b = 0;
  size_t e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) --e;
  std::string t = s.substr(b, e - b);
  if (t.size() >= 2 && t.front() == '"' && t.back() == '"') t = t.substr(1, t.size() - 2);
  return t;
}

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> fields;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      fields.push_back(trim(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  fields.push_back(trim(cur));
  return fields;
}

std::string where_line(int line) { return "line " + std::to_string(line); }

std::string where_cell(int line, size_t column, const std::string& name) {
  return "line " + std::to_string(line) + ", column " + std::to_string(column + 1) + " (" + name + ")";
}

// Column indices of one pose (7 values) in the row.
struct PoseColumns {
  std::array<size_t, kFieldsPerPose> index{};
};

// "joint_1", "joint_2", ...: the station's configuration in a template from
// `binpick calibrate stations`, for the controller; not read.
bool is_joint_column(const std::string& h) {
  if (h.rfind("joint_", 0) != 0 || h.size() == 6) return false;
  return h.find_first_not_of("0123456789", 6) == std::string::npos;
}

}  // namespace

const std::vector<std::string>& pose_log_columns() {
  static const std::vector<std::string> columns = [] {
    std::vector<std::string> c{"id"};
    for (const char* prefix : {"base_flange_", "sensor_target_"}) {
      for (const char* f : {"x", "y", "z", "qw", "qx", "qy", "qz"}) c.push_back(std::string(prefix) + f);
    }
    return c;
  }();
  return columns;
}

PoseLog parse_pose_log(const std::string& text, const std::string& source) {
  PoseLog log;
  log.source = source;
  std::istringstream in(text);
  std::string raw;
  int line_no = 0;
  bool have_header = false;
  std::vector<std::string> header;
  std::map<std::string, size_t> column_of;
  size_t id_column = 0;
  PoseColumns flange_cols;
  PoseColumns target_cols;
  std::map<std::string, int> first_line_of_id;

  const std::vector<std::string>& names = pose_log_columns();
  while (std::getline(in, raw)) {
    ++line_no;
    const std::string stripped = trim(raw);
    if (stripped.empty() || stripped[0] == '#') continue;
    const std::vector<std::string> fields = split_fields(raw);
    if (!have_header) {
      header = fields;
      for (size_t c = 0; c < header.size(); ++c) {
        if (header[c].empty()) {
          throw InputError(source, where_line(line_no) + ", column " + std::to_string(c + 1), "empty column name in the header");
        }
        if (!column_of.emplace(header[c], c).second) {
          throw InputError(source, where_line(line_no), "column '" + header[c] + "' appears twice in the header");
        }
      }
      for (const std::string& n : names) {
        if (column_of.count(n) == 0) {
          throw InputError(source, where_line(line_no),
                           "missing column '" + n + "' in the header (expected: id, base_flange_x..qz, sensor_target_x..qz)");
        }
      }
      for (const std::string& h : header) {
        bool known = false;
        for (const std::string& n : names) known = known || n == h;
        known = known || is_joint_column(h);
        if (!known) log.warnings.push_back(source + ": " + where_line(line_no) + ": ignoring unknown column '" + h + "'");
      }
      id_column = column_of.at("id");
      for (int k = 0; k < kFieldsPerPose; ++k) {
        flange_cols.index[k] = column_of.at(names[1 + k]);
        target_cols.index[k] = column_of.at(names[1 + kFieldsPerPose + k]);
      }
      have_header = true;
      continue;
    }
    if (fields.size() != header.size()) {
      throw InputError(source, where_line(line_no),
                       "expected " + std::to_string(header.size()) + " comma-separated fields (as in the header), got " +
                           std::to_string(fields.size()));
    }
    PoseSample s;
    s.line = line_no;
    s.id = fields[id_column];
    if (s.id.empty()) throw InputError(source, where_cell(line_no, id_column, "id"), "empty id");
    const auto [it, inserted] = first_line_of_id.emplace(s.id, line_no);
    if (!inserted) {
      throw InputError(source, where_cell(line_no, id_column, "id"),
                       "duplicate id '" + s.id + "' (first used on line " + std::to_string(it->second) + ")");
    }
    auto read_pose = [&](const PoseColumns& cols) {
      std::array<double, kFieldsPerPose> v{};
      for (int k = 0; k < kFieldsPerPose; ++k) {
        const size_t c = cols.index[k];
        const std::string& f = fields[c];
        char* end = nullptr;
        const double d = std::strtod(f.c_str(), &end);
        if (f.empty()) {
          throw InputError(source, where_cell(line_no, c, header[c]),
                           "empty: fill in the pose logged at this stop (a station template from 'binpick calibrate "
                           "stations' leaves the sensor_target_* columns to the controller)");
        }
        if (end == f.c_str() || *end != '\0') {
          throw InputError(source, where_cell(line_no, c, header[c]), "'" + f + "' is not a number");
        }
        if (!std::isfinite(d)) throw InputError(source, where_cell(line_no, c, header[c]), "value is not finite");
        if (k < 3 && std::abs(d) > kMaxLogTranslation) {
          char buf[200];
          std::snprintf(buf, sizeof buf, "translation %g m is beyond %g m: values must be in metres", d,
                        kMaxLogTranslation);
          throw InputError(source, where_cell(line_no, c, header[c]), buf);
        }
        v[k] = d;
      }
      const std::string qwhere =
          where_line(line_no) + ", columns " + header[cols.index[3]] + ".." + header[cols.index[6]];
      const Eigen::Quaterniond q = checked_unit_quaternion({v[3], v[4], v[5], v[6]}, source, qwhere, &log.warnings);
      return make_pose(Eigen::Vector3d(v[0], v[1], v[2]), q);
    };
    s.base_from_flange = read_pose(flange_cols);
    s.sensor_from_target = read_pose(target_cols);
    log.samples.push_back(std::move(s));
  }
  if (!have_header) throw InputError(source, "", "no header line (expected: id, base_flange_x..qz, sensor_target_x..qz)");
  if (log.samples.empty()) throw InputError(source, "", "no pose rows after the header");
  return log;
}

PoseLog read_pose_log(const std::string& path) {
  return parse_pose_log(read_input_file(path, kMaxTextBytes), path);
}

std::string format_pose_log(const std::vector<PoseSample>& samples) {
  std::string out =
      "# binpick pose log: one row per robot stop.\n"
      "# base_flange_*: flange pose in the robot base frame; sensor_target_*: calibration target\n"
      "# pose in the sensor frame. Positions in metres, orientations as unit quaternions (w x y z).\n";
  const std::vector<std::string>& names = pose_log_columns();
  for (size_t i = 0; i < names.size(); ++i) out += (i ? "," : "") + names[i];
  out += "\n";
  char buf[64];
  auto append_pose = [&](const Pose& p) {
    const Eigen::Vector3d t = p.translation();
    const auto q = quat_wxyz(p);
    for (double v : {t.x(), t.y(), t.z(), q[0], q[1], q[2], q[3]}) {
      std::snprintf(buf, sizeof buf, ",%.17g", v);
      out += buf;
    }
  };
  for (const PoseSample& s : samples) {
    out += s.id;
    append_pose(s.base_from_flange);
    append_pose(s.sensor_from_target);
    out += "\n";
  }
  return out;
}

void write_pose_log(const std::vector<PoseSample>& samples, const std::string& path) {
  write_file_atomically(path, format_pose_log(samples));
}

}  // namespace binpick
