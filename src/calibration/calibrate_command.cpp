#include "binpick/calibration/calibrate_command.h"

#include <cmath>
#include <cstdio>
#include <ctime>
#include <optional>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>
#include <vector>

#include "binpick/core/error.h"

namespace binpick {
namespace {

using nlohmann::json;

json pose_json(const Pose& p) {
  const auto q = quat_wxyz(p);
  const Eigen::Vector3d t = p.translation();
  return json{{"xyz", {t.x(), t.y(), t.z()}}, {"quat_wxyz", {q[0], q[1], q[2], q[3]}}};
}

json vec_json(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string vec_text(const Eigen::Vector3d& v, const char* f) {
  return "[" + fmt(f, v.x()) + ", " + fmt(f, v.y()) + ", " + fmt(f, v.z()) + "]";
}

std::string pose_text(const Pose& p) {
  const auto q = quat_wxyz(p);
  return "xyz " + vec_text(p.translation(), "%.6f") + " m, quat_wxyz [" + fmt("%.8f", q[0]) + ", " + fmt("%.8f", q[1]) +
         ", " + fmt("%.8f", q[2]) + ", " + fmt("%.8f", q[3]) + "]";
}

}  // namespace

Eigen::Vector3d parse_axis_values(const std::string& text, const std::string& flag) {
  const std::vector<double> v = parse_number_list(text, flag);
  for (double d : v) {
    if (!(d > 0)) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "values must be finite and > 0, got %g", d);
      throw InputError(flag, "", buf);
    }
  }
  if (v.size() == 1) return Eigen::Vector3d::Constant(v[0]);
  if (v.size() == 3) return Eigen::Vector3d(v[0], v[1], v[2]);
  throw InputError(flag, "", "expected one value or three (x,y,z), got " + std::to_string(v.size()));
}

std::optional<SensorCalibration> load_previous_calibration(const CalibrateCommandOptions& o,
                                                          std::vector<std::string>* warnings) {
  if (o.previous_path.empty()) return std::nullopt;
  SensorCalibration previous = load_sensor_calibration(o.previous_path, warnings);
  if (previous.mount != o.mount) {
    throw InputError(o.previous_path, "mount",
                     std::string("is '") + to_string(previous.mount) + "' but this calibration is for mount '" +
                         to_string(o.mount) + "'");
  }
  return previous;
}

int run_calibrate(const CalibrateCommandOptions& o, std::ostream& out, std::ostream& err) {
  if (o.poses_path.empty()) throw InputError("--poses", "", "a pose log is required");
  const PoseLog log = read_pose_log(o.poses_path);
  CalibrationReport report;
  report.source = o.poses_path;
  report.counts = {{"poses", static_cast<double>(log.samples.size())}};
  report.warnings = log.warnings;
  // Read the previous calibration before solving, so that a bad file is reported as such.
  const std::optional<SensorCalibration> previous = load_previous_calibration(o, &report.warnings);
  const HandEyeResult r = calibrate_hand_eye(log.samples, o.mount, o.solver);
  return report_calibration(r, report, previous, o, out, err);
}

