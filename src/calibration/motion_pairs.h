// Motion pairs of a hand-eye log, the checks on them that need no estimate, and the
// closed-form start. Internal header of the calibration layer.
//
// For poses i, j of A_i X B_i = Z (see binpick/calibration/hand_eye.h):
//   A_ij = A_i^-1 A_j   (flange_i_from_flange_j for a hand mount)
//   B_ij = B_i B_j^-1   (sensor_i_from_sensor_j)
// satisfy A_ij X = X B_ij, so A_ij and B_ij are conjugate: equal rotation angle and equal
// translation along the screw axis (Chen, "A screw motion approach to uniqueness analysis
// of head-eye geometry", CVPR 1991).
#pragma once

#include <string>
#include <vector>

#include "binpick/core/pose.h"

namespace binpick::calib {

struct MotionPair {
  int i = 0;
  int j = 0;
  Pose a;  // A_ij
  Pose b;  // B_ij
  double angle_a = 0;  // rotation angle of A_ij, rad
  double angle_b = 0;  // rotation angle of B_ij, rad
  double pitch_a = 0;  // translation of A_ij along its rotation axis, m
  double pitch_b = 0;
  bool informative = false;  // rotates at least the minimum motion rotation
  bool congruent = true;
};

struct CongruenceTolerance {
  double angle_rad = 0;  // allowed |angle_a - angle_b|
  // Measurement noise (standard deviations) that the pitch tolerance follows: the pitch
  // n . t of a pair rotating by theta is off by about |t| sigma_rot / theta + sigma_t.
  double rotation_noise_rad = 0;
  double translation_noise_m = 0;
  double min_pitch_m = 0.001;
};

// All pairs i < j of the poses. A pair is congruent when its rotation angles agree and,
// for informative pairs, its pitches agree too.
std::vector<MotionPair> make_motion_pairs(const std::vector<Pose>& a, const std::vector<Pose>& b,
                                          double min_rotation_rad, const CongruenceTolerance& tol);

// Angle (rad) of the spread of the rotation axes of the informative, congruent pairs
// about their principal direction: 0 when all axes are parallel.
double axis_spread(const std::vector<MotionPair>& pairs);

// Closed-form X from the informative, congruent pairs (Park & Martin 1994 rotation,
// least-squares translation). Returns false when fewer than two such pairs exist.
bool closed_form_x(const std::vector<MotionPair>& pairs, Pose* x);

// Z = A_i X B_i averaged over the given poses (chordal mean of rotations).
Pose mean_z(const std::vector<Pose>& a, const std::vector<Pose>& b, const Pose& x, const std::vector<int>& use);

// Rotation vector (axis * angle, rad) of a rotation matrix, and its inverse: the
// rotation of a rotation vector (the identity for the zero vector).
Eigen::Vector3d rotation_log(const Eigen::Matrix3d& r);
Eigen::Matrix3d rotation_exp(const Eigen::Vector3d& v);

}  // namespace binpick::calib
