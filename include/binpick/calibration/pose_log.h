// The pose log recorded for a sensor calibration: at each robot stop, the flange pose
// reported by the controller and the calibration target's pose measured by the sensor.
//
// CSV with one header line naming the columns (any order; extra columns are ignored
// with a warning). Lines starting with '#' and empty lines are skipped.
//
//   id                                       unique text per row (e.g. "p07")
//   base_flange_x, base_flange_y, base_flange_z         flange origin in the base frame, m
//   base_flange_qw, base_flange_qx, base_flange_qy, base_flange_qz
//                                            flange orientation in the base frame (unit quaternion)
//   sensor_target_x, sensor_target_y, sensor_target_z   target origin in the sensor frame, m
//   sensor_target_qw, sensor_target_qx, sensor_target_qy, sensor_target_qz
//                                            target orientation in the sensor frame (unit quaternion)
//
//   joint_1, joint_2, ...                    optional: the robot configuration of the stop
//                                            (rad), as a station template carries it; not read
//
// So each row holds base_from_flange and sensor_from_target. The same columns serve a
// hand-mounted sensor (target fixed in the cell) and a fixed sensor (target on the
// flange). Quaternions within kQuaternionNormTolerance of unit norm are normalised with
// a warning; further off they are an error, as are non-numbers, missing columns,
// duplicate ids and translations beyond kMaxLogTranslation (millimetres written as metres).
//
// Usage:
//   PoseLog log = read_pose_log("poses.csv");
//   for (const PoseSample& s : log.samples) use(s.base_from_flange, s.sensor_from_target);
#pragma once

#include <string>
#include <vector>

#include "binpick/core/pose.h"

namespace binpick {

// A translation component larger than this (in metres) is rejected as a unit mistake.
constexpr double kMaxLogTranslation = 10.0;

struct PoseSample {
  std::string id;
  Pose base_from_flange = Pose::Identity();
  Pose sensor_from_target = Pose::Identity();
  int line = 0;  // line in the log file (1-based), 0 when not read from a file
};

struct PoseLog {
  std::string source;  // the file the samples came from
  std::vector<PoseSample> samples;
  std::vector<std::string> warnings;  // normalised quaternions, ignored columns
};

// The column names in file order, as written by write_pose_log.
const std::vector<std::string>& pose_log_columns();

// Throws InputError(path or source, "line N, column C (name)", problem) on bad input.
PoseLog read_pose_log(const std::string& path);
PoseLog parse_pose_log(const std::string& text, const std::string& source);

// CSV text with a header comment documenting the columns; round-trips through
// parse_pose_log at full precision.
std::string format_pose_log(const std::vector<PoseSample>& samples);
// Atomic write of format_pose_log. Throws InputError when the file cannot be written.
void write_pose_log(const std::vector<PoseSample>& samples, const std::string& path);

}  // namespace binpick