int report_calibration(const HandEyeResult& r, const CalibrationReport& report,
                       const std::optional<SensorCalibration>& previous, const CalibrateCommandOptions& o,
                       std::ostream& out, std::ostream& err) {
  std::vector<std::string> warnings = report.warnings;
  warnings.insert(warnings.end(), r.warnings.begin(), r.warnings.end());
  const bool hand = o.mount == SensorMount::Hand;
  const char* sensor_key = hand ? "sensor_in_flange" : "sensor_in_base";
  const char* target_key = hand ? "target_in_base" : "target_in_flange";

  if (r.status != HandEyeStatus::Solved) {
    if (o.json) {
      json j{{"status", to_string(r.status)}, {"message", r.message}, {"mount", to_string(o.mount)},
             {"warnings", warnings}};
      for (const auto& [key, value] : report.counts) j[key] = value;
      out << j.dump(2) << "\n";
    }
    err << "binpick: calibrate: " << report.source << ": no calibration (" << to_string(r.status) << "): " << r.message
        << "\n";
    return 1;
  }

  std::optional<CalibrationDelta> delta;
  if (previous) delta = compare_calibrations(r, previous->sensor_pose);

  if (!o.out_path.empty()) {
    SensorCalibration c;
    c.mount = o.mount;
    c.sensor_pose = r.sensor_pose;
    c.target_pose = r.target_pose;
    c.method = report.method;
    c.source = report.source;
    c.date = o.date.empty() ? utc_now() : o.date;
    for (const auto& [key, value] : report.counts) c.figures[key] = value;
    c.figures["poses_used"] = r.poses_used;
    c.figures["outliers"] = static_cast<double>(r.outlier_ids.size());
    c.figures["residual_rms_rotation_deg"] = r.stats.rms_rotation_deg;
    c.figures["residual_max_rotation_deg"] = r.stats.max_rotation_deg;
    c.figures["residual_rms_translation_mm"] = r.stats.rms_translation_mm;
    c.figures["residual_max_translation_mm"] = r.stats.max_translation_mm;
    c.figures["residual_scale"] = r.residual_scale;
    const char* axes[3] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k) {
      c.figures[std::string("rotation_std_") + axes[k] + "_deg"] = r.rotation_std_deg(k);
      c.figures[std::string("translation_std_") + axes[k] + "_mm"] = r.translation_std_mm(k);
    }
    save_sensor_calibration(c, o.out_path);
  }

  if (o.json) {
    json per_pose = json::array();
    for (const PoseResidual& e : r.residuals) {
      per_pose.push_back({{"id", e.id}, {"rotation_deg", e.rotation_deg}, {"translation_mm", e.translation_mm},
                          {"whitened", e.whitened_norm}, {"outlier", e.outlier}});
    }
    json j{{"status", "solved"},
           {"mount", to_string(o.mount)},
           {"poses_used", r.poses_used},
           {"refit", r.refit},
           {sensor_key, pose_json(r.sensor_pose)},
           {target_key, pose_json(r.target_pose)},
           {"closed_form_" + std::string(sensor_key), pose_json(r.initial_sensor_pose)},
           {"rotation_std_deg", vec_json(r.rotation_std_deg)},
           {"translation_std_mm", vec_json(r.translation_std_mm)},
           {"residual_scale", r.residual_scale},
           {"predicted_std",
            {{"rotation_deg", vec_json(r.predicted_rotation_std_deg)},
             {"translation_mm", vec_json(r.predicted_translation_std_mm)}}},
           {"residuals",
            {{"rotation_deg", {{"rms", r.stats.rms_rotation_deg}, {"max", r.stats.max_rotation_deg}}},
             {"translation_mm", {{"rms", r.stats.rms_translation_mm}, {"max", r.stats.max_translation_mm}}},
             {"per_pose", per_pose}}},
           {"outliers", r.outlier_ids},
           {"motion_pairs", r.motion_pairs},
           {"incongruent_pairs", r.incongruent_pairs},
           {"warnings", warnings}};
    if (delta) {
      j["previous_delta"] = {{"translation_mm", delta->translation_mm},
                             {"rotation_deg", delta->rotation_deg},
                             {"mahalanobis", delta->mahalanobis},
                             {"significant", delta->significant},
                             {"sentence", delta->sentence},
                             {"previous", o.previous_path}};
    }
    for (const auto& [key, value] : report.counts) j[key] = value;
    if (!report.skipped.empty()) {
      json skipped = json::array();
      for (const auto& [id, reason] : report.skipped) skipped.push_back({{"id", id}, {"reason", reason}});
      j["skipped"] = skipped;
    }
    if (!o.out_path.empty()) j["written"] = o.out_path;
    out << j.dump(2) << "\n";
    return 0;
  }

  out << "calibration of " << report.source << " (mount " << to_string(o.mount) << "): " << r.message << "\n";
  out << "  " << sensor_key << ": " << pose_text(r.sensor_pose) << "\n";
  out << "  " << target_key << ": " << pose_text(r.target_pose) << "\n";
  out << "  std: rotation " << vec_text(r.rotation_std_deg, "%.4f") << " deg, translation "
      << vec_text(r.translation_std_mm, "%.3f") << " mm (about/along the " << (hand ? "flange" : "base") << " axes)\n";
  out << "  predicted for the stated noise: rotation " << vec_text(r.predicted_rotation_std_deg, "%.4f")
      << " deg, translation " << vec_text(r.predicted_translation_std_mm, "%.3f") << " mm; achieved "
      << fmt("%.2f", r.residual_scale) << " times that"
      << (r.residual_scale > 1.5 ? " (the noise is larger than stated)" : "") << "\n";
  out << "  residuals: rotation rms " << fmt("%.4f", r.stats.rms_rotation_deg) << " max "
      << fmt("%.4f", r.stats.max_rotation_deg) << " deg; translation rms " << fmt("%.3f", r.stats.rms_translation_mm)
      << " max " << fmt("%.3f", r.stats.max_translation_mm) << " mm\n";
  if (r.outlier_ids.empty()) {
    out << "  outliers: none\n";
  } else {
    out << "  outliers:";
    for (const PoseResidual& e : r.residuals) {
      if (e.outlier) out << " " << e.id << " (" << fmt("%.2f", e.translation_mm) << " mm, " << fmt("%.3f", e.rotation_deg) << " deg)";
    }
    out << (r.refit ? " - removed and refitted\n" : " - rerun with --refit to drop them\n");
  }
  if (delta) out << "  compared with " << o.previous_path << ": " << delta->sentence << "\n";
  for (const std::string& w : warnings) out << "  warning: " << w << "\n";
  if (!o.out_path.empty()) out << "  wrote " << o.out_path << "\n";
  return 0;
}

int run_synthetic_log(const SyntheticCommandOptions& o, std::ostream& out) {
  if (o.out_path.empty()) throw InputError("--out", "", "an output CSV path is required");
  const SyntheticLog log = generate_synthetic_log(o.log);
  write_pose_log(log.samples, o.out_path);
  const bool hand = log.mount == SensorMount::Hand;
  if (o.json) {
    json j{{"mount", to_string(log.mount)},
           {"poses", log.samples.size()},
           {"seed", o.log.seed},
           {hand ? "sensor_in_flange" : "sensor_in_base", pose_json(log.sensor_pose)},
           {hand ? "target_in_base" : "target_in_flange", pose_json(log.target_pose)},
           {"outliers", log.outlier_ids},
           {"written", o.out_path}};
    out << j.dump(2) << "\n";
  } else {
    out << "wrote " << log.samples.size() << " poses to " << o.out_path << "\n";
    out << "  truth " << (hand ? "sensor_in_flange" : "sensor_in_base") << ": " << pose_text(log.sensor_pose) << "\n";
    out << "  truth " << (hand ? "target_in_base" : "target_in_flange") << ": " << pose_text(log.target_pose) << "\n";
    out << "  outliers:";
    for (const std::string& id : log.outlier_ids) out << " " << id;
    out << (log.outlier_ids.empty() ? " none\n" : "\n");
  }
  return 0;
}

}  // namespace binpick
