// The simulated cell's sensor calibration routine: the robot carries the tool-mounted
// sensor through a set of stations around a calibration target lying in the cell, and
// at each stop logs the flange pose reported by the controller and the target pose the
// sensor measures, in the pose-log format `binpick calibrate` reads (pose_log.h).
//
// Hand mount, for station i with joint configuration q_i:
//
//   base_from_flange_i = fk(q_i)                                   (what the robot is at)
//   sensor_from_target_i = (fk(q_i) * flange_from_sensor_true)^-1 * base_from_target
//
// The stations are the ones `binpick calibrate stations` plans for the cell
// (planning/calibration_stations.h): chosen from a pool of views for the best-conditioned
// problem, with the cell file's (nominal) mount, reachable, free of collisions of arm
// and tool with the cell and the emptied bin, and ordered as a planned tour. The sensor
// then measures with the TRUE mount given here.
//
// Noise (seeded): the measured sensor_from_target carries a rotation error on the left
// and a position error in the sensor frame, the reported flange pose its own error on
// the right, and a seeded share of the stations (outlier_fraction, rounded to a count)
// a gross error as the synthetic log's (8-20 deg, 20-80 mm, or both); the result lists
// which stations carry one.
//
// Seeded: the same cell, truth and options give the same log.
//
//   CalibrationRoutineOptions o;  o.stations = 20;  o.seed = 7;
//   CalibrationRoutineResult r = run_calibration_routine(cell, true_flange_from_sensor, o);
//   write_pose_log(r.samples, "maintenance/poses.csv");    // binpick calibrate --poses ...
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "binpick/calibration/pose_log.h"
#include "binpick/core/pose.h"
#include "binpick/kinematics/kinematic_chain.h"
#include "binpick/planning/calibration_stations.h"

namespace binpick {

struct Cell;

struct CalibrationRoutineOptions {
  int stations = 20;
  std::uint64_t seed = 1;
  // The target in the base frame (z up, out of the plate). Default: the centre of the
  // bin's inner floor (the bin emptied for the calibration), turned 10 degrees about z.
  std::optional<Pose> base_from_target;
  // The pool's view geometry (calibration_stations.h), relative to the target.
  double max_tilt_deg = 35;
  double max_yaw_deg = 90;
  double min_distance_m = 0.40;  // sensor origin to target, along the viewing axis,
  double max_distance_m = 0.60;  // clipped to the sensor's working range
  double max_jitter_m = 0.05;
  // kRandom: stations drawn uniformly from the usable views (the baseline of a design).
  StationSelection selection = StationSelection::kOptimal;
  // Measurement noise of sensor_from_target and of the reported flange pose (standard
  // deviation per axis), and the share of candidates with a gross measurement error.
  double rotation_noise_deg = 0.05;
  double translation_noise_mm = 0.3;
  double robot_rotation_noise_deg = 0.01;
  double robot_translation_noise_mm = 0.1;
  double outlier_fraction = 0;
  // Views drawn for the pool; 0: 40 per station.
  int max_candidates = 0;

  // Throws InputError("calibration routine options", <field>, <constraint>).
  void validate() const;
};

struct CalibrationStation {
  std::string id;      // the pose log row's id ("s01", ...)
  JointVector joints;  // the IK configuration the robot stops at (within limits)
  Pose base_from_flange = Pose::Identity();    // fk(joints), without the reporting noise
  Pose sensor_from_target = Pose::Identity();  // the true target pose in the sensor frame
  bool outlier = false;                        // the logged measurement has a gross error
};

struct CalibrationRoutineResult {
  Pose flange_from_sensor = Pose::Identity();  // the true mount the routine ran with
  Pose base_from_target = Pose::Identity();
  std::vector<CalibrationStation> stations;
  std::vector<PoseSample> samples;  // the pose log: one row per station, as logged
  std::vector<std::string> outlier_ids;
  int candidates = 0;  // views drawn for the pool
  double tour_motion_time_s = 0;  // the planned tour's motion time
  HandEyePrediction predicted;    // what the stations promise for the stated noise
};

// Throws InputError for bad options, a cell without a hand-mounted sensor or IK,
// distances outside the sensor's working range, and when fewer than `stations`
// usable views are found in the pool (naming the counts).
CalibrationRoutineResult run_calibration_routine(const Cell& cell, const Pose& true_flange_from_sensor,
                                                 const CalibrationRoutineOptions& options = {});

}  // namespace binpick
