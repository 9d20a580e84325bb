// A bin-picking cell: the robot, its tool with one or more TCPs (grippers), the
// tool-mounted sensor and its calibration, the bin, the scan poses, the home
// configuration, the joint limits used for time parameterisation, and static geometry.
// Loaded from a cell file (robots/<platform>.cell.yaml, see README "Cell file").
//
// Frames: `base` is the robot's base link; every pose in a cell file is in the base
// frame unless its name says otherwise (flange_from_tcp, flange_from_sensor, ...).
// A TCP's z axis is the direction the tool moves to grasp (out of the tool); a parallel
// gripper's jaws close along its x axis.
//
// A Cell is immutable once loaded and safe to share between threads.
//
//   Cell cell = load_cell("robots/platform1.cell.yaml");
//   const TcpInfo& tcp = cell.tool.tcp("narrow");
//   Pose base_from_tcp = cell.base_from_tcp(cell.home, tcp);
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "binpick/calibration/calibration_file.h"
#include "binpick/core/pose.h"
#include "binpick/core/shapes.h"
#include "binpick/kinematics/ik_solver.h"
#include "binpick/kinematics/kinematic_chain.h"
#include "binpick/kinematics/srdf.h"

namespace binpick {

enum class GripperType { Parallel, Suction };
const char* to_string(GripperType type);

struct TcpInfo {
  std::string name;
  GripperType type = GripperType::Parallel;
  Pose flange_from_tcp = Pose::Identity();
  // Parallel gripper: the jaws open to max_opening and close by up to `stroke`
  // (closed gap = max_opening - stroke); each jaw is a box of jaw_thickness (along x) x
  // jaw_width (along y) x jaw_length (along z) whose tip lies jaw_tip_depth beyond the TCP.
  double stroke = 0, max_opening = 0, jaw_thickness = 0, jaw_width = 0, jaw_length = 0, jaw_tip_depth = 0;
  // Parallel gripper: grip force per jaw (N, cell key `grip_force`); 0: not stated.
  double grip_force_n = 0;
  // Suction cup: diameter and the height of cup plus bellows above the TCP.
  double cup_diameter = 0, cup_height = 0;
  // Suction cup: vacuum level below ambient (kPa, cell key `vacuum`); 0: not stated.
  double vacuum_kpa = 0;
  // Symmetric variants of a grasp this tool allows, as rotations about the TCP z axis:
  // a parallel gripper may flip 180 degrees (2 variants), a suction cup may turn freely
  // (sampled in `variants` steps).
  int variants = 1;
  // The last part of every approach that must be straight along the grasp's approach
  // axis (jaws sliding down beside the part, a cup meeting its face), metres; cell key
  // `straight_approach`. The planner may tilt the approach above it when the straight
  // one is blocked (MotionOptions::approach_search).
  double straight_approach_m = 0.02;
  // Collision shapes of this TCP's gripper (jaws at max opening, or cup), in the TCP frame.
  std::vector<PlacedShape> collision;
};

struct ToolInfo {
  std::string name;
  std::vector<PlacedShape> collision;  // tool body and sensor housing, in the flange frame
  std::vector<TcpInfo> tcps;

  // Throws InputError when there is no TCP of that name.
  const TcpInfo& tcp(const std::string& name) const;
  const TcpInfo* find_tcp(const std::string& name) const;
  std::vector<std::string> tcp_names() const;
};

struct SensorInfo {
  std::string calibration_path;
  SensorCalibration calibration;  // flange_from_sensor for a hand-mounted sensor
  int width = 0, height = 0;      // pixels
  double fov_x_deg = 0, fov_y_deg = 0;
  double min_range = 0, max_range = 0;  // metres along the optical axis (sensor z)
};

struct ScanPose {
  std::string name;
  JointVector joints;
};

// The seconds a pick cycle costs besides planning and the planned motion (cell file key
// `cycle`): what the cell's cycle time and picks per hour add up from.
struct CycleInfo {
  double scan_s = 1.0;      // `scan`: sensor acquisition and pose estimation, per scan
  // `overhead`: gripper close and open, and the move to the place and back unless the
  // cell has a place position (then that move is planned), per executed pick.
  double overhead_s = 3.0;
};

struct Cell {
  std::string name;
  std::string description;
  std::string source;  // the cell file
  std::shared_ptr<const KinematicChain> robot;
  std::shared_ptr<const IkSolver> ik;
  // robot.srdf: the robot's own link pairs never checked for collision.
  std::optional<Srdf> srdf;
  // robot.links_without_geometry: moving links known to have no collision geometry
  // (cell check fails any other).
  std::vector<std::string> links_without_geometry;
  ToolInfo tool;
  SensorInfo sensor;
  BinGeometry bin;
  std::vector<ScanPose> scan_poses;
  // `place` (optional): the configuration where the part is put down (a conveyor, a
  // fixture). With it every pick is planned through the whole cycle: the part carried
  // from the lift to the place, and the move back to the start; without it the plan
  // ends at the lift and cycle.overhead covers the rest.
  std::optional<ScanPose> place;
  JointVector home;
  std::vector<double> max_velocity;      // rad/s per joint, used for time parameterisation
  std::vector<double> max_acceleration;  // rad/s^2 per joint
  std::vector<PlacedShape> static_geometry;  // in the base frame
  CycleInfo cycle;

  Pose base_from_flange(const JointVector& q) const { return robot->fk(q); }
  Pose base_from_tcp(const JointVector& q, const TcpInfo& tcp) const { return robot->fk(q) * tcp.flange_from_tcp; }
  // The sensor frame in the base for a hand-mounted sensor at configuration q (for a
  // fixed sensor, the calibrated base_from_sensor).
  Pose base_from_sensor(const JointVector& q) const;
  // base_from_flange that puts `tcp` at base_from_tcp.
  Pose flange_target(const Pose& base_from_tcp, const TcpInfo& tcp) const {
    return base_from_tcp * tcp.flange_from_tcp.inverse();
  }
};

// Loads and validates a cell file; relative paths inside it are relative to the file.
// Throws InputError naming the file, the key (with its line) and the problem.
// How a cell's robot is loaded, beyond what the cell file says.
struct CellLoadOptions {
  // Package roots searched before the cell file's robot.package_path.
  std::vector<std::string> package_path;
  // Then the folders of ROS_PACKAGE_PATH.
  bool use_ros_package_path = true;
  // Overrides the cell file's robot.collision.
  std::optional<LinkCollision> collision;
  // An unresolved or unreadable collision mesh is a warning, not an error.
  bool allow_missing_meshes = false;
};

Cell load_cell(const std::string& path, std::vector<std::string>* warnings = nullptr,
               const CellLoadOptions& options = {});

}  // namespace binpick
