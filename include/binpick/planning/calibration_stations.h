// The robot stops of a hand-eye calibration after maintenance (`binpick calibrate
// stations`): N configurations from which the tool-mounted sensor sees the calibration
// target, chosen for the best-conditioned hand-eye problem, ordered as a short tour
// whose transitions are planned collision-free.
//
//  1. Candidate pool. `pool` views of the target drawn with the synthetic log's geometry
//     (synthetic_log.h: the sensor looks at the target from a distance in
//     [min_distance_m, max_distance_m], tilted about its x and y axes by up to
//     max_tilt_deg and turned about its viewing axis by up to max_yaw_deg, aimed up to
//     max_jitter_m off the target's origin), with the cell file's mount. A view is
//     usable when
//      - the target's origin lies in the sensor's working range and field of view, and
//        the sensor sees the target's face at no more than max_view_angle_deg from its
//        normal;
//      - the cell's IK solver reaches the flange pose within the joint limits (of
//        several solutions, the collision-free one nearest the start configuration), and
//        fk of it reproduces the pose;
//      - arm and tool are free of the cell's static geometry, the (empty) bin and
//        themselves there.
//  2. Optimal design. Every usable view's information about the calibration (the Ceres
//     problem's J^T J at the nominal calibration and target, for the stated noise:
//     hand_eye_pose_information) is summed over a selection; the selection minimises
//     the determinant of the predicted covariance of flange_from_sensor (D-optimality
//     on the sensor's marginal, so the target's own pose is a nuisance), built greedily
//     and then improved by exchanging one station at a time with a pool view while the
//     determinant falls (Fedorov's exchange; Atkinson, Donev & Tobias, "Optimum
//     Experimental Designs, with SAS", 2007, ch. 12). `selection = kRandom` draws the
//     stations uniformly from the usable views instead: the baseline a design is
//     judged against.
//  3. Tour. From the start configuration (the cell's first scan pose, else home) through
//     every station and back, ordered by nearest neighbour and 2-opt on the rest-to-rest
//     motion time of the joint-space line, then every transition planned by
//     GraspPlanner::plan_motion (direct when free, else OMPL) and independently checked.
//     A station whose transition cannot be planned is dropped from the pool and the
//     design is made again.
//
// Deterministic: the same cell and options give the same stations and tour.
//
//   StationOptions o;  o.count = 20;  o.seed = 1;
//   StationPlan plan = plan_calibration_stations(cell, robot, o);
//   show(plan.predicted.rotation_std_deg, plan.predicted.translation_std_mm, plan.tour_motion_time_s);
//   write_station_template(plan, "stations.csv");    // the controller fills in the target poses
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "binpick/calibration/hand_eye.h"
#include "binpick/planning/trajectory.h"

namespace binpick {

struct Cell;
class RobotBodies;

enum class StationSelection { kOptimal, kRandom };

struct StationOptions {
  int count = 20;
  int pool = 1000;  // candidate views drawn
  std::uint64_t seed = 1;
  // The target in the base frame; default: default_calibration_target (the bin's inner
  // floor centre, turned 10 degrees about z).
  std::optional<Pose> base_from_target;
  double max_tilt_deg = 35;
  double max_yaw_deg = 90;
  double min_distance_m = 0.40;
  double max_distance_m = 0.60;  // both are clipped to the sensor's working range
  double max_jitter_m = 0.05;
  double max_view_angle_deg = 50;
  // The stated measurement noise the design and prediction assume (hand_eye.h).
  Eigen::Vector3d rotation_noise_deg = Eigen::Vector3d::Constant(0.05);
  Eigen::Vector3d translation_noise_mm = Eigen::Vector3d::Constant(0.5);
  StationSelection selection = StationSelection::kOptimal;
  int max_exchange_passes = 4;
  double transition_budget_ms = 2000;  // planning budget of one transition
  // Throws InputError("station options", field, constraint).
  void validate() const;
};

struct Station {
  std::string id;       // "s01", ... in tour order
  JointVector joints;   // the configuration the robot stops at
  Pose base_from_flange = Pose::Identity();    // fk(joints)
  Pose sensor_from_target = Pose::Identity();  // what the sensor should see (nominal mount)
  double view_angle_deg = 0;
};

struct StationPlan {
  Pose base_from_target = Pose::Identity();
  Pose flange_from_sensor = Pose::Identity();  // the nominal mount the design used
  JointVector start;                           // where the tour starts and ends
  std::vector<Station> stations;               // in tour order
  // The tour's motions: start -> s01, s01 -> s02, ..., last -> start.
  std::vector<Trajectory> transitions;
  double tour_motion_time_s = 0;
  HandEyePrediction predicted;  // for the stated noise
  // The pool: views drawn, usable, and why the others were not.
  int pool = 0, usable = 0;
  int out_of_view = 0, unreachable = 0, in_collision = 0;
  int dropped_for_transitions = 0;  // usable stations no transition reached
};

// The default calibration target: the bin's inner floor centre, turned 10 degrees about
// z (the bin emptied for the calibration).
Pose default_calibration_target(const Cell& cell);

// Throws InputError for bad options, a cell without a hand-mounted sensor, robot or IK,
// a start configuration in collision, and fewer usable views than `count` (naming the
// counts and the main reason).
StationPlan plan_calibration_stations(const Cell& cell, const RobotBodies& robot, const StationOptions& options);

// The pose-log template a controller fills in at each stop (pose_log.h): id,
// base_flange_* (the planned flange pose), sensor_target_* left empty, joint_1..joint_n.
std::string format_station_template(const StationPlan& plan);
void write_station_template(const StationPlan& plan, const std::string& path);

}  // namespace binpick
