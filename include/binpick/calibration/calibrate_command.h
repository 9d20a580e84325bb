// The `binpick calibrate` command as a library function, so that it is testable in-process;
// src/cli/calibration_commands.cpp only parses the flags.
//
//   binpick calibrate --poses POSES.csv [--mount hand|fixed] [--previous CALIB.yaml]
//                     [--out CALIB.yaml] [--json] [--refit] [--loss cauchy] ...
//
// Output (text, or JSON with --json): the sensor pose (sensor_in_flange for a hand mount,
// sensor_in_base for a fixed one) with xyz (m) and quat_wxyz, the target pose
// (target_in_base / target_in_flange), rotation_std_deg and translation_std_mm per axis,
// predicted_std {rotation_deg, translation_mm} (what the poses promise for the stated
// noise; the achieved std is residual_scale times it),
// residuals (rms and max of rotation and translation, and per pose), outliers (ids),
// warnings, and previous_delta {translation_mm, rotation_deg, significant, sentence} when a
// previous calibration is given.
#pragma once

#include <iosfwd>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "binpick/calibration/hand_eye.h"
#include "binpick/calibration/synthetic_log.h"

namespace binpick {

struct CalibrateCommandOptions {
  std::string poses_path;
  SensorMount mount = SensorMount::Hand;
  std::string previous_path;  // empty: no comparison
  std::string out_path;       // empty: no file written
  bool json = false;
  HandEyeOptions solver;
  std::string date;  // provenance date; empty: the current UTC time
};

// Returns 0 when solved, 1 when the data are degenerate or inconsistent (the reason is
// printed; no file is written). Bad input (files, values) throws InputError.
int run_calibrate(const CalibrateCommandOptions& options, std::ostream& out, std::ostream& err);

// What a calibration's report shows besides the result (run_calibrate's for a pose log;
// `calibrate --from-scans` gives its scan counts and the scans it skipped).
struct CalibrationReport {
  std::string source;  // the pose log or the scan folder: messages and provenance
  std::string method = "ceres-se3";
  std::vector<std::pair<std::string, double>> counts;  // JSON keys and file figures: {"poses", 20}
  std::vector<std::pair<std::string, std::string>> skipped;  // {id, reason}, JSON "skipped"
  std::vector<std::string> warnings;  // the input's own
};

// options.previous_path's calibration (none when empty), checked against options.mount.
// Throws InputError for a bad file or another mount.
std::optional<SensorCalibration> load_previous_calibration(const CalibrateCommandOptions& options,
                                                          std::vector<std::string>* warnings);

// Prints r as run_calibrate does (text, or JSON with options.json), with the change from
// `previous`, and writes options.out_path when solved. Returns 0 when solved, else 1.
int report_calibration(const HandEyeResult& r, const CalibrationReport& report,
                       const std::optional<SensorCalibration>& previous, const CalibrateCommandOptions& options,
                       std::ostream& out, std::ostream& err);

struct SyntheticCommandOptions {
  SyntheticLogOptions log;
  std::string out_path;  // the CSV pose log; required
  bool json = false;     // print the truth (and outlier ids) as JSON, else as text
};

// Writes a synthetic pose log and prints its truth. Returns 0.
int run_synthetic_log(const SyntheticCommandOptions& options, std::ostream& out);

// "0.5" or "0.5,0.5,1.2": one value for all axes or one per axis, each > 0. Throws
// InputError(flag, "", ...) otherwise.
Eigen::Vector3d parse_axis_values(const std::string& text, const std::string& flag);

}  // namespace binpick
