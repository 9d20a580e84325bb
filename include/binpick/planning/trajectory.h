// A joint trajectory of one pick: waypoints joined by straight joint-space segments,
// grouped into stages (the planned transfer from the scan configuration to the
// pre-grasp, the Cartesian approach to the grasp, the Cartesian retreat to the lift,
// and in a cell with a place position the planned moves lift -> place with the part
// and place -> back to the start),
// with a time law that respects the cell's joint velocity and acceleration limits.
//
// Time law: the waypoints are split into profiles, runs of segments travelled with one
// trapezoidal velocity profile of a path parameter s (s = k at waypoint k). Within a
// profile all joints move in synchrony, q(s) piecewise linear, and
//   |dq_kj| * s'(t) <= v_j,   |dq_kj| * s''(t) <= a_j   for every segment k and joint j,
// so s' <= V = min_kj v_j / |dq_kj| and |s''| <= A = min_kj a_j / |dq_kj|; the profile
// is the time-optimal trapezoid (or triangle) over its length with those bounds, from
// rest to rest. A planned transfer has sharp corners, so each of its segments is its own
// profile (stop at every corner); the dense Cartesian stages are smooth, so each is one
// profile (the acceleration at their shallow corners is not bounded: an estimate).
//
//   Trajectory t;                       // filled by the planner
//   double seconds = t.duration();
//   JointVector q = t.position_at(0.5);
#pragma once

#include <string>
#include <vector>

#include "binpick/kinematics/kinematic_chain.h"

namespace binpick {

enum class TrajectoryStage {
  kTransfer,  // planned: the start (scan configuration) to the pre-grasp
  kApproach,  // Cartesian: pre-grasp -> grasp
  kRetreat,   // Cartesian: grasp -> lift, the part in the gripper
  kPlace,     // planned: lift -> the cell's place position, the part in the gripper
  kReturn,    // planned: place position -> the start, empty
};
// "transfer", "approach", "retreat", "place", "return".
const char* to_string(TrajectoryStage stage);
// The stages planned in joint space (OMPL or a straight line), each segment its own
// profile: transfer, place and return.
bool is_planned_stage(TrajectoryStage stage);

// One rest-to-rest trapezoidal profile over waypoints [first, last].
struct TimeProfile {
  int first = 0, last = 0;
  double t0 = 0;           // start time, seconds
  double v_max = 0;        // peak ds/dt reached (may be below the bound: triangle)
  double a_max = 0;        // |d2s/dt2| during acceleration and deceleration
  double duration = 0;
};

struct Trajectory {
  std::vector<JointVector> waypoints;
  std::vector<double> times;                  // per waypoint, seconds from the start
  std::vector<TrajectoryStage> segment_stage;  // per segment (waypoints.size() - 1)
  std::vector<TimeProfile> profiles;

  bool empty() const { return waypoints.empty(); }
  size_t segments() const { return waypoints.empty() ? 0 : waypoints.size() - 1; }
  double duration() const { return times.empty() ? 0.0 : times.back(); }
  // Sum over segments of the joint-space length |dq| (rad).
  double path_length() const;
  // Index of the first waypoint of `stage`'s segments, or -1.
  int stage_begin(TrajectoryStage stage) const;
  // Position and velocity at time t (clamped to [0, duration()]). Needs time_parameterize.
  JointVector position_at(double t, JointVector* velocity = nullptr) const;
};

// Appends `q` (skipping a repeat of the last waypoint) with the stage of the segment
// that ends at it.
void append_waypoint(Trajectory* trajectory, const JointVector& q, TrajectoryStage stage);

// Fills times and profiles. Limits are per joint and must be > 0 (the cell's
// max_velocity and max_acceleration). A trajectory of one waypoint takes 0 s.
void time_parameterize(Trajectory* trajectory, const std::vector<double>& max_velocity,
                       const std::vector<double>& max_acceleration);

// `path` as one stage (append_waypoint), time-parameterized: its duration() is the
// path's motion time under the limits.
Trajectory timed_path(const std::vector<JointVector>& path, TrajectoryStage stage,
                      const std::vector<double>& max_velocity, const std::vector<double>& max_acceleration);

}  // namespace binpick
